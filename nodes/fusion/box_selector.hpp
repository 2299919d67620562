// The bounding box selector of the Kalman thesis (section 2.3, Algorithm 1) and the four
// re-projection strategies of section 3.7.2:
// - conservative (Algorithm 1): the first door detection whose IoU with the validation box
//   reaches the threshold; none -> the frame is skipped;
// - bold: as conservative, but when the selection fails and there are detections, the
//   validation box itself is taken;
// - aggressive: as bold, also when there are no detections at all;
// - dummy: no validation: the door detection of the highest score.
// Departure: Algorithm 1 takes the first candidate above the threshold (in detector order);
// here the candidate with the highest IoU is taken, which is the same when one candidate
// passes and the better one when two overlapping detections do.
// Handle boxes are never door candidates; the handle box of a selected door is the
// highest-scoring handle box whose centre lies inside the door box.
#pragma once

#include <optional>
#include <string>
#include <utility>

#include "nodes/common/results.hpp"

namespace lintel::fusion {

enum class Strategy { Conservative, Bold, Aggressive, Dummy };
Strategy strategy_from_name(const std::string& name);  // throws std::invalid_argument
const char* name_of(Strategy strategy);

struct Selection {
  std::optional<Box> door;       // the box to measure, nullopt: skip the frame
  std::optional<Box> handle;     // the best handle box inside it
  std::optional<double> iou;     // of the selected detection with the validation box
  bool from_validation = false;  // the validation box was taken (bold, aggressive)
};

// `validation` is nullopt when the state re-projects outside the image (or before the target
// is known; then use select_initial).
Selection select_box(const Boxes& candidates, const std::optional<Box>& validation,
                     Strategy strategy, double iou_threshold = 0.5,
                     const std::string& door_class = "door",
                     const std::string& handle_class = "handle");

// The first target (the thesis used a click in a window, section 3.2): with a region of
// interest, the door box that holds the largest part of it (at least half; ties by IoU, then
// score); without one, the door box of the highest score (ties: the one whose centre is
// nearest the image centre (cx, cy) — the robot is pointed at its target —, or, with no image
// centre given, the larger box).
std::optional<Box> select_initial(
    const Boxes& candidates, const std::optional<Box>& roi, const std::string& door_class = "door",
    std::optional<std::pair<double, double>> image_centre = std::nullopt);

// The highest-scoring box of `handle_class` whose centre lies inside `door`.
std::optional<Box> handle_inside(const Boxes& candidates, const Box& door,
                                 const std::string& handle_class = "handle");

}  // namespace lintel::fusion
