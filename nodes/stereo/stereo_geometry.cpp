#include "nodes/stereo/stereo_geometry.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>

#include "graph/node.hpp"

namespace lintel::stereo {

void check_rig(const StereoCamera& rig, int image_width, int image_height) {
  const Camera& c = rig.left;
  if (!c.known || !(c.fx > 0) || !(c.fy > 0))
    throw graph::NodeError(
        "stereo camera intrinsics are unknown (fx, fy must be given and > 0); 3D stereo needs a "
        "calibrated rectified rig (sensor.yaml intrinsics of the left camera)");
  if (c.width != image_width || c.height != image_height) {
    std::string message = "stereo camera is ";
    message += std::to_string(c.width);
    message += "x";
    message += std::to_string(c.height);
    message += " but the images are ";
    message += std::to_string(image_width);
    message += "x";
    message += std::to_string(image_height);
    throw graph::NodeError(message);
  }
  if (!(rig.baseline > 0))
    throw graph::NodeError("stereo baseline must be > 0 m, got " + std::to_string(rig.baseline));
}

Eigen::Matrix4d q_matrix(const StereoCamera& rig) {
  const Camera& c = rig.left;
  const double ratio = c.fx / c.fy;
  Eigen::Matrix4d q = Eigen::Matrix4d::Zero();
  q(0, 0) = 1;
  q(0, 3) = -c.cx;
  q(1, 1) = ratio;
  q(1, 3) = -c.cy * ratio;
  q(2, 3) = c.fx;
  q(3, 2) = 1.0 / rig.baseline;  // -1/Tx with Tx = -baseline; both rectified cx equal
  return q;
}

cv::Mat reproject(const cv::Mat& disparity, const StereoCamera& rig, double min_disparity) {
  const Eigen::Matrix4d q = q_matrix(rig);
  cv::Mat points(disparity.size(), CV_32FC3);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float min_d = static_cast<float>(min_disparity);
  for (int v = 0; v < disparity.rows; ++v) {
    const float* d_row = disparity.ptr<float>(v);
    auto* p_row = points.ptr<cv::Vec3f>(v);
    for (int u = 0; u < disparity.cols; ++u) {
      const float d = d_row[u];
      if (!(d >= min_d) || d <= 0) {
        p_row[u] = cv::Vec3f(nan, nan, nan);
        continue;
      }
      const Eigen::Vector4d h = q * Eigen::Vector4d(u, v, d, 1.0);
      p_row[u] = cv::Vec3f(static_cast<float>(h[0] / h[3]), static_cast<float>(h[1] / h[3]),
                           static_cast<float>(h[2] / h[3]));
    }
  }
  return points;
}

Eigen::Vector3d Line3D::at_height(double z) const {
  if (std::abs(direction.z()) < 1e-9) return point;
  return at((z - point.z()) / direction.z());
}

Line3D fit_line_least_squares(std::vector<Eigen::Vector3d> points, int samples) {
  Line3D line;
  line.samples = samples;
  if (points.empty()) return line;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& p : points) scatter += (p - centroid) * (p - centroid).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);
  Eigen::Vector3d direction = solver.eigenvectors().col(2);  // largest eigenvalue
  if (direction.z() < 0) direction = -direction;
  line.point = centroid;
  line.direction = direction.normalized();
  line.t_min = std::numeric_limits<double>::max();
  line.t_max = std::numeric_limits<double>::lowest();
  for (const auto& p : points) {
    const double t = (p - centroid).dot(line.direction);
    line.t_min = std::min(line.t_min, t);
    line.t_max = std::max(line.t_max, t);
  }
  line.support = std::move(points);
  return line;
}

namespace {
double distance_to_line(const Eigen::Vector3d& p, const Eigen::Vector3d& origin,
                        const Eigen::Vector3d& unit_direction) {
  const Eigen::Vector3d d = p - origin;
  return (d - d.dot(unit_direction) * unit_direction).norm();
}
}  // namespace

std::optional<Line3D> fit_line_ransac(const std::vector<Eigen::Vector3d>& points,
                                      const LineFitOptions& options) {
  const int n = static_cast<int>(points.size());
  if (n < std::max(2, options.min_inliers)) return std::nullopt;
  std::mt19937 rng(options.seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  int best_count = 0;
  Eigen::Vector3d best_origin = Eigen::Vector3d::Zero(), best_dir = Eigen::Vector3d::UnitZ();
  for (int it = 0; it < options.iterations; ++it) {
    const int i = pick(rng), j = pick(rng);
    const Eigen::Vector3d dir = points[j] - points[i];
    if (i == j || dir.norm() < 1e-6) continue;
    const Eigen::Vector3d unit = dir.normalized();
    int count = 0;
    for (const auto& p : points) count += distance_to_line(p, points[i], unit) <= options.inlier_m;
    if (count > best_count) {
      best_count = count;
      best_origin = points[i];
      best_dir = unit;
    }
  }
  if (best_count < options.min_inliers || best_count < options.min_inlier_ratio * n)
    return std::nullopt;
  std::vector<Eigen::Vector3d> inliers;
  inliers.reserve(best_count);
  for (const auto& p : points)
    if (distance_to_line(p, best_origin, best_dir) <= options.inlier_m) inliers.push_back(p);
  return fit_line_least_squares(std::move(inliers), n);
}

double tilt_from_vertical(const Line3D& line) {
  return std::acos(std::clamp(std::abs(line.direction.z()), 0.0, 1.0));
}

double horizontal_distance(const Line3D& a, const Line3D& b, double z) {
  return (a.at_height(z) - b.at_height(z)).head<2>().norm();
}

std::vector<Line3D> merge_collinear(const std::vector<Line3D>& lines, double max_angle_rad,
                                    double max_distance_m, std::vector<std::vector<int>>* members) {
  // Greedy, best supported first: a line joins the first group whose refitted line it agrees
  // with, and the group is refitted. Comparing with the group's line (not with any member)
  // keeps a chain of near neighbours (leaf edge, gap, casing edge) from collapsing into one.
  std::vector<int> order(lines.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return lines[a].support.size() > lines[b].support.size(); });
  auto agree = [&](const Line3D& a, const Line3D& b) {
    const double cos_angle = std::abs(a.direction.dot(b.direction));
    if (std::acos(std::clamp(cos_angle, 0.0, 1.0)) > max_angle_rad) return false;
    const double z =
        0.5 * (0.5 * (a.bottom().z() + a.top().z()) + 0.5 * (b.bottom().z() + b.top().z()));
    return horizontal_distance(a, b, z) <= max_distance_m;
  };
  std::vector<Line3D> merged;
  std::vector<std::vector<int>> groups;
  for (int i : order) {
    std::size_t g = 0;
    while (g < merged.size() && !agree(merged[g], lines[i])) ++g;
    if (g == merged.size()) {
      merged.push_back(lines[i]);
      groups.push_back({i});
      continue;
    }
    std::vector<Eigen::Vector3d> pooled = merged[g].support;
    pooled.insert(pooled.end(), lines[i].support.begin(), lines[i].support.end());
    merged[g] = fit_line_least_squares(std::move(pooled), merged[g].samples + lines[i].samples);
    groups[g].push_back(i);
  }
  for (auto& group : groups) std::sort(group.begin(), group.end());
  if (members) *members = std::move(groups);
  return merged;
}

Eigen::Vector3d closest_point_to_ray(const Line3D& line, const Eigen::Vector3d& origin,
                                     const Eigen::Vector3d& dir) {
  // Minimise |line.point + t·u - (origin + s·v)| over t, s.
  const Eigen::Vector3d u = line.direction, v = dir.normalized(), w = line.point - origin;
  const double b = u.dot(v), d = u.dot(w), e = v.dot(w);
  const double denom = 1.0 - b * b;
  if (denom < 1e-12) return line.point;
  const double t = (b * e - d) / denom;
  return line.at(t);
}

DiagonalCheck check_diagonals(const std::array<Eigen::Vector3d, 4>& quad, const cv::Mat& points,
                              const Camera& camera, double tolerance_m, int samples_per_diagonal) {
  DiagonalCheck check;
  const Eigen::Isometry3d T_camera_base = camera.T_base_camera.inverse();
  const std::array<std::pair<int, int>, 2> diagonals{{{0, 2}, {1, 3}}};
  for (const auto& [from, to] : diagonals) {
    for (int k = 0; k < samples_per_diagonal; ++k) {
      // Samples strictly inside (10-90 % of the diagonal) so the edges themselves are not used.
      const double s = 0.1 + 0.8 * (k + 0.5) / samples_per_diagonal;
      const Eigen::Vector3d p = T_camera_base * (quad[from] + s * (quad[to] - quad[from]));
      ++check.samples;
      const auto pixel = project(camera, p);
      if (!pixel) continue;
      const int u = static_cast<int>(std::lround(pixel->x()));
      const int v = static_cast<int>(std::lround(pixel->y()));
      if (u < 1 || v < 1 || u >= points.cols - 1 || v >= points.rows - 1) continue;
      ++check.in_view;
      const double tolerance = tolerance_m * std::max(1.0, p.z() * p.z());
      bool consistent = false;
      for (int dv = -1; dv <= 1 && !consistent; ++dv)
        for (int du = -1; du <= 1 && !consistent; ++du) {
          const cv::Vec3f& m = points.at<cv::Vec3f>(v + dv, u + du);
          consistent = std::isfinite(m[2]) && std::abs(m[2] - p.z()) <= tolerance;
        }
      check.consistent += consistent ? 1 : 0;
    }
  }
  return check;
}

}  // namespace lintel::stereo
