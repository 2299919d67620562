#include "sim/geometry.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace lintel::sim {
namespace {

using Eigen::Vector3d;

bool accept(double t, const Hit& hit) {
  return t > kRayEpsilon && t < hit.t;
}

bool intersect_box(const Primitive& p, const Vector3d& o, const Vector3d& d, Hit& hit) {
  double t_near = -std::numeric_limits<double>::infinity();
  double t_far = std::numeric_limits<double>::infinity();
  int axis_near = 0;
  double sign_near = 1;
  for (int a = 0; a < 3; ++a) {
    if (std::fabs(d[a]) < 1e-15) {
      if (std::fabs(o[a]) > p.half[a]) return false;
      continue;
    }
    double t0 = (-p.half[a] - o[a]) / d[a];
    double t1 = (p.half[a] - o[a]) / d[a];
    double sign = -1;  // entering through the -half face
    if (t0 > t1) {
      std::swap(t0, t1);
      sign = 1;
    }
    if (t0 > t_near) {
      t_near = t0;
      axis_near = a;
      sign_near = sign;
    }
    t_far = std::min(t_far, t1);
    if (t_near > t_far) return false;
  }
  // Rays starting inside a box (never the case for sensors in a valid scene) see nothing of it.
  if (!accept(t_near, hit)) return false;
  hit.t = t_near;
  Vector3d n = Vector3d::Zero();
  n[axis_near] = sign_near;
  hit.normal = p.axes * n;
  hit.local = o + t_near * d;
  return true;
}

bool intersect_cylinder(const Primitive& p, const Vector3d& o, const Vector3d& d, Hit& hit) {
  const double r = p.half.x();
  const double h = p.half.z();
  bool found = false;
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 1e-15) {
    const double b = o.x() * d.x() + o.y() * d.y();
    const double c = o.x() * o.x() + o.y() * o.y() - r * r;
    const double disc = b * b - a * c;
    if (disc >= 0) {
      const double t = (-b - std::sqrt(disc)) / a;  // the nearer root: outside surface
      const double z = o.z() + t * d.z();
      if (std::fabs(z) <= h && accept(t, hit)) {
        hit.t = t;
        hit.local = o + t * d;
        hit.normal = p.axes * Vector3d(hit.local.x(), hit.local.y(), 0).normalized();
        found = true;
      }
    }
  }
  if (std::fabs(d.z()) > 1e-15) {
    for (const double cap : {-h, h}) {
      const double t = (cap - o.z()) / d.z();
      const Vector3d q = o + t * d;
      if (q.x() * q.x() + q.y() * q.y() <= r * r && accept(t, hit) && d.z() * cap < 0) {
        hit.t = t;
        hit.local = q;
        hit.normal = p.axes * Vector3d(0, 0, cap > 0 ? 1 : -1);
        found = true;
      }
    }
  }
  return found;
}

bool intersect_sphere(const Primitive& p, const Vector3d& o, const Vector3d& d, Hit& hit) {
  const double r = p.half.x();
  const double b = o.dot(d);
  const double c = o.squaredNorm() - r * r;
  const double disc = b * b - c;
  if (disc < 0) return false;
  const double t = -b - std::sqrt(disc);
  if (!accept(t, hit)) return false;
  hit.t = t;
  hit.local = o + t * d;
  hit.normal = p.axes * hit.local.normalized();
  return true;
}

bool intersect_plane(const Primitive& p, const Vector3d& o, const Vector3d& d, Hit& hit) {
  if (std::fabs(d.z()) < 1e-15) return false;
  const double t = -o.z() / d.z();
  if (!accept(t, hit)) return false;
  hit.t = t;
  hit.local = o + t * d;
  hit.normal = p.axes.col(2) * (o.z() >= 0 ? 1.0 : -1.0);
  return true;
}

}  // namespace

bool intersect(const Primitive& p, const Ray& ray, Hit& hit) {
  const Vector3d o = p.axes.transpose() * (ray.origin - p.center);
  const Vector3d d = p.axes.transpose() * ray.dir;
  switch (p.shape) {
    case Shape::Box:
      return intersect_box(p, o, d, hit);
    case Shape::Cylinder:
      return intersect_cylinder(p, o, d, hit);
    case Shape::Sphere:
      return intersect_sphere(p, o, d, hit);
    case Shape::Plane:
      return intersect_plane(p, o, d, hit);
  }
  return false;
}

Aabb bounds(const Primitive& p) {
  Aabb box;
  if (p.shape == Shape::Plane) {
    box.lo = Vector3d::Constant(-1e9);
    box.hi = Vector3d::Constant(1e9);
    return box;
  }
  Vector3d extent = p.half;
  if (p.shape == Shape::Cylinder) extent = Vector3d(p.half.x(), p.half.x(), p.half.z());
  if (p.shape == Shape::Sphere) extent = Vector3d::Constant(p.half.x());
  // Extent of the rotated box along each world axis: |axes| * half.
  const Vector3d world_half = p.axes.cwiseAbs() * extent;
  box.lo = p.center - world_half;
  box.hi = p.center + world_half;
  return box;
}

Primitive make_box(const Eigen::Matrix3d& axes, const Vector3d& center, const Vector3d& size,
                   int material, int object) {
  Primitive p;
  p.shape = Shape::Box;
  p.axes = axes;
  p.center = center;
  p.half = 0.5 * size.cwiseAbs();
  p.material = material;
  p.object = object;
  return p;
}

Primitive make_cylinder(const Vector3d& from, const Vector3d& to, double radius, int material,
                        int object) {
  Primitive p;
  p.shape = Shape::Cylinder;
  const Vector3d axis = (to - from).normalized();
  // Any orthonormal frame with z along the axis.
  const Vector3d helper = std::fabs(axis.z()) < 0.9 ? Vector3d::UnitZ() : Vector3d::UnitX();
  const Vector3d x = helper.cross(axis).normalized();
  p.axes.col(0) = x;
  p.axes.col(1) = axis.cross(x);
  p.axes.col(2) = axis;
  p.center = 0.5 * (from + to);
  p.half = Vector3d(radius, radius, 0.5 * (to - from).norm());
  p.material = material;
  p.object = object;
  return p;
}

Primitive make_sphere(const Vector3d& center, double radius, int material, int object) {
  Primitive p;
  p.shape = Shape::Sphere;
  p.center = center;
  p.half = Vector3d::Constant(radius);
  p.material = material;
  p.object = object;
  return p;
}

Primitive make_plane(const Vector3d& point, const Vector3d& normal, int material, int object) {
  Primitive p = make_cylinder(point, point + normal, 1.0, material, object);
  p.shape = Shape::Plane;
  p.center = point;
  p.half = Vector3d::Zero();
  return p;
}

}  // namespace lintel::sim
