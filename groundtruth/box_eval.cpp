#include "groundtruth/box_eval.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "groundtruth/geometry.hpp"
#include "groundtruth/report.hpp"

namespace lintel::groundtruth {

namespace {

double ratio_or_nan(int part, int whole) {
  return whole > 0 ? static_cast<double>(part) / whole : std::nan("");
}

nlohmann::json number_or_null(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

struct Prediction {
  std::size_t image = 0;
  const PredictedBox* box = nullptr;
};

}  // namespace

double average_precision(const std::vector<bool>& hits, int truths) {
  if (truths <= 0) return std::nan("");
  // Precision at each rank, made non-increasing from the right, summed over the recall steps.
  std::vector<double> precision(hits.size()), recall(hits.size());
  int tp = 0;
  for (std::size_t k = 0; k < hits.size(); ++k) {
    tp += hits[k] ? 1 : 0;
    precision[k] = static_cast<double>(tp) / static_cast<double>(k + 1);
    recall[k] = static_cast<double>(tp) / truths;
  }
  for (std::size_t k = hits.size(); k-- > 1;)
    precision[k - 1] = std::max(precision[k - 1], precision[k]);
  double ap = 0, previous_recall = 0;
  for (std::size_t k = 0; k < hits.size(); ++k) {
    if (!hits[k]) continue;  // recall only steps up at a hit
    ap += (recall[k] - previous_recall) * precision[k];
    previous_recall = recall[k];
  }
  return ap;
}

Box to_pixels(const YoloBox& box, int width, int height) {
  return {"",
          (box.cx - box.w / 2) * width,
          (box.cy - box.h / 2) * height,
          (box.cx + box.w / 2) * width,
          (box.cy + box.h / 2) * height,
          0};
}

double BoxClassRow::precision() const {
  return ratio_or_nan(true_positives, predictions);
}
double BoxClassRow::recall() const {
  return ratio_or_nan(true_positives, truths);
}
double BoxClassRow::f1() const {
  const double p = precision(), r = recall();
  if (!std::isfinite(p) || !std::isfinite(r)) return std::nan("");
  return p + r > 0 ? 2 * p * r / (p + r) : 0.0;
}

BoxResult evaluate_boxes(const BoxTruth& truth, const std::vector<ScoredImage>& images,
                         const EvalOptions& options, std::vector<std::string>& warnings) {
  auto class_name = [&](int id) {
    return static_cast<std::size_t>(id) < truth.classes.size() ? truth.classes[id]
                                                               : std::to_string(id);
  };
  std::vector<std::string> names = truth.classes;
  std::map<std::string, std::vector<Prediction>> predictions;
  for (std::size_t i = 0; i < images.size(); ++i) {
    for (const YoloBox& box : images[i].image->boxes) {
      const std::string name = class_name(box.class_id);
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    }
    for (const PredictedBox& box : images[i].results->boxes) {
      if (std::find(names.begin(), names.end(), box.class_name) == names.end()) {
        names.push_back(box.class_name);
        warnings.push_back("predicted box class '" + box.class_name +
                           "' is not a ground-truth class; its boxes are all false positives");
      }
      predictions[box.class_name].push_back({i, &box});
    }
  }
  std::vector<std::optional<std::pair<int, int>>> sizes(images.size());
  auto size_of = [&](std::size_t i) {
    if (!sizes[i]) sizes[i] = image_size(images[i].image->image);
    return *sizes[i];
  };

  BoxResult result;
  result.images = static_cast<int>(images.size());
  for (const std::string& name : names) {
    BoxClassRow row;
    row.name = name;
    // Ground-truth boxes of this class per image, in pixels (sizes read only when needed).
    std::vector<std::vector<Box>> truth_boxes(images.size());
    std::vector<std::vector<bool>> taken(images.size());
    for (std::size_t i = 0; i < images.size(); ++i) {
      for (const YoloBox& box : images[i].image->boxes) {
        if (class_name(box.class_id) != name) continue;
        ++row.truths;
        truth_boxes[i].push_back({});
        taken[i].push_back(false);
      }
    }
    std::vector<Prediction> ordered = predictions[name];
    std::stable_sort(ordered.begin(), ordered.end(), [](const Prediction& a, const Prediction& b) {
      return a.box->score > b.box->score;
    });
    std::vector<bool> converted(images.size(), false);
    std::vector<bool> hits;  // in decreasing score order, every prediction (for AP)
    hits.reserve(ordered.size());
    for (const Prediction& p : ordered) {
      const bool counted = p.box->score >= options.box_min_score;
      if (counted) ++row.predictions;
      const std::size_t i = p.image;
      if (!truth_boxes[i].empty() && !converted[i]) {
        const auto [width, height] = size_of(i);
        std::size_t k = 0;
        for (const YoloBox& box : images[i].image->boxes)
          if (class_name(box.class_id) == name) truth_boxes[i][k++] = to_pixels(box, width, height);
        converted[i] = true;
      }
      const Box predicted{name, p.box->x0, p.box->y0, p.box->x1, p.box->y1, p.box->score};
      int best = -1;
      double best_iou = 0;
      for (std::size_t k = 0; k < truth_boxes[i].size(); ++k) {
        if (taken[i][k]) continue;
        const double overlap = iou(predicted, truth_boxes[i][k]);
        if (overlap > best_iou) {
          best_iou = overlap;
          best = static_cast<int>(k);
        }
      }
      // IoU is a ratio of pixel areas: the same slack keeps an exact 0.5 at 0.5.
      const bool hit = best >= 0 && best_iou >= options.iou_threshold - kToleranceSlack;
      if (hit) taken[i][best] = true;
      hits.push_back(hit);
      if (counted) ++(hit ? row.true_positives : row.false_positives);
    }
    row.false_negatives = row.truths - row.true_positives;
    row.average_precision = average_precision(hits, row.truths);
    result.total.truths += row.truths;
    result.total.predictions += row.predictions;
    result.total.true_positives += row.true_positives;
    result.total.false_positives += row.false_positives;
    result.total.false_negatives += row.false_negatives;
    result.rows.push_back(row);
  }
  result.total.name = "all";
  double ap_sum = 0;
  int ap_classes = 0;
  for (const BoxClassRow& row : result.rows)
    if (std::isfinite(row.average_precision)) {
      ap_sum += row.average_precision;
      ++ap_classes;
    }
  if (ap_classes > 0) result.total.average_precision = ap_sum / ap_classes;
  return result;
}

nlohmann::json boxes_json(const BoxResult& result, const EvalOptions& options) {
  auto row_json = [](const BoxClassRow& r) {
    return nlohmann::json{{"class", r.name},
                          {"truths", r.truths},
                          {"predictions", r.predictions},
                          {"true_positives", r.true_positives},
                          {"false_positives", r.false_positives},
                          {"false_negatives", r.false_negatives},
                          {"precision", number_or_null(r.precision())},
                          {"recall", number_or_null(r.recall())},
                          {"f1", number_or_null(r.f1())},
                          {"average_precision", number_or_null(r.average_precision)}};
  };
  nlohmann::json j{{"iou_threshold", options.iou_threshold},
                   {"min_score", options.box_min_score},
                   {"images", result.images}};
  j["classes"] = nlohmann::json::array();
  for (const auto& row : result.rows) j["classes"].push_back(row_json(row));
  j["all"] = row_json(result.total);
  return j;
}

std::string boxes_markdown(const BoxResult& result, const EvalOptions& options) {
  const std::string at = fixed(options.iou_threshold, 2);
  std::string out = "## Boxes (precision, recall, F1 and AP at IoU >= " + at + ")\n\n";
  out += std::to_string(result.images) +
         " images; predictions matched greedily by decreasing score to the unmatched "
         "ground-truth box of their class with the highest IoU";
  if (options.box_min_score > 0)
    out += "; counts, precision, recall and F1 use the boxes scoring >= " +
           fixed(options.box_min_score, 2) + ", AP uses all";
  out += ". AP@" + at + ": all-point interpolated; the row **all** gives the mean over " +
         "ground-truth classes (mAP).\n\n";
  MarkdownTable table({"Class", "Ground truth", "Predictions", "TP", "FP", "FN", "Precision",
                       "Recall", "F1", "AP@" + at});
  auto add = [&](const BoxClassRow& r, const std::string& name) {
    table.row({name, std::to_string(r.truths), std::to_string(r.predictions),
               std::to_string(r.true_positives), std::to_string(r.false_positives),
               std::to_string(r.false_negatives), fixed(r.precision(), 3), fixed(r.recall(), 3),
               fixed(r.f1(), 3), fixed(r.average_precision, 3)});
  };
  for (const auto& row : result.rows) add(row, row.name);
  add(result.total, "**all**");
  return out + table.str() + "\n";
}

}  // namespace lintel::groundtruth
