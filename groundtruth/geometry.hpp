// Small helpers shared by the metrics: angles between axes, horizontal projections,
// one-to-one greedy matching, summary statistics and number formatting for the tables.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <utility>
#include <vector>

namespace lintel::groundtruth {

// Slack for "<=" tolerance tests, so a value that is the tolerance up to rounding (1.03 - 1.0)
// passes: far below any sensor's resolution.
inline constexpr double kToleranceSlack = 1e-9;

// Angle in degrees between two directions as lines (sign ignored): 0..90. A detector may
// report either face of a door or doorway, so normals are compared as axes.
double axis_angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

// The x, y part of v (z = 0): positions and directions on the floor plane.
Eigen::Vector3d horizontal(const Eigen::Vector3d& v);

// A possible prediction / ground-truth pair and its cost (lower is better).
struct MatchCandidate {
  int prediction = 0;
  int truth = 0;
  double cost = 0;
};

// Takes candidates in increasing cost (ties: lower prediction index first) and keeps a pair
// when neither side is taken yet. Returns (prediction, truth) pairs.
std::vector<std::pair<int, int>> greedy_match(std::vector<MatchCandidate> candidates);

struct Summary {
  int count = 0;
  double mean = 0, median = 0, max = 0;
  double p90 = 0;  // 90th percentile, nearest rank
};
Summary summarize(std::vector<double> values);

// Fixed-point text: fixed(0.8, 1) = "0.8"; NaN gives "–".
std::string fixed(double value, int digits);
// 100 * part / whole with one decimal, "–" when whole is 0 (as the paper's tables print it).
std::string percent(int part, int whole);
double rate(int part, int whole);  // part / whole, 0 when whole is 0

}  // namespace lintel::groundtruth
