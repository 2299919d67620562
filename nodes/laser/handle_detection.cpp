// Handle detection steps (Rusu et al. 2009, section V; see handle_detection.hpp). The
// horizontal line is a sample consensus over heights: every projected point proposes the
// height z of a line along the door axis, the height with most points within
// line_tolerance_m wins (exhaustive, hence deterministic, on the few dozen points of P_f),
// then it is refined to the inliers' mean.
#include "nodes/laser/handle_detection.hpp"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

#include "nodes/laser/surface.hpp"

namespace lintel::laser {
namespace {

double quantile(const std::vector<double>& sorted, double q) {
  const double position = q * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(sorted.size() - 1, below + 1);
  const double t = position - static_cast<double>(below);
  return sorted[below] * (1 - t) + sorted[above] * t;
}

}  // namespace

double trimean(std::vector<double> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  return (quantile(values, 0.25) + 2 * quantile(values, 0.5) + quantile(values, 0.75)) / 4;
}

ChebyshevCut chebyshev_cut(const std::vector<double>& values, double alpha_max, double alpha_step) {
  ChebyshevCut cut;
  cut.outside.assign(values.size(), 0);
  if (values.empty()) return cut;
  double sum = 0, sum2 = 0;
  for (const double v : values) {
    sum += v;
    sum2 += v * v;
  }
  const auto n = static_cast<double>(values.size());
  cut.mean = sum / n;
  cut.sigma = std::sqrt(std::max(0.0, sum2 / n - cut.mean * cut.mean));
  std::vector<double> deviations(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) deviations[i] = std::abs(values[i] - cut.mean);
  std::vector<double> sorted = deviations;
  std::sort(sorted.begin(), sorted.end());
  const int steps = static_cast<int>(std::floor(alpha_max / alpha_step + 1e-9));
  std::vector<double> counts;
  for (int i = 0; i <= steps; ++i) {
    const double limit = i * alpha_step * cut.sigma;
    const auto inside = std::upper_bound(sorted.begin(), sorted.end(), limit) - sorted.begin();
    cut.counts.push_back(static_cast<int>(sorted.size()) - static_cast<int>(inside));
    counts.push_back(cut.counts.back());
  }
  cut.trimean = trimean(counts);
  int best = 0;
  for (int i = 1; i <= steps; ++i) {
    if (std::abs(counts[static_cast<std::size_t>(i)] - cut.trimean) <
        std::abs(counts[static_cast<std::size_t>(best)] - cut.trimean))
      best = i;
  }
  cut.alpha = best * alpha_step;
  if (cut.sigma <= 0) return cut;  // a constant channel has no outliers
  for (std::size_t i = 0; i < values.size(); ++i)
    cut.outside[i] = deviations[i] > cut.alpha * cut.sigma ? 1 : 0;
  return cut;
}

std::vector<int> handle_search_points(const Scan& scan, const Door& door,
                                      const HandleParams& params) {
  std::vector<int> out;
  Eigen::Vector3d normal(door.normal.x(), door.normal.y(), 0);
  if (normal.norm() < 1e-9 || !(door.width > 0)) return out;
  normal.normalize();
  const Eigen::Vector3d u_axis = Eigen::Vector3d::UnitZ().cross(normal);
  const double half_width = 0.5 * door.width - params.edge_margin_m;
  const double z_bottom = door.center.z() - 0.5 * door.height;
  const double z_top = door.center.z() + 0.5 * door.height;
  const double z_lo = std::max(params.min_z, z_bottom), z_hi = std::min(params.max_z, z_top);
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const Eigen::Vector3d delta = scan.points[i].cast<double>() - door.center;
    if (std::abs(normal.dot(delta)) > params.h_d) continue;
    if (std::abs(u_axis.dot(delta)) > half_width) continue;
    const double z = scan.points[i].z();
    if (z < z_lo || z > z_hi) continue;
    out.push_back(static_cast<int>(i));
  }
  return out;
}

std::vector<double> surface_curvatures(const std::vector<Eigen::Vector3f>& points,
                                       const std::vector<int>& subset,
                                       const std::vector<int>& queries, double radius_m) {
  std::vector<double> out(queries.size(), 0.0);
  if (subset.size() < 3) return out;
  // The neighbourhood is searched among centroids of cells of side radius / 6 (a dense scan
  // has many points per such cell): the same surface, a bounded number of neighbours.
  const double inverse_cell = 6.0 / radius_m;
  std::unordered_map<std::uint64_t, std::size_t> cell_index;
  std::vector<Eigen::Vector4d> sums;  // x, y, z, count
  for (const int i : subset) {
    const Eigen::Vector3d p = points[static_cast<std::size_t>(i)].cast<double>();
    const Eigen::Vector3i c((p * inverse_cell).array().floor().cast<int>());
    constexpr int kBias = 1 << 20;
    const std::uint64_t key = (static_cast<std::uint64_t>(c.x() + kBias) << 42) |
                              (static_cast<std::uint64_t>(c.y() + kBias) << 21) |
                              static_cast<std::uint64_t>(c.z() + kBias);
    const auto [it, inserted] = cell_index.try_emplace(key, sums.size());
    if (inserted) sums.emplace_back(Eigen::Vector4d::Zero());
    sums[it->second] += Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
  }
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->reserve(sums.size());
  for (const Eigen::Vector4d& s : sums) {
    const Eigen::Vector3d c = s.head<3>() / s.w();
    cloud->push_back(pcl::PointXYZ(static_cast<float>(c.x()), static_cast<float>(c.y()),
                                   static_cast<float>(c.z())));
  }
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(cloud);
  pcl::Indices neighbours;
  std::vector<float> distances;
  for (std::size_t q = 0; q < queries.size(); ++q) {
    const Eigen::Vector3f& p =
        points[static_cast<std::size_t>(subset[static_cast<std::size_t>(queries[q])])];
    if (tree.radiusSearch(pcl::PointXYZ(p.x(), p.y(), p.z()), radius_m, neighbours, distances) < 3)
      continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto j : neighbours)
      mean += (*cloud)[static_cast<std::size_t>(j)].getVector3fMap().cast<double>();
    mean /= static_cast<double>(neighbours.size());
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (const auto j : neighbours) {
      const Eigen::Vector3d delta =
          (*cloud)[static_cast<std::size_t>(j)].getVector3fMap().cast<double>() - mean;
      covariance += delta * delta.transpose();
    }
    out[q] = plane_moments(covariance / static_cast<double>(neighbours.size())).curvature;
  }
  return out;
}

namespace {

// Algorithm 2 with intensity (use_intensity) or the plane offset as the second channel.
std::optional<HandleResult> detect_handle_with(const Scan& scan, const Door& door,
                                               const HandleParams& params, bool use_intensity) {
  const std::vector<int> search = handle_search_points(scan, door, params);
  if (static_cast<int>(search.size()) < params.min_handle_points) return std::nullopt;
  Eigen::Vector3d normal(door.normal.x(), door.normal.y(), 0);
  normal.normalize();
  const Eigen::Vector3d u_axis = Eigen::Vector3d::UnitZ().cross(normal);
  const double d = -normal.dot(door.center);

  std::vector<double> second(search.size());  // intensity, or the plane offset without it
  for (std::size_t k = 0; k < search.size(); ++k) {
    const auto i = static_cast<std::size_t>(search[k]);
    second[k] = use_intensity ? scan.intensity[i] : normal.dot(scan.points[i].cast<double>()) + d;
  }
  const ChebyshevCut cut_h = chebyshev_cut(second, params.alpha_max, params.alpha_step);
  // Curvature statistics from an even subsample of P_s (at most max_curvature_samples
  // points), curvature itself only where P_h already holds: P_c n P_h needs no more.
  const std::size_t stride = std::max<std::size_t>(
      1, search.size() / static_cast<std::size_t>(params.max_curvature_samples));
  std::vector<int> queries;
  for (std::size_t k = 0; k < search.size(); k += stride) queries.push_back(static_cast<int>(k));
  const std::size_t samples = queries.size();
  for (std::size_t k = 0; k < search.size(); ++k)
    if (cut_h.outside[k] && k % stride != 0) queries.push_back(static_cast<int>(k));
  const std::vector<double> curvature =
      surface_curvatures(scan.points, search, queries, params.curvature_radius_m);
  const ChebyshevCut cut_c =
      chebyshev_cut(std::vector<double>(curvature.begin(),
                                        curvature.begin() + static_cast<std::ptrdiff_t>(samples)),
                    params.alpha_max, params.alpha_step);
  std::vector<Eigen::Vector3f> candidates;  // P_f = P_c n P_h (eq. 3)
  for (std::size_t q = 0; q < queries.size(); ++q) {
    const auto k = static_cast<std::size_t>(queries[q]);
    if (!cut_h.outside[k]) continue;
    if (cut_c.sigma <= 0 || std::abs(curvature[q] - cut_c.mean) <= cut_c.alpha * cut_c.sigma)
      continue;
    candidates.push_back(scan.points[static_cast<std::size_t>(search[k])]);
  }

  std::optional<HandleResult> best;
  for (const auto& cluster :
       euclidean_clusters(candidates, params.cluster_tolerance_m, params.min_handle_points)) {
    // Best horizontal line along the door axis on the projected points: vote over heights.
    int inliers = 0;
    double line_z = 0;
    for (const int proposer : cluster) {
      const double z = candidates[static_cast<std::size_t>(proposer)].z();
      int votes = 0;
      for (const int j : cluster)
        votes +=
            std::abs(candidates[static_cast<std::size_t>(j)].z() - z) <= params.line_tolerance_m;
      if (votes > inliers) {
        inliers = votes;
        line_z = z;
      }
    }
    if (inliers < params.min_handle_points || (best && inliers <= best->line_inliers)) continue;
    double u_lo = std::numeric_limits<double>::max(), u_hi = std::numeric_limits<double>::lowest();
    double z_sum = 0, offset_sum = 0;
    int count = 0;
    for (const int j : cluster) {
      const Eigen::Vector3d p = candidates[static_cast<std::size_t>(j)].cast<double>();
      if (std::abs(p.z() - line_z) > params.line_tolerance_m) continue;
      u_lo = std::min(u_lo, u_axis.dot(p));
      u_hi = std::max(u_hi, u_axis.dot(p));
      z_sum += p.z();
      offset_sum += normal.dot(p) + d;
      ++count;
    }
    HandleResult result;
    result.used_intensity = use_intensity;
    result.candidate_points = static_cast<int>(candidates.size());
    result.line_inliers = inliers;
    // Middle of the line's extent: an oblique view samples a lever's near end more densely,
    // which would pull a mean towards it.
    const double u = 0.5 * (u_lo + u_hi), z = z_sum / count, offset = offset_sum / count;
    // Outliers of a plain leaf (noise, texture) lie on it; a handle stands off it.
    if (std::abs(offset) < params.min_standoff_m) continue;
    result.handle.position = u * u_axis + z * Eigen::Vector3d::UnitZ() + (offset - d) * normal;
    result.handle.axis = u_axis;
    const double quality = static_cast<double>(inliers) / (inliers + 10.0);
    result.handle.score = use_intensity ? 0.5 + 0.5 * quality : 0.5 * quality;
    result.handle.cue = use_intensity ? "intensity" : "geometry";
    result.handle.points = inliers;
    best = result;
  }
  return best;
}

}  // namespace

std::optional<HandleResult> detect_handle(const Scan& scan, const Door& door,
                                          const HandleParams& params) {
  if (scan.has_intensity()) {
    if (auto found = detect_handle_with(scan, door, params, true)) return found;
    // The paper's condition (section VII) is a distinguishable intensity: a metal lever on a
    // white leaf can reflect as much as the leaf, so fall back to the geometry channel.
  }
  return detect_handle_with(scan, door, params, false);
}

}  // namespace lintel::laser
