// The SVG plots of an evaluation report: doorway TP/FP rates against offset angle and distance
// (wheelchair paper, Table I read as curves) and door / handle errors against frame and
// distance (Kalman thesis, Figs. 3.17-3.19).
#pragma once

#include <string>
#include <vector>

#include "groundtruth/door_eval.hpp"
#include "groundtruth/doorway_eval.hpp"

namespace lintel::groundtruth {

struct NamedPlot {
  std::string file;   // e.g. doorway_rates_vs_offset.svg
  std::string title;  // alt text in report.md
  std::string svg;
};

void add_doorway_plots(const DoorwayResult& result, const EvalOptions& options,
                       std::vector<NamedPlot>& plots);
void add_door_plots(const DoorResult& result, std::vector<NamedPlot>& plots);

}  // namespace lintel::groundtruth
