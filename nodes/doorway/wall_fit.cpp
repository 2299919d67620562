// Dominant vertical wall by RANSAC (wheelchair paper, section III "Wall Detection", Algorithm 1
// line 4). The paper fits ax + by + cz + d = 0 parallel to the vertical axis with PCL's RANSAC;
// a vertical plane is a line in the xy projection, so two points make a hypothesis and the
// inlier test is one 2-D distance. Departure: hypotheses are scored on a fixed random sample of
// at most kScoreSample candidates, and the winner is refined by a least-squares line through
// all its inliers (the paper uses the RANSAC model as it is).
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <random>

#include "nodes/doorway/doorway_detector.hpp"

namespace lintel::doorway {
namespace {

constexpr std::size_t kScoreSample = 3000;
constexpr double kMinBaseline = 0.2;  // m: closer point pairs give badly conditioned normals

int count_inliers(const std::vector<Eigen::Vector3f>& points, const std::vector<int>& indices,
                  const WallPlane& wall, double band_m) {
  int count = 0;
  for (const int i : indices)
    count += std::abs(wall.distance(points[static_cast<std::size_t>(i)])) <= band_m;
  return count;
}

// Total least squares line through the inliers' xy: normal = least-variance direction.
std::optional<WallPlane> refine(const std::vector<Eigen::Vector3f>& points,
                                const std::vector<int>& inliers) {
  if (inliers.size() < 2) return std::nullopt;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const int i : inliers) mean += points[static_cast<std::size_t>(i)].head<2>().cast<double>();
  mean /= static_cast<double>(inliers.size());
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  for (const int i : inliers) {
    const Eigen::Vector2d v = points[static_cast<std::size_t>(i)].head<2>().cast<double>() - mean;
    covariance += v * v.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(covariance);
  WallPlane wall;
  wall.normal = solver.eigenvectors().col(0).normalized();
  wall.offset = -wall.normal.dot(mean);
  return wall;
}

}  // namespace

std::optional<WallPlane> fit_vertical_wall(const std::vector<Eigen::Vector3f>& points,
                                           const std::vector<int>& candidates, double band_m,
                                           int iterations, int min_inliers, std::uint32_t seed,
                                           std::vector<int>& inliers) {
  inliers.clear();
  if (candidates.size() < 2 || static_cast<int>(candidates.size()) < min_inliers)
    return std::nullopt;
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, candidates.size() - 1);
  std::vector<int> score_sample;
  if (candidates.size() <= kScoreSample) {
    score_sample = candidates;
  } else {
    score_sample.reserve(kScoreSample);
    for (std::size_t k = 0; k < kScoreSample; ++k) score_sample.push_back(candidates[pick(rng)]);
  }
  std::optional<WallPlane> best;
  int best_score = 0;
  for (int it = 0; it < iterations; ++it) {
    const Eigen::Vector2d a =
        points[static_cast<std::size_t>(candidates[pick(rng)])].head<2>().cast<double>();
    const Eigen::Vector2d b =
        points[static_cast<std::size_t>(candidates[pick(rng)])].head<2>().cast<double>();
    const Eigen::Vector2d along = b - a;
    const double length = along.norm();
    if (length < kMinBaseline) continue;
    WallPlane hypothesis;
    hypothesis.normal = Eigen::Vector2d(-along.y(), along.x()) / length;
    hypothesis.offset = -hypothesis.normal.dot(a);
    const int score = count_inliers(points, score_sample, hypothesis, band_m);
    if (score > best_score) {
      best_score = score;
      best = hypothesis;
    }
  }
  if (!best) return std::nullopt;
  auto select = [&](const WallPlane& wall, std::vector<int>& out) {
    out.clear();
    for (const int i : candidates)
      if (std::abs(wall.distance(points[static_cast<std::size_t>(i)])) <= band_m) out.push_back(i);
  };
  select(*best, inliers);
  if (const auto refined = refine(points, inliers)) {
    std::vector<int> refined_inliers;
    select(*refined, refined_inliers);
    if (refined_inliers.size() >= inliers.size()) {
      best = refined;
      inliers.swap(refined_inliers);
    }
  }
  if (static_cast<int>(inliers.size()) < min_inliers) {
    inliers.clear();
    return std::nullopt;
  }
  return best;
}

void face_towards(WallPlane& wall, const Eigen::Vector2d& viewpoint) {
  if (wall.normal.dot(viewpoint) + wall.offset < 0) {
    wall.normal = -wall.normal;
    wall.offset = -wall.offset;
  }
}

}  // namespace lintel::doorway
