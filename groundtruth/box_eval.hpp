// 2D box detection scores (Kalman thesis, section 3.3.2, eqs. 3.2, 3.3, 3.5, 3.6): per class
// precision, recall and F1 at IoU >= threshold (0.5), predictions matched greedily in order of
// decreasing score, each to the unmatched ground-truth box of its class in the same image with
// the highest IoU. Definitions: docs/evaluation.md, "Boxes".
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "groundtruth/box_truth.hpp"
#include "groundtruth/eval.hpp"
#include "groundtruth/predictions.hpp"
#include "nodes/common/results.hpp"

namespace lintel::groundtruth {

// YOLO normalised centre/size -> pixel corners for an image of width x height (class left
// empty; boxes are compared with lintel::iou of nodes/common/results.hpp).
Box to_pixels(const YoloBox& box, int width, int height);

struct ScoredImage {
  const LabeledImage* image = nullptr;
  const PredictedFrame* results = nullptr;
};

struct BoxClassRow {
  std::string name;
  int truths = 0, predictions = 0, true_positives = 0, false_positives = 0, false_negatives = 0;
  double precision() const;  // NaN when there are no predictions
  double recall() const;     // NaN when there are no truths
  double f1() const;         // NaN when precision or recall is
};

struct BoxResult {
  std::vector<BoxClassRow> rows;  // classes.txt order, then predicted classes it does not name
  BoxClassRow total;              // all classes pooled
  int images = 0;
};

BoxResult evaluate_boxes(const BoxTruth& truth, const std::vector<ScoredImage>& images,
                         const EvalOptions& options, std::vector<std::string>& warnings);
nlohmann::json boxes_json(const BoxResult& result, const EvalOptions& options);
std::string boxes_markdown(const BoxResult& result, const EvalOptions& options);

}  // namespace lintel::groundtruth
