// Hand-written SVG line and scatter plots for the evaluation reports: axes with ticks at
// round numbers, axis labels, a title and a legend. No external tools.
#pragma once

#include <string>
#include <vector>

namespace lintel::groundtruth {

struct PlotSeries {
  std::string name;
  std::vector<double> x, y;
  bool lines = true;  // false: markers only (scatter)
};

struct Plot {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
};

std::string render_svg(const Plot& plot);

// Tick positions at 1, 2 or 5 x 10^k covering [lo, hi], about `count` of them.
std::vector<double> nice_ticks(double lo, double hi, int count);

}  // namespace lintel::groundtruth
