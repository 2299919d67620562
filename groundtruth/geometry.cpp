#include "groundtruth/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace lintel::groundtruth {

double axis_angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double norms = a.norm() * b.norm();
  if (norms <= 0) return 90.0;
  const double cosine = std::min(1.0, std::abs(a.dot(b)) / norms);
  return std::acos(cosine) * 180.0 / M_PI;
}

Eigen::Vector3d horizontal(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), 0.0};
}

std::vector<std::pair<int, int>> greedy_match(std::vector<MatchCandidate> candidates) {
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const MatchCandidate& a, const MatchCandidate& b) {
                     if (a.cost != b.cost) return a.cost < b.cost;
                     return a.prediction < b.prediction;
                   });
  std::vector<std::pair<int, int>> pairs;
  std::vector<int> used_predictions, used_truths;
  for (const MatchCandidate& c : candidates) {
    if (std::find(used_predictions.begin(), used_predictions.end(), c.prediction) !=
            used_predictions.end() ||
        std::find(used_truths.begin(), used_truths.end(), c.truth) != used_truths.end())
      continue;
    used_predictions.push_back(c.prediction);
    used_truths.push_back(c.truth);
    pairs.emplace_back(c.prediction, c.truth);
  }
  return pairs;
}

Summary summarize(std::vector<double> values) {
  Summary s;
  s.count = static_cast<int>(values.size());
  if (values.empty()) {
    s.mean = s.median = s.max = s.p90 = std::nan("");
    return s;
  }
  std::sort(values.begin(), values.end());
  double sum = 0;
  for (double v : values) sum += v;
  s.mean = sum / static_cast<double>(values.size());
  const std::size_t mid = values.size() / 2;
  s.median = values.size() % 2 == 1 ? values[mid] : 0.5 * (values[mid - 1] + values[mid]);
  s.max = values.back();
  const auto rank = static_cast<std::size_t>(std::ceil(0.9 * static_cast<double>(values.size())));
  s.p90 = values[std::max<std::size_t>(rank, 1) - 1];
  return s;
}

std::string fixed(double value, int digits) {
  if (!std::isfinite(value)) return "–";
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  std::string out = text;
  if (out == "-0" || out.find_first_not_of("-0.") == std::string::npos) {
    if (!out.empty() && out[0] == '-') out.erase(0, 1);
  }
  return out;
}

std::string percent(int part, int whole) {
  if (whole <= 0) return "–";
  return fixed(100.0 * part / whole, 1);
}

double rate(int part, int whole) {
  return whole > 0 ? static_cast<double>(part) / whole : 0.0;
}

}  // namespace lintel::groundtruth
