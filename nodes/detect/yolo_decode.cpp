#include "nodes/detect/yolo_decode.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "graph/node.hpp"

namespace lintel::detect {

namespace {

// [1, a, b] or [a, b] -> {a, b}; nullopt for other ranks or a batch other than 1.
std::optional<std::pair<int, int>> rows_cols(const std::vector<int>& shape) {
  if (shape.size() == 3 && shape[0] == 1) return std::pair{shape[1], shape[2]};
  if (shape.size() == 2) return std::pair{shape[0], shape[1]};
  return std::nullopt;
}

Box as_box(const RawBox& raw) {
  Box box;
  box.x0 = raw.x0;
  box.y0 = raw.y0;
  box.x1 = raw.x1;
  box.y1 = raw.y1;
  box.score = raw.score;
  return box;
}

}  // namespace

int layout_classes(const std::vector<int>& shape, YoloLayout layout) {
  const auto rc = rows_cols(shape);
  if (!rc) return -1;
  const int classes = layout == YoloLayout::V5 ? rc->second - 5 : rc->first - 4;
  return classes >= 1 ? classes : -1;
}

std::optional<YoloLayout> detect_layout(const std::vector<int>& shape, int class_count) {
  const auto rc = rows_cols(shape);
  if (!rc) return std::nullopt;
  const int v5 = layout_classes(shape, YoloLayout::V5);
  const int v8 = layout_classes(shape, YoloLayout::V8);
  const bool fits_v5 = v5 > 0 && (class_count == 0 || v5 == class_count);
  const bool fits_v8 = v8 > 0 && (class_count == 0 || v8 == class_count);
  if (fits_v5 && fits_v8) return rc->first >= rc->second ? YoloLayout::V5 : YoloLayout::V8;
  if (fits_v5) return YoloLayout::V5;
  if (fits_v8) return YoloLayout::V8;
  return std::nullopt;
}

std::vector<RawBox> decode_yolo(const cv::Mat& output, const DecodeOptions& options) {
  const auto rc = rows_cols(std::vector<int>(output.size.p, output.size.p + output.dims));
  std::vector<RawBox> boxes;
  if (!rc || output.type() != CV_32F || !output.isContinuous()) return boxes;
  const float* data = output.ptr<float>();
  // With per-class thresholds, anchors are screened at the lowest one, then by their class's.
  const std::vector<double>& per_class = options.class_thresholds;
  const auto threshold =
      static_cast<float>(per_class.empty() ? options.score_threshold
                                           : *std::min_element(per_class.begin(), per_class.end()));
  const auto threshold_of = [&](int id) {
    return static_cast<std::size_t>(id) < per_class.size()
               ? static_cast<float>(per_class[static_cast<std::size_t>(id)])
               : static_cast<float>(options.score_threshold);
  };
  const auto wanted = [&](int id) {
    return options.keep_class.empty() ||
           (id < static_cast<int>(options.keep_class.size()) && options.keep_class[id]);
  };
  const auto push = [&](float cx, float cy, float w, float h, float score, int id) {
    if (!(score >= threshold_of(id)) || !wanted(id)) return;  // also drops NaN scores
    if (!std::isfinite(cx) || !std::isfinite(cy) || !std::isfinite(w) || !std::isfinite(h) ||
        !std::isfinite(score) || w < 0 || h < 0)
      throw graph::NodeError(
          "the model output holds a box that is not finite or has a negative "
          "size (anchor with score " +
          std::to_string(score) + "): is the layout right?");
    boxes.push_back({cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2, score, id});
  };
  if (options.layout == YoloLayout::V5) {
    const int anchors = rc->first, values = rc->second, classes = values - 5;
    for (int a = 0; a < anchors; ++a) {
      const float* row = data + static_cast<std::size_t>(a) * values;
      const float objectness = row[4];
      if (!(objectness >= threshold)) continue;  // obj x class <= obj: cheap early out
      const float* scores = row + 5;
      const int best = static_cast<int>(std::max_element(scores, scores + classes) - scores);
      push(row[0], row[1], row[2], row[3], objectness * scores[best], best);
    }
  } else {
    const int values = rc->first, anchors = rc->second, classes = values - 4;
    // Column-major per anchor: walk the class rows once, tracking each anchor's best class.
    std::vector<float> best_score(data + 4 * static_cast<std::size_t>(anchors),
                                  data + 5 * static_cast<std::size_t>(anchors));
    std::vector<int> best_class(anchors, 0);
    for (int c = 1; c < classes; ++c) {
      const float* row = data + static_cast<std::size_t>(4 + c) * anchors;
      for (int a = 0; a < anchors; ++a)
        if (row[a] > best_score[a]) {
          best_score[a] = row[a];
          best_class[a] = c;
        }
    }
    const float* cx = data;
    const float* cy = data + anchors;
    const float* w = data + 2 * static_cast<std::size_t>(anchors);
    const float* h = data + 3 * static_cast<std::size_t>(anchors);
    for (int a = 0; a < anchors; ++a)
      if (best_score[a] >= threshold) push(cx[a], cy[a], w[a], h[a], best_score[a], best_class[a]);
  }
  return boxes;
}

std::vector<RawBox> non_max_suppression(std::vector<RawBox> boxes, double iou_threshold,
                                        std::size_t max_detections, bool class_agnostic) {
  std::stable_sort(boxes.begin(), boxes.end(),
                   [](const RawBox& a, const RawBox& b) { return a.score > b.score; });
  std::vector<RawBox> kept;
  std::vector<Box> kept_boxes;
  for (const RawBox& candidate : boxes) {
    if (kept.size() >= max_detections) break;
    const Box box = as_box(candidate);
    bool suppressed = false;
    for (std::size_t k = 0; k < kept.size() && !suppressed; ++k)
      suppressed = (class_agnostic || kept[k].class_id == candidate.class_id) &&
                   iou(kept_boxes[k], box) > iou_threshold;
    if (suppressed) continue;
    kept.push_back(candidate);
    kept_boxes.push_back(box);
  }
  return kept;
}

}  // namespace lintel::detect
