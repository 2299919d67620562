// Robust vertical planes per cluster (Rusu et al. 2009, section IV: "fitting a plane model
// to it using a RMSAC robust estimator"). Written here rather than with pcl::SACSegmentation:
// since door planes have n . Z ~ 0, a vertical plane is fixed by two points' horizontal
// projections, so each hypothesis is a 2-point line in (x, y); hypotheses are scored by the
// M-estimator (MSAC) truncated quadratic cost after a randomised T(1,1) pre-test on one
// random point (the "randomised" of RMSAC), with a fixed seed so results are repeatable.
// (pcl's SACMODEL_PARALLEL_PLANE samples 3-point planes and rejects most of them as not
// vertical, printing an error per rejection.) The inliers are then refitted by least
// squares with the normal kept horizontal. Departure: the fit is repeated on the outliers
// (up to max_planes_per_cluster) so that a leaf ajar by 10-30 degrees, which touches its
// wall at the hinge and so shares its cluster, gets its own plane; and the threshold is
// tighter (2 cm, twice the UTM-30's 1 cm range sigma) than the paper's 4 cm.
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <random>

#include "nodes/laser/door_candidates.hpp"

namespace lintel::laser {
namespace {

// Least-squares vertical plane: the line of the inliers' horizontal projection.
bool refit_vertical(const std::vector<Eigen::Vector3f>& points, const std::vector<int>& inliers,
                    const Eigen::Vector3f& viewpoint, VerticalPlane& plane) {
  if (inliers.size() < 3) return false;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const int i : inliers) mean += points[static_cast<std::size_t>(i)].head<2>().cast<double>();
  mean /= static_cast<double>(inliers.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const int i : inliers) {
    const Eigen::Vector2d q = points[static_cast<std::size_t>(i)].head<2>().cast<double>() - mean;
    scatter += q * q.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(scatter);
  const Eigen::Vector2d n2 = solver.eigenvectors().col(0).normalized();
  plane.normal = Eigen::Vector3d(n2.x(), n2.y(), 0);
  plane.d = -n2.dot(mean);
  if (plane.offset(viewpoint.cast<double>()) < 0) {
    plane.normal = -plane.normal;
    plane.d = -plane.d;
  }
  return true;
}

// Best 2-point vertical line of `indices` by MSAC cost; false when no hypothesis was valid.
bool rmsac_vertical(const std::vector<Eigen::Vector3f>& points, const std::vector<int>& indices,
                    double threshold, int iterations, std::mt19937& rng, Eigen::Vector2d& n_best,
                    double& d_best) {
  std::uniform_int_distribution<std::size_t> pick(0, indices.size() - 1);
  const double t2 = threshold * threshold;
  double best_cost = std::numeric_limits<double>::max();
  bool found = false;
  const auto xy = [&](std::size_t k) {
    return points[static_cast<std::size_t>(indices[k])].head<2>().cast<double>();
  };
  for (int it = 0; it < iterations; ++it) {
    const Eigen::Vector2d a = xy(pick(rng)), b = xy(pick(rng));
    const Eigen::Vector2d direction = b - a;
    if (direction.norm() < 0.05) continue;  // too close to define a direction
    const Eigen::Vector2d n = Eigen::Vector2d(-direction.y(), direction.x()).normalized();
    const double d = -n.dot(a);
    const double pretest = n.dot(xy(pick(rng))) + d;  // T(1,1): one random point must fit
    if (pretest * pretest > t2 && it % 4 != 0) continue;
    double cost = 0;
    for (std::size_t k = 0; k < indices.size() && cost < best_cost; ++k) {
      const double r = n.dot(xy(k)) + d;
      cost += std::min(r * r, t2);
    }
    if (cost < best_cost) {
      best_cost = cost;
      n_best = n;
      d_best = d;
      found = true;
    }
  }
  return found;
}

}  // namespace

std::vector<VerticalPlane> fit_vertical_planes(const std::vector<Eigen::Vector3f>& points,
                                               const std::vector<int>& cluster,
                                               const Eigen::Vector3f& viewpoint,
                                               const DoorParams& params) {
  std::vector<VerticalPlane> planes;
  std::vector<int> remaining = cluster;
  std::mt19937 rng(12345u + static_cast<unsigned>(cluster.size()));
  while (static_cast<int>(planes.size()) < params.max_planes_per_cluster &&
         static_cast<int>(remaining.size()) >= params.min_plane_points) {
    Eigen::Vector2d n2;
    double d2 = 0;
    if (!rmsac_vertical(points, remaining, params.plane_threshold_m, 200, rng, n2, d2)) break;
    std::vector<int> first;
    for (const int i : remaining) {
      const double r = n2.dot(points[static_cast<std::size_t>(i)].head<2>().cast<double>()) + d2;
      if (std::abs(r) <= params.plane_threshold_m) first.push_back(i);
    }
    if (static_cast<int>(first.size()) < params.min_plane_points) break;
    VerticalPlane plane;
    if (!refit_vertical(points, first, viewpoint, plane)) break;
    // Inliers of the refitted plane, so that the remainder is what the plane does not explain.
    std::vector<int> rest;
    for (const int i : remaining) {
      const double distance =
          std::abs(plane.offset(points[static_cast<std::size_t>(i)].cast<double>()));
      (distance <= params.plane_threshold_m ? plane.inliers : rest).push_back(i);
    }
    if (static_cast<int>(plane.inliers.size()) < params.min_plane_points) break;
    planes.push_back(std::move(plane));
    remaining = std::move(rest);
  }
  return planes;
}

}  // namespace lintel::laser
