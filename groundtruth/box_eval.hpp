// 2D box detection scores (Kalman thesis, section 3.3.2, eqs. 3.2, 3.3, 3.5, 3.6): per class
// precision, recall and F1 at IoU >= threshold (0.5), predictions matched greedily in order of
// decreasing score, each to the unmatched ground-truth box of its class in the same image with
// the highest IoU. Average precision (AP@threshold, the DoorDetect paper's and YOLO's mAP@0.5
// per class) is the area under that ranking's precision/recall curve with the precision made
// monotone (all-point interpolation, PASCAL VOC 2010+); it uses every predicted box, while the
// counts and F1 use only boxes scoring >= EvalOptions::box_min_score. Definitions:
// docs/evaluation.md, "Boxes".
#pragma once

#include <cmath>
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

// All-point interpolated AP of a ranking (hit or miss per prediction, best score first) against
// `truths` ground-truth boxes; NaN when truths is 0.
double average_precision(const std::vector<bool>& hits, int truths);

struct ScoredImage {
  const LabeledImage* image = nullptr;
  const PredictedFrame* results = nullptr;
};

struct BoxClassRow {
  std::string name;
  int truths = 0, predictions = 0, true_positives = 0, false_positives = 0, false_negatives = 0;
  double precision() const;                 // NaN when there are no predictions
  double recall() const;                    // NaN when there are no truths
  double f1() const;                        // NaN when precision or recall is
  double average_precision = std::nan("");  // NaN when there are no truths
};

struct BoxResult {
  std::vector<BoxClassRow> rows;  // classes.txt order, then predicted classes it does not name
  BoxClassRow total;              // all classes pooled (its AP: mean over ground-truth classes)
  int images = 0;
};

BoxResult evaluate_boxes(const BoxTruth& truth, const std::vector<ScoredImage>& images,
                         const EvalOptions& options, std::vector<std::string>& warnings);
nlohmann::json boxes_json(const BoxResult& result, const EvalOptions& options);
std::string boxes_markdown(const BoxResult& result, const EvalOptions& options);

}  // namespace lintel::groundtruth
