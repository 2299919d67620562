#include "groundtruth/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace lintel::groundtruth {

namespace {

constexpr double kWidth = 720, kHeight = 420;
constexpr double kLeft = 70, kRight = 170, kTop = 40, kBottom = 55;  // margins
const char* const kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};

std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string num(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", value);
  return text;
}

std::string tick_label(double value, double step) {
  char text[32];
  const int digits = step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step)));
  std::snprintf(text, sizeof text, "%.*f", digits, std::abs(value) < step * 1e-6 ? 0.0 : value);
  return text;
}

std::string text_at(double x, double y, const std::string& text, const char* anchor, int size = 12,
                    const std::string& extra = "") {
  std::string out = "<text x=\"" + num(x) + "\" y=\"" + num(y) + "\" font-size=\"";
  out += std::to_string(size);
  out += "\" text-anchor=\"";
  out += anchor;
  out += "\"" + extra + ">" + escape(text) + "</text>\n";
  return out;
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int count) {
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / std::max(1, count);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * magnitude;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  const double first = std::ceil(lo / step - 1e-9);
  for (int i = 0; (first + i) * step <= hi + step * 1e-9; ++i) ticks.push_back((first + i) * step);
  return ticks;
}

std::string render_svg(const Plot& plot) {
  double x_lo = INFINITY, x_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
  for (const auto& s : plot.series)
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x_lo = std::min(x_lo, s.x[i]);
      x_hi = std::max(x_hi, s.x[i]);
      y_lo = std::min(y_lo, s.y[i]);
      y_hi = std::max(y_hi, s.y[i]);
    }
  if (!std::isfinite(x_lo)) x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;
  y_lo = std::min(y_lo, 0.0);  // errors and rates read best from zero
  if (x_hi - x_lo < 1e-12) x_lo -= 0.5, x_hi += 0.5;
  if (y_hi - y_lo < 1e-12) y_hi = y_lo + 1;
  // Ticks, extended by one step where the data reach past the last round number.
  auto covering = [](double lo, double hi, int count) {
    std::vector<double> ticks = nice_ticks(lo, hi, count);
    const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1;
    if (ticks.front() > lo + step * 1e-9) ticks.insert(ticks.begin(), ticks.front() - step);
    if (ticks.back() < hi - step * 1e-9) ticks.push_back(ticks.back() + step);
    return ticks;
  };
  const std::vector<double> xt = covering(x_lo, x_hi, 8), yt = covering(y_lo, y_hi, 6);
  x_lo = std::min(x_lo, xt.front());
  x_hi = std::max(x_hi, xt.back());
  y_lo = std::min(y_lo, yt.front());
  y_hi = std::max(y_hi, yt.back());
  const double plot_w = kWidth - kLeft - kRight, plot_h = kHeight - kTop - kBottom;
  auto px = [&](double x) { return kLeft + (x - x_lo) / (x_hi - x_lo) * plot_w; };
  auto py = [&](double y) { return kTop + plot_h - (y - y_lo) / (y_hi - y_lo) * plot_h; };

  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(kWidth) +
                    "\" height=\"" + num(kHeight) + "\" font-family=\"sans-serif\">\n";
  svg += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg += text_at(kWidth / 2, 22, plot.title, "middle", 15);
  const double step_x = xt.size() > 1 ? xt[1] - xt[0] : 1,
               step_y = yt.size() > 1 ? yt[1] - yt[0] : 1;
  for (double t : xt) {
    svg += "<line x1=\"" + num(px(t)) + "\" y1=\"" + num(kTop) + "\" x2=\"" + num(px(t)) +
           "\" y2=\"" + num(kTop + plot_h) + "\" stroke=\"#e0e0e0\"/>\n";
    svg += text_at(px(t), kTop + plot_h + 18, tick_label(t, step_x), "middle", 11);
  }
  for (double t : yt) {
    svg += "<line x1=\"" + num(kLeft) + "\" y1=\"" + num(py(t)) + "\" x2=\"" + num(kLeft + plot_w) +
           "\" y2=\"" + num(py(t)) + "\" stroke=\"#e0e0e0\"/>\n";
    svg += text_at(kLeft - 6, py(t) + 4, tick_label(t, step_y), "end", 11);
  }
  svg += "<rect x=\"" + num(kLeft) + "\" y=\"" + num(kTop) + "\" width=\"" + num(plot_w) +
         "\" height=\"" + num(plot_h) + "\" fill=\"none\" stroke=\"black\"/>\n";
  svg += text_at(kLeft + plot_w / 2, kHeight - 12, plot.x_label, "middle", 13);
  const std::string rotate = " transform=\"rotate(-90 18 " + num(kTop + plot_h / 2) + ")\"";
  svg += text_at(18, kTop + plot_h / 2, plot.y_label, "middle", 13, rotate);

  for (std::size_t k = 0; k < plot.series.size(); ++k) {
    const PlotSeries& s = plot.series[k];
    const std::string colour = kColours[k % (sizeof kColours / sizeof kColours[0])];
    std::string points;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      points += num(px(s.x[i]));
      points += ',';
      points += num(py(s.y[i]));
      points += ' ';
      svg += "<circle cx=\"" + num(px(s.x[i])) + "\" cy=\"" + num(py(s.y[i])) +
             "\" r=\"2.5\" fill=\"" + colour + "\"/>\n";
    }
    if (s.lines && !points.empty())
      svg += "<polyline fill=\"none\" stroke=\"" + colour + "\" stroke-width=\"1.5\" points=\"" +
             points + "\"/>\n";
    const double ly = kTop + 10 + 20.0 * static_cast<double>(k);
    svg += "<rect x=\"" + num(kWidth - kRight + 12) + "\" y=\"" + num(ly - 8) +
           "\" width=\"12\" height=\"12\" fill=\"" + colour + "\"/>\n";
    svg += text_at(kWidth - kRight + 30, ly + 2, s.name, "start", 12);
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace lintel::groundtruth
