#include "tests/fusion/rgbd_fixtures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace lintel::testing {
namespace {

using Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

// A parallelogram p0 + alpha a + beta b, alpha, beta in [0, 1], seen from both sides.
struct Rect {
  Vector3d p0, a, b;
  int id;
};

enum Id { kBackground = 0, kLeaf = 1, kHandle = 2, kOccluder = 3 };

double hit(const Rect& r, const Vector3d& origin, const Vector3d& dir) {
  const Vector3d n = r.a.cross(r.b);
  const double denom = n.dot(dir);
  if (std::abs(denom) < 1e-12) return -1;
  const double t = n.dot(r.p0 - origin) / denom;
  if (t <= 1e-6) return -1;
  const Vector3d q = origin + t * dir - r.p0;
  const double alpha = q.dot(r.a) / r.a.squaredNorm(), beta = q.dot(r.b) / r.b.squaredNorm();
  return alpha >= 0 && alpha <= 1 && beta >= 0 && beta <= 1 ? t : -1;
}

Rect rect_xy(double x0, double x1, double y0, double y1, double z, int id = kBackground) {
  return {Vector3d(x0, y0, z), Vector3d(x1 - x0, 0, 0), Vector3d(0, y1 - y0, 0), id};
}

constexpr double kUndercut = 0.01;
constexpr double kWallBack = -0.12;  // wall thickness behind its face

std::vector<Rect> build(const DoorScene& s, Vector3d* leaf_p0, Vector3d* leaf_a, Vector3d* leaf_b,
                        Vector3d* handle_centre) {
  std::vector<Rect> rects;
  const double ox0 = -0.5 * s.leaf_width - s.gap, ox1 = 0.5 * s.leaf_width + s.gap;
  const double oy1 = kUndercut + s.leaf_height + s.gap;
  rects.push_back(rect_xy(-8, ox0, 0, 3, 0));  // wall face around the opening
  rects.push_back(rect_xy(ox1, 8, 0, 3, 0));
  rects.push_back(rect_xy(ox0, ox1, oy1, 3, 0));
  const double front = s.casing_width > 0 ? s.casing_depth : 0.0;
  if (s.casing_width > 0) {
    const double cw = s.casing_width, cd = s.casing_depth;
    rects.push_back(rect_xy(ox0 - cw, ox0, 0, oy1 + cw, cd));
    rects.push_back(rect_xy(ox1, ox1 + cw, 0, oy1 + cw, cd));
    rects.push_back(rect_xy(ox0, ox1, oy1, oy1 + cw, cd));
    // Outer sides of the trim.
    rects.push_back(
        {Vector3d(ox0 - cw, 0, 0), Vector3d(0, 0, cd), Vector3d(0, oy1 + cw, 0), kBackground});
    rects.push_back(
        {Vector3d(ox1 + cw, 0, 0), Vector3d(0, 0, cd), Vector3d(0, oy1 + cw, 0), kBackground});
    rects.push_back({Vector3d(ox0 - cw, oy1 + cw, 0), Vector3d(0, 0, cd),
                     Vector3d(ox1 - ox0 + 2 * cw, 0, 0), kBackground});
  }
  // Jambs and head of the opening, from the back of the wall to the front of the trim.
  rects.push_back({Vector3d(ox0, 0, kWallBack), Vector3d(0, 0, front - kWallBack),
                   Vector3d(0, oy1, 0), kBackground});
  rects.push_back({Vector3d(ox1, 0, kWallBack), Vector3d(0, 0, front - kWallBack),
                   Vector3d(0, oy1, 0), kBackground});
  rects.push_back({Vector3d(ox0, oy1, kWallBack), Vector3d(0, 0, front - kWallBack),
                   Vector3d(ox1 - ox0, 0, 0), kBackground});
  rects.push_back(
      {Vector3d(-8, 0, -6), Vector3d(16, 0, 0), Vector3d(0, 0, 14), kBackground});  // floor
  rects.push_back(rect_xy(-8, 8, 0, 3, -4));                                        // room behind
  // The leaf, hinged on its left edge, opening away from the viewer.
  const double psi = s.angle_deg * kPi / 180.0;
  const Vector3d along(std::cos(psi), 0, -std::sin(psi));
  *leaf_p0 = Vector3d(-0.5 * s.leaf_width, kUndercut, -s.inset);
  *leaf_a = s.leaf_width * along;
  *leaf_b = Vector3d(0, s.leaf_height, 0);
  rects.push_back({*leaf_p0, *leaf_a, *leaf_b, kLeaf});
  const Vector3d leaf_normal = along.cross(Vector3d::UnitY());
  *handle_centre = *leaf_p0 + (s.leaf_width - s.handle_from_latch) * along +
                   (s.handle_height - kUndercut) * Vector3d::UnitY() +
                   s.handle_offset * leaf_normal;
  if (s.handle)
    rects.push_back({*handle_centre - 0.06 * along - 0.01 * Vector3d::UnitY(), 0.12 * along,
                     Vector3d(0, 0.02, 0), kHandle});
  return rects;
}

// Nearest hit of a ray with the occluder's cylinder wall (the top cap is not needed: the camera
// stands below a person's head height in the tests), or -1.
double hit_cylinder(const DoorScene::Occluder& o, const Vector3d& origin, const Vector3d& dir) {
  const double ox = origin.x() - o.x, oz = origin.z() - o.z;
  const double a = dir.x() * dir.x() + dir.z() * dir.z();
  const double b = 2 * (ox * dir.x() + oz * dir.z()), c = ox * ox + oz * oz - o.radius * o.radius;
  const double disc = b * b - 4 * a * c;
  if (a < 1e-12 || disc < 0) return -1;
  for (const double t : {(-b - std::sqrt(disc)) / (2 * a), (-b + std::sqrt(disc)) / (2 * a)}) {
    const double y = origin.y() + t * dir.y();
    if (t > 1e-6 && y >= 0 && y <= o.height) return t;
  }
  return -1;
}

Box pixel_box(const std::vector<int>& ids, int width, int height, int id, bool* found) {
  int x0 = width, y0 = height, x1 = -1, y1 = -1;
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u)
      if (ids[static_cast<std::size_t>(v * width + u)] == id) {
        x0 = std::min(x0, u), x1 = std::max(x1, u), y0 = std::min(y0, v), y1 = std::max(y1, v);
      }
  *found = x1 >= 0;
  Box box;
  box.class_name = id == kLeaf ? "door" : "handle";
  box.score = 1.0;
  if (*found)
    box.x0 = x0, box.y0 = y0, box.x1 = x1 + 1, box.y1 = y1 + 1;  // pixel (u, v) covers [u, u + 1)
  return box;
}

}  // namespace

double axial_sigma(double z) {
  return 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4);
}

RenderedDoor render_door(const DoorScene& s) {
  RenderedDoor out;
  Vector3d p0, a, b, handle;
  const std::vector<Rect> rects = build(s, &p0, &a, &b, &handle);

  const Vector3d position(s.camera_x, s.camera_height, s.distance);
  const Vector3d forward = (Vector3d(s.look_x, s.look_height, 0) - position).normalized();
  const Vector3d right = forward.cross(Vector3d::UnitY()).normalized();
  const Vector3d down = forward.cross(right);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = right;
  T.linear().col(1) = down;
  T.linear().col(2) = forward;
  T.translation() = position;
  out.T_wall_camera = T;

  Camera& cam = out.camera;
  cam.width = s.width;
  cam.height = s.height;
  cam.fx = s.fx;
  cam.fy = s.fy;
  cam.cx = 0.5 * (s.width - 1);
  cam.cy = 0.5 * (s.height - 1);
  cam.known = true;
  cam.T_base_camera = T;

  out.depth.metres = cv::Mat(s.height, s.width, CV_32FC1, cv::Scalar(0));
  std::vector<int> ids(static_cast<std::size_t>(s.width * s.height), kBackground);
  std::mt19937 rng(s.seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  for (int v = 0; v < s.height; ++v)
    for (int u = 0; u < s.width; ++u) {
      const Vector3d dir = T.linear() * Vector3d((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
      double best = std::numeric_limits<double>::infinity(), best_visible = best;
      int id = kBackground;
      for (const Rect& r : rects) {
        const double t = hit(r, position, dir);
        if (t <= 0) continue;
        best_visible = std::min(best_visible, t);
        if (r.id != kOccluder && t < best) best = t, id = r.id;  // labels ignore the occluder
      }
      if (s.occluder) {
        const double t = hit_cylinder(*s.occluder, position, dir);
        if (t > 0) best_visible = std::min(best_visible, t);
      }
      ids[static_cast<std::size_t>(v * s.width + u)] = id;
      if (!std::isfinite(best_visible)) continue;
      // dir has a unit optical z, so t is the depth z.
      const double z = best_visible + (s.noise ? axial_sigma(best_visible) * unit(rng) : 0.0);
      out.depth.metres.at<float>(v, u) = static_cast<float>(z);
    }
  bool found = false;
  out.door_box = pixel_box(ids, s.width, s.height, kLeaf, &found);
  out.handle_box = pixel_box(ids, s.width, s.height, kHandle, &out.handle_visible);

  const Eigen::Isometry3d T_camera_wall = T.inverse();
  const Vector3d leaf_normal = a.normalized().cross(b.normalized());
  out.center = T_camera_wall * (p0 + 0.5 * a + 0.5 * b);
  out.normal = T_camera_wall.linear() * leaf_normal;
  out.corners = {T_camera_wall * (p0 + b), T_camera_wall * (p0 + a + b), T_camera_wall * (p0 + a),
                 T_camera_wall * p0};
  out.handle = T_camera_wall * handle;
  out.width = s.leaf_width;
  out.height = s.leaf_height;
  return out;
}

Box grow_box(const Box& box, double fraction, int width, int height) {
  Box out = box;
  const double dx = fraction * (box.x1 - box.x0), dy = fraction * (box.y1 - box.y0);
  out.x0 = std::max(0.0, box.x0 - dx);
  out.x1 = std::min(static_cast<double>(width), box.x1 + dx);
  out.y0 = std::max(0.0, box.y0 - dy);
  out.y1 = std::min(static_cast<double>(height), box.y1 + dy);
  return out;
}

}  // namespace lintel::testing
