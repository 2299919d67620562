// Decoding of YOLO-family detector outputs (thesis section 2.2: YOLOv5, whose head ends in
// non-maximum suppression before the box selector), as free functions so the benchmark and
// tests reach them without a graph:
//   YOLOv5  [1, N, 5 + C]  per row: cx cy w h objectness class scores; score = obj x best class
//   YOLOv8  [1, 4 + C, N]  per column: cx cy w h class scores (no objectness); score = best class
// Boxes come out in network-input pixels; the caller undoes the letterbox.
#pragma once

#include <opencv2/core/mat.hpp>
#include <optional>
#include <string>
#include <vector>

#include "nodes/common/results.hpp"

namespace lintel::detect {

enum class YoloLayout { V5, V8 };

// The layout of an output of `shape` for `class_count` classes (0 = unknown). nullopt when the
// shape fits neither; when both fit, the one with more anchors than box values wins (N is in the
// thousands, 4 + C or 5 + C a handful).
std::optional<YoloLayout> detect_layout(const std::vector<int>& shape, int class_count);
// Classes the output of `shape` has in `layout`; -1 when the shape does not fit it.
int layout_classes(const std::vector<int>& shape, YoloLayout layout);

struct DecodeOptions {
  YoloLayout layout = YoloLayout::V8;
  double score_threshold = 0.25;
  std::vector<double> class_thresholds;  // empty = score_threshold for all; else one per class
  std::vector<bool> keep_class;          // empty = all classes; else keep_class[id]
};

struct RawBox {
  float x0, y0, x1, y1;  // network-input pixels
  float score;
  int class_id;
};

// Candidates at or above the threshold of their class (best class of each anchor), before NMS.
std::vector<RawBox> decode_yolo(const cv::Mat& output, const DecodeOptions& options);

// Class-wise (or, with `class_agnostic`, joint) greedy non-maximum suppression with lintel::iou:
// boxes by falling score, a box is dropped when it overlaps a kept box of its class by more
// than `iou_threshold`. At most `max_detections` survive. Ties in score keep the earlier box.
std::vector<RawBox> non_max_suppression(std::vector<RawBox> boxes, double iou_threshold,
                                        std::size_t max_detections, bool class_agnostic);

}  // namespace lintel::detect
