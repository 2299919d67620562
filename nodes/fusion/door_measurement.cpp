// One door measurement from one RGB-D frame (Kalman thesis, section 2.4; docs/fusion.md,
// "Measurement"): crop the depth by the door box, back-project it, voxel grid (2.4.1), RANSAC
// plane with a tight threshold (2.4.2; too few inliers -> the frame is skipped, e.g. a person
// in front), statistical outlier removal (2.4.3), then the box in the plane (2.4.4).
// Departures: the voxel grid is a hash grid over the crop (no full-frame cloud, no PCL copy);
// the outlier removal searches neighbours in a grid in the plane, not a k-d tree;
// the plane is refitted by least squares to the kept points; the box axes are the plane normal
// and the in-plane direction closest to world up (params.up), not free PCA axes, because a door
// is upright and a PCA of a partly seen leaf turns with what is seen; and with refine_edges the
// sides are placed on the depth steps around the leaf (door_edges.cpp) or on the box sides'
// rays, instead of the extent of the plane's points, which runs into the wall of a closed door
// (thesis 3.9.2, its ~12 cm error).
#include "nodes/fusion/door_measurement.hpp"

#include <pcl/ModelCoefficients.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "nodes/fusion/door_plane.hpp"

namespace lintel::fusion {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

bool fail(std::string* why, std::string message) {
  if (why) *why = std::move(message);
  return false;
}

bool check_inputs(const Depth& depth, const Camera& camera, const Box& box, std::string* why) {
  if (depth.metres.empty()) return fail(why, "empty depth image");
  if (depth.metres.type() != CV_32FC1) return fail(why, "depth is not CV_32FC1 metres");
  if (!camera.known || !(camera.fx > 0) || !(camera.fy > 0))
    return fail(why, "camera intrinsics unknown or not positive");
  if (camera.width != depth.metres.cols || camera.height != depth.metres.rows)
    return fail(why, "depth is " + std::to_string(depth.metres.cols) + "x" +
                         std::to_string(depth.metres.rows) + ", camera " +
                         std::to_string(camera.width) + "x" + std::to_string(camera.height));
  if (!std::isfinite(box.x0) || !std::isfinite(box.x1) || !std::isfinite(box.y0) ||
      !std::isfinite(box.y1) || box.x1 <= box.x0 || box.y1 <= box.y0)
    return fail(why, "empty or non-finite door box");
  return true;
}

// Back-projected depth of the (shrunk) box, voxelised into per-voxel centroids (2.4.1).
constexpr std::uint64_t kEmpty = ~std::uint64_t{0};  // no voxel key has all 64 bits set

Cloud::Ptr voxel_cloud(const Depth& depth, const Camera& camera, const Box& box,
                       const MeasurementParams& p, int* valid) {
  const double sx = p.box_shrink * (box.x1 - box.x0), sy = p.box_shrink * (box.y1 - box.y0);
  const int x0 = std::clamp(static_cast<int>(std::floor(box.x0 + sx)), 0, depth.metres.cols);
  const int x1 = std::clamp(static_cast<int>(std::ceil(box.x1 - sx)), 0, depth.metres.cols);
  const int y0 = std::clamp(static_cast<int>(std::floor(box.y0 + sy)), 0, depth.metres.rows);
  const int y1 = std::clamp(static_cast<int>(std::ceil(box.y1 - sy)), 0, depth.metres.rows);
  struct Sum {
    std::uint64_t key = kEmpty;
    float x = 0, y = 0, z = 0;  // sums of a few dozen returns: float keeps well under a micron
    int n = 0;
  };
  // Open addressing with linear probing, kept at most half full (doubled when it gets there),
  // so probes stay short; std::unordered_map's node per voxel was a fifth of the measurement's
  // time. The table is the thread's, kept between frames (a fresh one per frame cost page
  // faults), and only the slots a frame used are cleared after it.
  thread_local std::vector<Sum> table(4096);
  thread_local std::vector<std::size_t> used_slots;
  const std::size_t pixels = static_cast<std::size_t>(std::max(0, x1 - x0)) *
                             static_cast<std::size_t>(std::max(0, y1 - y0));
  if (table.size() < pixels / 8) {
    std::size_t capacity = table.size();
    while (capacity < pixels / 8) capacity *= 2;
    table.assign(capacity, Sum{});
  }
  used_slots.clear();
  std::size_t mask = table.size() - 1;
  int shift = 64;
  for (std::size_t c = table.size(); c > 1; c /= 2) --shift;
  // Fibonacci hashing: the top bits of k * 2^64 / phi (the low bits cluster neighbours).
  const auto slot_of = [&](std::uint64_t k) {
    std::size_t slot = static_cast<std::size_t>((k * 0x9E3779B97F4A7C15ull) >> shift);
    while (table[slot].key != kEmpty && table[slot].key != k) slot = (slot + 1) & mask;
    return slot;
  };
  const double inv = 1.0 / p.voxel_size;
  const double ifx = 1.0 / camera.fx, ify = 1.0 / camera.fy;
  std::uint64_t last_key = kEmpty;
  std::size_t last_slot = 0;
  *valid = 0;
  for (int y = y0; y < y1; ++y) {
    const float* row = depth.metres.ptr<float>(y);
    const double ry = (y - camera.cy) * ify;
    for (int x = x0; x < x1; ++x) {
      const double z = row[x];
      if (!std::isfinite(z) || z < p.min_depth || z > p.max_depth) continue;
      ++*valid;
      const double px = (x - camera.cx) * ifx * z, py = ry * z;
      // 21 bits per axis, offset so that +-10 km of voxels stay positive (so the conversion
      // truncates like floor).
      const auto key = [](double c) {
        return static_cast<std::uint64_t>(c + 1048576.0) & 0x1FFFFF;
      };
      const std::uint64_t k = key(px * inv) << 42 | key(py * inv) << 21 | key(z * inv);
      // Neighbouring pixels mostly fall in the same voxel (a 2 cm voxel spans 4 pixels at
      // 2.5 m, hundreds on a phone's depth upsampled to its colour camera): no lookup then.
      std::size_t slot = last_slot;
      if (k != last_key) {
        slot = slot_of(k);
        if (table[slot].key == kEmpty) {
          if (2 * (used_slots.size() + 1) > table.size()) {
            std::vector<Sum> old(table.size() * 2);
            old.swap(table);
            mask = table.size() - 1;
            --shift;
            for (std::size_t& u : used_slots) {
              const std::size_t to = slot_of(old[u].key);
              table[to] = old[u];
              u = to;
            }
            slot = slot_of(k);
          }
          table[slot].key = k;
          used_slots.push_back(slot);
        }
        last_key = k;
        last_slot = slot;
      }
      Sum& s = table[slot];
      s.x += static_cast<float>(px);
      s.y += static_cast<float>(py);
      s.z += static_cast<float>(z);
      ++s.n;
    }
  }
  auto cloud = std::make_shared<Cloud>();
  cloud->reserve(used_slots.size());
  for (const std::size_t u : used_slots) {
    Sum& s = table[u];
    const float n = static_cast<float>(s.n);
    cloud->push_back(pcl::PointXYZ(s.x / n, s.y / n, s.z / n));
    s = Sum{};
  }
  return cloud;
}

// Statistical outlier removal as pcl::StatisticalOutlierRemoval defines it (a point goes when
// the mean distance to its k nearest neighbours exceeds the mean of those over all points by
// stddev_mul standard deviations), with the neighbours searched in a 2D grid in the RANSAC
// plane (cells of one voxel, 5 x 5 cells around the point) instead of a k-d tree: the points
// are voxel centroids of a plane, ~1-2 per cell, so the k = 20 nearest lie within 2 cells for
// any point that is not itself isolated (missing neighbours count at the search radius, so an
// isolated point still gets a large mean). A tenth of the k-d tree's time on ~9000 points.
Cloud statistical_outlier_removal(const Cloud& points, const Eigen::Vector3d& normal, int k,
                                  double stddev_mul, double cell) {
  const Eigen::Vector3d helper =
      std::abs(normal.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d a = normal.cross(helper).normalized(), b = normal.cross(a);
  const std::size_t n = points.size();
  std::vector<int> cs(n), ct(n);
  int s_min = std::numeric_limits<int>::max(), t_min = s_min,
      s_max = std::numeric_limits<int>::min(), t_max = s_max;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p(points[i].x, points[i].y, points[i].z);
    cs[i] = static_cast<int>(std::floor(p.dot(a) / cell));
    ct[i] = static_cast<int>(std::floor(p.dot(b) / cell));
    s_min = std::min(s_min, cs[i]), s_max = std::max(s_max, cs[i]);
    t_min = std::min(t_min, ct[i]), t_max = std::max(t_max, ct[i]);
  }
  const int cols = s_max - s_min + 1, rows = t_max - t_min + 1;
  // Counting sort of the points by cell.
  std::vector<int> start(static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows) + 1, 0),
      order(n);
  const auto cell_of = [&](std::size_t i) {
    return static_cast<std::size_t>(ct[i] - t_min) * static_cast<std::size_t>(cols) +
           static_cast<std::size_t>(cs[i] - s_min);
  };
  for (std::size_t i = 0; i < n; ++i) ++start[cell_of(i) + 1];
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    order[static_cast<std::size_t>(fill[cell_of(i)]++)] = static_cast<int>(i);

  // The points in cell order, contiguous: the five cells s-2..s+2 of one row t are then one
  // run of this array, so each point's 5 x 5 neighbourhood is five runs.
  std::vector<Eigen::Vector3f> sorted(n);
  for (std::size_t j = 0; j < n; ++j)
    sorted[j] = points[static_cast<std::size_t>(order[j])].getVector3fMap();
  std::vector<double> mean_distance(n);
  std::vector<float> squared;
  squared.reserve(64);
  constexpr int kReach = 2;
  // In cell order, so that consecutive points share their neighbourhood in the cache; the point
  // itself is skipped by its position in that order.
  for (std::size_t at = 0; at < n; ++at) {
    const std::size_t i = static_cast<std::size_t>(order[at]);
    squared.clear();
    const Eigen::Vector3f p = sorted[at];
    const int s_lo = std::max(cs[i] - kReach, s_min), s_hi = std::min(cs[i] + kReach, s_max);
    for (int t = std::max(ct[i] - kReach, t_min); t <= std::min(ct[i] + kReach, t_max); ++t) {
      const std::size_t row = static_cast<std::size_t>(t - t_min) * static_cast<std::size_t>(cols);
      const std::size_t from =
          static_cast<std::size_t>(start[row + static_cast<std::size_t>(s_lo - s_min)]);
      const std::size_t to =
          static_cast<std::size_t>(start[row + static_cast<std::size_t>(s_hi - s_min) + 1]);
      for (std::size_t j = from; j < to; ++j)
        if (j != at) squared.push_back((sorted[j] - p).squaredNorm());
    }
    // Neighbours beyond the 5 x 5 cells are at least kReach cells away: the missing ones count
    // with that distance, so an isolated point gets the large mean a k-d tree would give it.
    // Only the sum of the k nearest matters, not their order: nth_element, not a sort.
    const std::size_t take = std::min(squared.size(), static_cast<std::size_t>(k));
    if (take > 0 && take < squared.size())
      std::nth_element(squared.begin(), squared.begin() + static_cast<std::ptrdiff_t>(take - 1),
                       squared.end());
    double sum = static_cast<double>(static_cast<std::size_t>(k) - take) * kReach * cell;
    for (std::size_t j = 0; j < take; ++j) sum += std::sqrt(squared[j]);
    mean_distance[i] = sum / static_cast<double>(k);
  }
  double sum = 0, sum_sq = 0;
  int finite = 0;
  for (const double d : mean_distance)
    if (std::isfinite(d)) sum += d, sum_sq += d * d, ++finite;
  Cloud kept;
  if (finite == 0) return kept;
  const double mean = sum / finite;
  const double stddev = std::sqrt(std::max(0.0, sum_sq / finite - mean * mean));
  const double limit = mean + stddev_mul * stddev;
  kept.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    if (mean_distance[i] <= limit) kept.push_back(points[i]);
  return kept;
}

// Least-squares plane of the kept points (centroid + the covariance's smallest eigenvector),
// oriented towards the camera, with in-plane axes from `up` (or the PCA's).
LeafPlane fit_leaf_plane(const Cloud& cloud, const MeasurementParams& p) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& q : cloud) mean += Eigen::Vector3d(q.x, q.y, q.z);
  mean /= static_cast<double>(cloud.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& q : cloud) {
    const Eigen::Vector3d r = Eigen::Vector3d(q.x, q.y, q.z) - mean;
    cov += r * r.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);  // ascending eigenvalues
  LeafPlane plane;
  plane.origin = mean;
  plane.n = eig.eigenvectors().col(0).normalized();
  if (plane.n.dot(mean) > 0) plane.n = -plane.n;  // towards the camera at the origin
  plane.d = -plane.n.dot(mean);
  Eigen::Vector3d v = p.up - p.up.dot(plane.n) * plane.n;
  if (v.norm() < 1e-3 * std::max(p.up.norm(), 1e-12) || p.up.norm() < 1e-9) {
    v = eig.eigenvectors().col(2);                     // the larger in-plane spread is the height
    if (v.dot(Eigen::Vector3d(0, -1, 0)) < 0) v = -v;  // image up, for want of better
  }
  plane.v = v.normalized();
  plane.u = plane.v.cross(plane.n);  // right as seen from the camera (n towards it)
  return plane;
}

// Indices of the voxels within `threshold` of `plane`.
pcl::Indices band_of(const Cloud& voxels, const LeafPlane& plane, double threshold) {
  pcl::Indices band;
  for (std::size_t i = 0; i < voxels.size(); ++i)
    if (std::abs(plane.offset(voxels[i].getVector3fMap().cast<double>())) <= threshold)
      band.push_back(static_cast<int>(i));
  return band;
}

}  // namespace

std::optional<DoorMeasurement> measure_door(const Depth& depth, const Camera& camera,
                                            const Box& door_box, const Box* handle_box,
                                            const MeasurementParams& params, std::string* why) {
  if (!check_inputs(depth, camera, door_box, why)) return std::nullopt;
  int valid = 0;
  const Cloud::Ptr voxels = voxel_cloud(depth, camera, door_box, params, &valid);
  if (static_cast<int>(voxels->size()) < std::max(params.min_inliers, 3)) {
    if (why)
      *why = std::to_string(voxels->size()) + " voxels from " + std::to_string(valid) +
             " depth pixels in the box, below min_inliers " + std::to_string(params.min_inliers);
    return std::nullopt;
  }

  // RANSAC plane (2.4.2), tight threshold: plane_threshold, or plane_sigmas axial noise sigmas
  // at the crop's median depth when that is larger (beyond ~2.5 m for a structured-light
  // sensor), else the noise alone pushes most voxels out. PCL's own least-squares refinement is
  // left off because the plane is refitted after the outlier removal anyway.
  std::vector<float> depths;
  depths.reserve(voxels->size());
  for (const auto& q : *voxels) depths.push_back(q.z);
  std::nth_element(depths.begin(), depths.begin() + static_cast<std::ptrdiff_t>(depths.size() / 2),
                   depths.end());
  const double z_median = depths[depths.size() / 2];
  const double sigma = params.axial_sigma_a + params.axial_sigma_b *
                                                  (z_median - params.axial_sigma_z0) *
                                                  (z_median - params.axial_sigma_z0);
  const double threshold = std::max(params.plane_threshold, params.plane_sigmas * sigma);
  // The hypotheses are scored on an evenly spread subset of at most ransac_sample voxels (the
  // support of a plane holding half of 16,000 voxels is as clear in 2,000 of them), then the
  // inliers are taken from all voxels: the cost of RANSAC no longer grows with the crop.
  Cloud::Ptr sample = voxels;
  if (params.ransac_sample > 0 && static_cast<int>(voxels->size()) > params.ransac_sample) {
    sample = std::make_shared<Cloud>();
    const double step = static_cast<double>(voxels->size()) / params.ransac_sample;
    sample->reserve(static_cast<std::size_t>(params.ransac_sample));
    for (int i = 0; i < params.ransac_sample; ++i)
      sample->push_back((*voxels)[static_cast<std::size_t>(i * step)]);
  }
  pcl::SACSegmentation<pcl::PointXYZ> sac;
  sac.setModelType(pcl::SACMODEL_PLANE);
  sac.setMethodType(pcl::SAC_RANSAC);
  sac.setDistanceThreshold(threshold);
  sac.setMaxIterations(params.ransac_iterations);
  sac.setOptimizeCoefficients(false);
  sac.setInputCloud(sample);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  sac.segment(inliers, coefficients);
  if (sample != voxels && coefficients.values.size() == 4) {
    // Inliers among all voxels, one least-squares refit to them and the inliers again (local
    // optimisation, as LO-RANSAC does): a hypothesis from the subset is a little off the best
    // one over all.
    LeafPlane hypothesis;
    const Eigen::Vector3d n(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
    inliers.indices.clear();
    if (n.norm() > 0) {
      hypothesis.n = n / n.norm();
      hypothesis.d = coefficients.values[3] / n.norm();
      inliers.indices = band_of(*voxels, hypothesis, threshold);
      if (inliers.indices.size() >= 3) {
        hypothesis = fit_leaf_plane(Cloud(*voxels, inliers.indices), params);
        inliers.indices = band_of(*voxels, hypothesis, threshold);
      }
    }
    for (int k = 0; k < 3; ++k)
      coefficients.values[static_cast<std::size_t>(k)] = static_cast<float>(hypothesis.n(k));
    coefficients.values[3] = static_cast<float>(hypothesis.d);
  }
  const int count = static_cast<int>(inliers.indices.size());
  const double fraction = static_cast<double>(count) / static_cast<double>(voxels->size());
  if (count < params.min_inliers || fraction < params.min_inlier_fraction) {
    if (why) {
      *why = std::to_string(count) + " of " + std::to_string(voxels->size()) +
             " points on the plane, below ";
      *why += count < params.min_inliers
                  ? "min_inliers " + std::to_string(params.min_inliers)
                  : "min_inlier_fraction " + std::to_string(params.min_inlier_fraction);
    }
    return std::nullopt;
  }

  // Statistical outlier removal (2.4.3) on the plane's points.
  const Cloud plane_points(*voxels, inliers.indices);
  Cloud kept;
  if (static_cast<int>(plane_points.size()) > params.outlier_neighbours) {
    const Eigen::Vector3d sac_normal(coefficients.values[0], coefficients.values[1],
                                     coefficients.values[2]);
    kept = statistical_outlier_removal(plane_points, sac_normal.normalized(),
                                       params.outlier_neighbours, params.outlier_stddev,
                                       params.voxel_size);
  } else {
    kept = plane_points;
  }
  if (kept.size() < 3) {
    fail(why, "no points left after the outlier removal");
    return std::nullopt;
  }
  LeafPlane plane = fit_leaf_plane(kept, params);
  // A least-squares fit to the inliers of a RANSAC plane keeps that plane's tilt (the inlier
  // band truncates the noise unevenly where the two planes part): refit to the voxels near the
  // current plane a few times, which settles on the plane the points are symmetric about.
  for (int iteration = 0; iteration < 3; ++iteration) {
    const Cloud band(*voxels, band_of(*voxels, plane, threshold));
    if (band.size() < 3) break;
    plane = fit_leaf_plane(band, params);
  }

  // The box in the plane (2.4.4): the kept points' extent along u and v ...
  double s0 = 1e300, s1 = -1e300, t0 = 1e300, t1 = -1e300;
  for (const auto& q : kept) {
    const Eigen::Vector2d st = plane.in_plane(Eigen::Vector3d(q.x, q.y, q.z));
    s0 = std::min(s0, st.x());
    s1 = std::max(s1, st.x());
    t0 = std::min(t0, st.y());
    t1 = std::max(t1, st.y());
  }
  DoorMeasurement m;
  // ... or, refined, each side on the leaf's depth step, else on the box side's ray.
  if (params.refine_edges) {
    const double xm = 0.5 * (door_box.x0 + door_box.x1) - 0.5,
                 ym = 0.5 * (door_box.y0 + door_box.y1) - 0.5;
    const auto side_coordinate = [&](BoxSide side, double fallback_pixel) -> std::optional<double> {
      const std::optional<double> found =
          find_leaf_edge(depth, camera, plane, door_box, side, params);
      const double pixel = found.value_or(fallback_pixel);
      const bool vertical = side == BoxSide::kLeft || side == BoxSide::kRight;
      const auto hit =
          vertical ? plane.ray_hit(camera, pixel, ym) : plane.ray_hit(camera, xm, pixel);
      if (!hit) return std::nullopt;
      if (found) ++m.edges_found;
      const Eigen::Vector2d st = plane.in_plane(*hit);
      return vertical ? st.x() : st.y();
    };
    // Box sides are pixel boundaries; in the pixel-centre convention of the rays they are at
    // x0 - 0.5 and x1 - 0.5.
    const auto l = side_coordinate(BoxSide::kLeft, door_box.x0 - 0.5);
    const auto r = side_coordinate(BoxSide::kRight, door_box.x1 - 0.5);
    const auto t = side_coordinate(BoxSide::kTop, door_box.y0 - 0.5);
    const auto b = side_coordinate(BoxSide::kBottom, door_box.y1 - 0.5);
    if (l && r && *r > *l) s0 = *l, s1 = *r;
    if (t && b && *t > *b) t0 = *b, t1 = *t;
  }

  m.width = s1 - s0;
  m.height = t1 - t0;
  m.center = plane.at(0.5 * (s0 + s1), 0.5 * (t0 + t1));
  m.normal = plane.n;
  m.corners = {plane.at(s0, t1), plane.at(s1, t1), plane.at(s1, t0), plane.at(s0, t0)};
  m.inliers = count;
  m.inlier_fraction = fraction;
  m.range = m.center.norm();
  const double margin = params.border_margin;
  m.complete = door_box.x0 >= margin && door_box.y0 >= margin &&
               door_box.x1 <= camera.width - margin && door_box.y1 <= camera.height - margin;
  if (handle_box) {
    m.handle = handle_centre(depth, camera, plane, *handle_box, params);
    if (!m.handle) {
      m.handle = plane.ray_hit(camera, 0.5 * (handle_box->x0 + handle_box->x1) - 0.5,
                               0.5 * (handle_box->y0 + handle_box->y1) - 0.5);
      m.handle_on_plane = m.handle.has_value();
    }
  }
  return m;
}

}  // namespace lintel::fusion
