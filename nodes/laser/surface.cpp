// Voxel pass, full-resolution normals, the perpendicular-to-Z filter and Euclidean
// clustering (Rusu et al. 2009, section IV). Departures: a voxel hash replaces the paper's
// octree and per-point kd-tree searches. Each voxel keeps the first and second moments of
// its full-resolution points, so the normal of a downsampled point is the least-squares
// plane of all original points in its 3x3x3 voxel neighbourhood (the paper's P_i^k "from
// the original cloud P") at the cost of 27 small sums instead of a radius search.
#include "nodes/laser/surface.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace lintel::laser {
namespace {

constexpr double kPi = 3.14159265358979323846;

// 21 bits per axis: +-1M voxels, i.e. +-31 km at 3 cm, far beyond any laser range.
std::uint64_t voxel_key(int ix, int iy, int iz) {
  constexpr int kBias = 1 << 20;
  return (static_cast<std::uint64_t>(ix + kBias) << 42) |
         (static_cast<std::uint64_t>(iy + kBias) << 21) | static_cast<std::uint64_t>(iz + kBias);
}

struct Moments {
  double count = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  void add(const Eigen::Vector3d& p) {
    count += 1;
    sum += p;
    outer += p * p.transpose();
  }
  void add(const Moments& m) {
    count += m.count;
    sum += m.sum;
    outer += m.outer;
  }
};

}  // namespace

PlaneMoments plane_moments(const Eigen::Matrix3d& covariance) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(covariance);
  const Eigen::Vector3d lambda = solver.eigenvalues().cwiseMax(0.0);  // increasing
  PlaneMoments out;
  out.normal = solver.eigenvectors().col(0).normalized();
  const double total = lambda.sum();
  out.curvature = total > 0 ? lambda[0] / total : 0.0;
  return out;
}

SurfacePoints vertical_surface_points(const Scan& scan, const SurfaceParams& params) {
  SurfacePoints out;
  if (scan.points.empty()) return out;
  const double inverse_leaf = 1.0 / params.leaf_m;
  std::unordered_map<std::uint64_t, int> index;
  index.reserve(scan.points.size() / 4 + 16);
  std::vector<Moments> voxels;
  std::vector<Eigen::Vector3i> cells;
  for (const Eigen::Vector3f& pf : scan.points) {
    const Eigen::Vector3d p = pf.cast<double>();
    const Eigen::Vector3i c((p * inverse_leaf).array().floor().cast<int>());
    const auto [it, inserted] =
        index.try_emplace(voxel_key(c.x(), c.y(), c.z()), static_cast<int>(voxels.size()));
    if (inserted) {
      voxels.emplace_back();
      cells.push_back(c);
    }
    voxels[static_cast<std::size_t>(it->second)].add(p);
  }

  const double max_abs_nz = std::sin(params.vertical_tolerance_deg * kPi / 180.0);
  const Eigen::Vector3d viewpoint = scan.viewpoint.cast<double>();
  std::vector<signed char> keep(voxels.size(), 0);
  std::vector<Eigen::Vector3f> normals(voxels.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, voxels.size(), 512),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i < range.end(); ++i) {
                        Moments neighbourhood;
                        const Eigen::Vector3i& c = cells[i];
                        for (int dx = -1; dx <= 1; ++dx)
                          for (int dy = -1; dy <= 1; ++dy)
                            for (int dz = -1; dz <= 1; ++dz) {
                              const auto it =
                                  index.find(voxel_key(c.x() + dx, c.y() + dy, c.z() + dz));
                              if (it != index.end())
                                neighbourhood.add(voxels[static_cast<std::size_t>(it->second)]);
                            }
                        if (neighbourhood.count < params.min_neighbourhood_points) continue;
                        const Eigen::Vector3d mean = neighbourhood.sum / neighbourhood.count;
                        const Eigen::Matrix3d covariance =
                            neighbourhood.outer / neighbourhood.count - mean * mean.transpose();
                        Eigen::Vector3d n = plane_moments(covariance).normal;
                        const Eigen::Vector3d centroid = voxels[i].sum / voxels[i].count;
                        if (n.dot(viewpoint - centroid) < 0) n = -n;  // eq. (1)
                        if (std::abs(n.z()) > max_abs_nz) continue;
                        normals[i] = n.cast<float>();
                        keep[i] = 1;
                      }
                    });
  for (std::size_t i = 0; i < voxels.size(); ++i) {
    if (!keep[i]) continue;
    out.points.push_back((voxels[i].sum / voxels[i].count).cast<float>());
    out.normals.push_back(normals[i]);
  }
  return out;
}

std::vector<std::vector<int>> euclidean_clusters(const std::vector<Eigen::Vector3f>& points,
                                                 double tolerance_m, int min_points) {
  std::vector<std::vector<int>> clusters;
  if (points.empty()) return clusters;
  const double inverse_cell = 1.0 / tolerance_m;
  const auto cell_of = [&](const Eigen::Vector3f& p) {
    return Eigen::Vector3i((p.cast<double>() * inverse_cell).array().floor().cast<int>());
  };
  std::unordered_map<std::uint64_t, std::vector<int>> grid;
  grid.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3i c = cell_of(points[i]);
    grid[voxel_key(c.x(), c.y(), c.z())].push_back(static_cast<int>(i));
  }
  const float tolerance2 = static_cast<float>(tolerance_m * tolerance_m);
  std::vector<char> visited(points.size(), 0);
  std::vector<int> frontier;
  for (std::size_t seed = 0; seed < points.size(); ++seed) {
    if (visited[seed]) continue;
    std::vector<int> cluster{static_cast<int>(seed)};
    visited[seed] = 1;
    frontier.assign(1, static_cast<int>(seed));
    while (!frontier.empty()) {
      const int i = frontier.back();
      frontier.pop_back();
      const Eigen::Vector3f& p = points[static_cast<std::size_t>(i)];
      const Eigen::Vector3i c = cell_of(p);
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            const auto it = grid.find(voxel_key(c.x() + dx, c.y() + dy, c.z() + dz));
            if (it == grid.end()) continue;
            for (const int j : it->second) {
              if (visited[static_cast<std::size_t>(j)]) continue;
              if ((points[static_cast<std::size_t>(j)] - p).squaredNorm() > tolerance2) continue;
              visited[static_cast<std::size_t>(j)] = 1;
              cluster.push_back(j);
              frontier.push_back(j);
            }
          }
    }
    if (static_cast<int>(cluster.size()) >= min_points) clusters.push_back(std::move(cluster));
  }
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return clusters;
}

}  // namespace lintel::laser
