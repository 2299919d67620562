#include "groundtruth/tag_subpixel.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

namespace lintel::groundtruth {
namespace {

// 8-bit value -> linear light (sRGB transfer curve), or value / 255.
struct Linearize {
  std::array<double, 256> table{};
  explicit Linearize(bool srgb) {
    for (int i = 0; i < 256; ++i) {
      const double v = i / 255.0;
      table[static_cast<std::size_t>(i)] =
          !srgb ? v : (v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4));
    }
  }
};

// Bilinear sample at (x, y) in the OpenCV convention; nullopt outside the image.
std::optional<double> sample(const GrayView& image, const Linearize& lin, double x, double y) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= image.width || y0 + 1 >= image.height) return std::nullopt;
  const double fx = x - x0, fy = y - y0;
  auto at = [&](int xx, int yy) {
    return lin
        .table[image.data[static_cast<std::size_t>(yy) * static_cast<std::size_t>(image.stride) +
                          static_cast<std::size_t>(xx)]];
  };
  return (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x0 + 1, y0)) +
         fy * ((1 - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1));
}

struct Line {
  Eigen::Vector2d point, direction;
};

// Points of one outer edge from `a` to `b`; `outward` points from the black border to the white
// surround. `reach` px are read on each side.
std::optional<Line> measure_edge(const GrayView& image, const Linearize& lin,
                                 const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                 const Eigen::Vector2d& outward, double reach) {
  const double length = (b - a).norm();
  const int samples = static_cast<int>(std::floor(0.8 * length));
  if (samples < 6) return std::nullopt;
  constexpr double kStep = 0.1;
  const int steps = static_cast<int>(std::round(reach / kStep));
  std::vector<Eigen::Vector2d> points;
  std::vector<double> profile(static_cast<std::size_t>(2 * steps + 1));
  for (int i = 0; i < samples; ++i) {
    const Eigen::Vector2d on_edge = a + (b - a) * (0.1 + 0.8 * (i + 0.5) / samples);
    bool inside_image = true;
    for (int s = -steps; s <= steps && inside_image; ++s) {
      const Eigen::Vector2d p = on_edge + outward * (s * kStep);
      const std::optional<double> v = sample(image, lin, p.x(), p.y());
      if (!v)
        inside_image = false;
      else
        profile[static_cast<std::size_t>(s + steps)] = *v;
    }
    if (!inside_image) continue;
    // Plateaus: the inner and outer thirds of the profile.
    double dark = 0, light = 0;
    const int third = std::max(1, steps / 3);
    for (int k = 0; k < third; ++k) {
      dark += profile[static_cast<std::size_t>(k)];
      light += profile[profile.size() - 1 - static_cast<std::size_t>(k)];
    }
    dark /= third;
    light /= third;
    if (light - dark < 0.08) continue;  // too little contrast (linear light)
    // Edge position from the area under the normalised profile: for a step at e blurred by
    // any symmetric kernel, the integral of (v - dark) / (light - dark) from -reach to +reach
    // is reach - e. Unlike a halfway crossing it has no bias from pixel sampling.
    double area = 0;
    for (std::size_t k = 0; k + 1 < profile.size(); ++k) {
      const double n0 = std::clamp((profile[k] - dark) / (light - dark), 0.0, 1.0);
      const double n1 = std::clamp((profile[k + 1] - dark) / (light - dark), 0.0, 1.0);
      area += 0.5 * (n0 + n1) * kStep;
    }
    const std::optional<double> crossing = steps * kStep - area;
    if (crossing) points.push_back(on_edge + outward * *crossing);
  }
  if (static_cast<int>(points.size()) < std::max(6, samples / 2)) return std::nullopt;
  auto fit = [](const std::vector<Eigen::Vector2d>& pts) {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& p : pts) mean += p;
    mean /= static_cast<double>(pts.size());
    Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
    for (const auto& p : pts) scatter += (p - mean) * (p - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(scatter);
    return Line{mean, eig.eigenvectors().col(1)};
  };
  Line line = fit(points);
  std::vector<Eigen::Vector2d> kept;
  const Eigen::Vector2d normal(-line.direction.y(), line.direction.x());
  for (const auto& p : points)
    if (std::abs(normal.dot(p - line.point)) <= 0.3) kept.push_back(p);
  if (static_cast<int>(kept.size()) < std::max(6, samples / 2)) return std::nullopt;
  return fit(kept);
}

std::optional<Eigen::Vector2d> intersect(const Line& l1, const Line& l2) {
  Eigen::Matrix2d A;
  A.col(0) = l1.direction;
  A.col(1) = -l2.direction;
  if (std::abs(A.determinant()) < 1e-6) return std::nullopt;
  const Eigen::Vector2d t = A.colPivHouseholderQr().solve(l2.point - l1.point);
  return l1.point + t.x() * l1.direction;
}

}  // namespace

bool refine_tag_corners(const GrayView& image, std::array<Eigen::Vector2d, 4>& corners,
                        int border_cells, bool srgb) {
  static const Linearize kSrgb(true), kLinear(false);
  const Linearize& lin = srgb ? kSrgb : kLinear;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const auto& c : corners) centre += c;
  centre /= 4.0;
  double perimeter = 0;
  for (std::size_t i = 0; i < 4; ++i) perimeter += (corners[(i + 1) % 4] - corners[i]).norm();
  // Half a border cell on each side: stays on the black border inside and on the white ring
  // (at least one cell wide in the tag image) outside.
  const double cell = perimeter / 4.0 / std::max(1, border_cells);
  const double reach = std::clamp(0.5 * cell, 1.0, 4.0);
  if (cell < 2.5) return false;  // a cell under 2.5 px leaves no plateau to read
  std::array<Line, 4> lines;
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector2d& a = corners[i];
    const Eigen::Vector2d& b = corners[(i + 1) % 4];
    Eigen::Vector2d outward(-(b - a).y(), (b - a).x());
    outward.normalize();
    if (outward.dot(0.5 * (a + b) - centre) < 0) outward = -outward;
    const std::optional<Line> line = measure_edge(image, lin, a, b, outward, reach);
    if (!line) return false;
    lines[i] = *line;
  }
  std::array<Eigen::Vector2d, 4> refined;
  for (std::size_t i = 0; i < 4; ++i) {
    // Corner i lies between edge i-1 (from corner i-1 to i) and edge i (from i to i+1).
    const std::optional<Eigen::Vector2d> p = intersect(lines[(i + 3) % 4], lines[i]);
    if (!p || (*p - corners[i]).norm() > 1.5) return false;  // a large jump is a bad fit
    refined[i] = *p;
  }
  corners = refined;
  return true;
}

}  // namespace lintel::groundtruth
