// Ray-primitive intersections and the BVH: exact distances and normals, and the BVH returns
// exactly what a brute-force loop over all primitives returns.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "sim/bvh.hpp"
#include "sim/rng.hpp"

namespace lintel::sim {
namespace {

using Eigen::Vector3d;

TEST(SimGeometry, BoxHitDistanceAndNormal) {
  const Eigen::Matrix3d yaw = Eigen::AngleAxisd(0.3, Vector3d::UnitZ()).toRotationMatrix();
  const Primitive box = make_box(yaw, {3, 0, 1}, {0.2, 2, 2}, 0, -1);
  Hit hit;
  const Vector3d dir = yaw.col(0);  // straight at the -x face of the rotated box
  ASSERT_TRUE(intersect(box, Ray{Vector3d(3, 0, 1) - 2 * dir, dir}, hit));
  EXPECT_NEAR(hit.t, 1.9, 1e-12);
  EXPECT_NEAR((hit.normal + dir).norm(), 0, 1e-12);
}

TEST(SimGeometry, CylinderSideAndCap) {
  const Primitive cylinder = make_cylinder({0, 0, 0}, {0, 0, 1}, 0.25, 0, -1);
  Hit side;
  ASSERT_TRUE(intersect(cylinder, Ray{{-2, 0, 0.5}, {1, 0, 0}}, side));
  EXPECT_NEAR(side.t, 1.75, 1e-12);
  EXPECT_NEAR(side.normal.x(), -1, 1e-12);
  Hit cap;
  ASSERT_TRUE(intersect(cylinder, Ray{{0.1, 0, 3}, {0, 0, -1}}, cap));
  EXPECT_NEAR(cap.t, 2.0, 1e-12);
  EXPECT_NEAR(cap.normal.z(), 1, 1e-12);
  Hit miss;
  EXPECT_FALSE(intersect(cylinder, Ray{{-2, 0.3, 0.5}, {1, 0, 0}}, miss));
}

TEST(SimGeometry, SphereAndPlane) {
  Hit hit;
  ASSERT_TRUE(intersect(make_sphere({0, 0, 5}, 1, 0, -1), Ray{{0, 0, 0}, {0, 0, 1}}, hit));
  EXPECT_NEAR(hit.t, 4, 1e-12);
  Hit floor;
  ASSERT_TRUE(intersect(make_plane({0, 0, 0}, {0, 0, 1}, 0, -1),
                        Ray{{0, 0, 1}, Vector3d(1, 0, -1).normalized()}, floor));
  EXPECT_NEAR(floor.t, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(floor.normal.z(), 1, 1e-12);
}

TEST(SimGeometry, BvhMatchesBruteForce) {
  Rng rng(42);
  std::vector<Primitive> prims;
  for (int i = 0; i < 300; ++i) {
    const Vector3d c(rng.uniform() * 20 - 10, rng.uniform() * 20 - 10, rng.uniform() * 3);
    const Eigen::Matrix3d axes =
        Eigen::AngleAxisd(rng.uniform() * 6.28,
                          Vector3d(rng.uniform(), rng.uniform(), 1).normalized())
            .toRotationMatrix();
    if (i % 3 == 0) prims.push_back(make_box(axes, c, {0.5, 0.2, 1.0}, 0, i));
    if (i % 3 == 1) prims.push_back(make_cylinder(c, c + axes.col(2) * 0.7, 0.1, 0, i));
    if (i % 3 == 2) prims.push_back(make_sphere(c, 0.3, 0, i));
  }
  Bvh bvh;
  bvh.build(prims);
  for (int r = 0; r < 2000; ++r) {
    const Ray ray{{rng.uniform() * 4 - 2, rng.uniform() * 4 - 2, 1},
                  Vector3d(rng.normal(), rng.normal(), 0.3 * rng.normal()).normalized()};
    Hit brute;
    for (std::size_t i = 0; i < prims.size(); ++i)
      if (intersect(prims[i], ray, brute)) brute.primitive = static_cast<int>(i);
    Hit fast;
    bvh.cast(ray, fast, [](int) { return true; });
    ASSERT_EQ(fast.primitive, brute.primitive) << "ray " << r;
    if (brute.found()) {
      EXPECT_DOUBLE_EQ(fast.t, brute.t);
    }
  }
}

}  // namespace
}  // namespace lintel::sim
