#include "groundtruth/report_plots.hpp"

#include <map>
#include <set>

#include "groundtruth/geometry.hpp"
#include "groundtruth/svg_plot.hpp"

namespace lintel::groundtruth {

namespace {

void add(std::vector<NamedPlot>& plots, const std::string& file, const Plot& plot) {
  plots.push_back({file, plot.title, render_svg(plot)});
}

Plot rate_plot(const std::vector<DoorwayRow>& rows, bool by_offset, const EvalOptions& options) {
  Plot plot;
  plot.title = by_offset ? "Doorway detection vs offset angle" : "Doorway detection vs distance";
  plot.x_label = by_offset ? "offset angle (deg)" : "distance (m, bin centre)";
  plot.y_label = "rate (%)";
  PlotSeries tp{"TP %", {}, {}, true}, fp{"FP %", {}, {}, true};
  for (const DoorwayRow& row : rows) {
    if (row.observations == 0) continue;
    const double x = by_offset ? row.offset_bin * options.offset_bin_deg
                               : (row.distance_bin + 0.5) * options.distance_bin_m;
    tp.x.push_back(x);
    tp.y.push_back(100.0 * rate(row.true_positives, row.observations));
    fp.x.push_back(x);
    fp.y.push_back(100.0 * rate(row.false_positives, row.observations));
  }
  plot.series = {tp, fp};
  return plot;
}

}  // namespace

void add_doorway_plots(const DoorwayResult& result, const EvalOptions& options,
                       std::vector<NamedPlot>& plots) {
  if (result.observations.empty()) return;
  add(plots, "doorway_rates_vs_offset.svg", rate_plot(result.by_offset, true, options));
  add(plots, "doorway_rates_vs_distance.svg", rate_plot(result.by_distance, false, options));
}

void add_door_plots(const DoorResult& result, std::vector<NamedPlot>& plots) {
  std::set<std::string> doors;
  for (const auto& obs : result.observations)
    if (obs.found) doors.insert(obs.door);
  if (doors.empty()) return;
  const bool one_door = doors.size() == 1;
  auto name = [&](const char* what, const std::string& door) {
    return one_door ? std::string(what) : std::string(what) + " (" + door + ")";
  };
  Plot by_frame{"Door and handle errors per frame", "frame", "absolute error (m)", {}};
  Plot by_distance{
      "Door and handle errors vs distance", "sensor to door centre (m)", "absolute error (m)", {}};
  for (const std::string& door : doors) {
    PlotSeries centre{name("centre", door), {}, {}, true}, width{name("width", door), {}, {}, true},
        height{name("height", door), {}, {}, true}, handle{name("handle", door), {}, {}, true};
    PlotSeries centre_d{name("centre", door), {}, {}, false},
        handle_d{name("handle", door), {}, {}, false};
    for (const auto& obs : result.observations) {
      if (obs.door != door || !obs.found) continue;
      const double f = static_cast<double>(obs.frame);
      centre.x.push_back(f);
      centre.y.push_back(obs.center_error);
      width.x.push_back(f);
      width.y.push_back(std::abs(obs.width_error));
      height.x.push_back(f);
      height.y.push_back(std::abs(obs.height_error));
      centre_d.x.push_back(obs.distance_m);
      centre_d.y.push_back(obs.center_error);
      if (obs.handle_found) {
        handle.x.push_back(f);
        handle.y.push_back(obs.handle_error.norm());
        handle_d.x.push_back(obs.distance_m);
        handle_d.y.push_back(obs.handle_error.norm());
      }
    }
    for (PlotSeries* s : {&centre, &width, &height, &handle})
      if (!s->x.empty()) by_frame.series.push_back(*s);
    for (PlotSeries* s : {&centre_d, &handle_d})
      if (!s->x.empty()) by_distance.series.push_back(*s);
  }
  add(plots, "door_errors_vs_frame.svg", by_frame);
  add(plots, "door_errors_vs_distance.svg", by_distance);
}

}  // namespace lintel::groundtruth
