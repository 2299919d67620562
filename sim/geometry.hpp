// Ray-cast primitives of the simulated world: oriented boxes, finite cylinders, spheres and
// infinite planes, each with a material and the id of the object it belongs to (a door leaf, a
// handle, ...), which ground-truth visibility uses to tell "the door itself" from occluders.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace lintel::sim {

enum class Texture : std::uint8_t { None, Wood, Noise };

struct Material {
  std::string name;
  Eigen::Vector3d color{0.8, 0.8, 0.8};  // linear RGB, 0-1
  double reflectivity = 0.7;             // near-IR diffuse reflectance (laser intensity), 0-1
  bool specular = false;                 // polished metal: depth dropouts, RGB highlight
  bool glass = false;                    // transparent to depth and laser, tinted in RGB
  Texture texture = Texture::None;
};

enum class Shape : std::uint8_t { Box, Cylinder, Sphere, Plane };

// A primitive in its local frame: `axes` columns are the local x, y, z axes in the world
// (orthonormal), `center` the local origin. Box: half extents `half`. Cylinder: radius half.x,
// half length half.z along local z. Sphere: radius half.x. Plane: the local z axis is the normal.
struct Primitive {
  Shape shape = Shape::Box;
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d half = Eigen::Vector3d::Constant(0.5);
  int material = 0;
  int object = -1;  // index into Scene::object_names, -1 = not a ground-truth object
};

struct Ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d dir = Eigen::Vector3d::UnitX();  // unit length
};

struct Hit {
  double t = std::numeric_limits<double>::infinity();  // distance along the ray
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   // outward surface normal (unit)
  Eigen::Vector3d local = Eigen::Vector3d::Zero();     // hit point in the primitive's frame
  int primitive = -1;
  bool found() const { return primitive >= 0; }
};

struct Aabb {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  void grow(const Aabb& other) {
    lo = lo.cwiseMin(other.lo);
    hi = hi.cwiseMax(other.hi);
  }
  void grow(const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // Entry distance of the ray into the box, or +inf when it misses within [0, t_max].
  // Written with plain comparisons (not std::fmin, a libm call here): a NaN from 0 * inf on a
  // slab boundary compares false and so never rejects the box.
  double enter(const Ray& ray, const Eigen::Vector3d& inv_dir, double t_max) const {
    double t0 = 0;
    double t1 = t_max;
    for (int a = 0; a < 3; ++a) {
      double near = (lo[a] - ray.origin[a]) * inv_dir[a];
      double far = (hi[a] - ray.origin[a]) * inv_dir[a];
      if (near > far) std::swap(near, far);
      t0 = near > t0 ? near : t0;
      t1 = far < t1 ? far : t1;
      if (t0 > t1) return std::numeric_limits<double>::infinity();
    }
    return t0;
  }
};

// Rays start this far past their origin so a ray leaving a surface does not hit it again.
inline constexpr double kRayEpsilon = 1e-6;

// If `ray` hits `primitive` closer than hit.t, fills `hit` (primitive index left to the caller)
// and returns true.
bool intersect(const Primitive& primitive, const Ray& ray, Hit& hit);

Aabb bounds(const Primitive& primitive);

// Builders. `axes` must be orthonormal.
Primitive make_box(const Eigen::Matrix3d& axes, const Eigen::Vector3d& center,
                   const Eigen::Vector3d& size, int material, int object);
// A cylinder between two end points.
Primitive make_cylinder(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double radius,
                        int material, int object);
Primitive make_sphere(const Eigen::Vector3d& center, double radius, int material, int object);
Primitive make_plane(const Eigen::Vector3d& point, const Eigen::Vector3d& normal, int material,
                     int object);

}  // namespace lintel::sim
