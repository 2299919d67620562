// A YOLO-family detector (thesis section 2.2: the YOLOv5 door/handle detector; section 3.3 for
// its training) run by OpenCV DNN from an ONNX file. Pre-processing is YOLOv5/v8's letterbox:
// scale to fit input_size keeping the aspect ratio, pad with grey 114, BGR -> RGB, / 255.
// Both output layouts are decoded, YOLOv5 [1, N, 5 + C] (cx cy w h, objectness, class scores;
// score = objectness x best class score) and YOLOv8 [1, 4 + C, N] (no objectness; score = best
// class score), told apart by the output shape and the number of class names (`layout: auto`)
// or given. Boxes are mapped back through the letterbox, clipped to the image, filtered by
// class and score, and reduced by class-wise greedy NMS with lintel::iou (the head's NMS of
// section 2.2.1, before the box selector).
// Departures: the thesis ran a TensorRT engine; here any exported ONNX model runs on the CPU
// through OpenCV DNN. One best class per anchor (no multi-label output). The model is loaded
// and run once on a blank input when the graph is built, so a missing file, a file that is not
// ONNX, a model that does not accept input_size or an output of neither layout (or with a
// class count that disagrees with `classes`) fails then, naming the file.
// Inputs:  image   Image   8-bit BGR (grey accepted)
// Outputs: boxes   Boxes   detections in image pixels, best score first
// Params:  model (required), input_size [640, 640], stride 32, layout auto, classes
//          "door,handle", classes_file "", class_filter "", score_threshold 0.25,
//          class_score_thresholds [] (one per class), nms_iou 0.45, class_agnostic_nms false,
//          max_detections 100, pad_value 114, swap_rb true
// Example:
//   - id: yolo
//     type: detect.onnx
//     params: {model: models/doors_yolov5m.onnx, input_size: [640, 640], score_threshold: 0.35}
//     inputs: {image: input.image}
#include <algorithm>
#include <memory>

#include "graph/node.hpp"
#include "nodes/common/image_types.hpp"
#include "nodes/common/results.hpp"
#include "nodes/detect/class_names.hpp"
#include "nodes/detect/onnx_model.hpp"
#include "nodes/detect/yolo_decode.hpp"

namespace lintel::detect {
namespace {

constexpr graph::Input<Image> kImage{"image", "image to detect in (8-bit BGR or grey)"};
constexpr graph::Output<Boxes> kBoxes{"boxes", "detections in image pixels, best score first"};

constexpr const char* kExample = R"(- id: yolo
  type: detect.onnx
  params: {model: models/doors_yolov5m.onnx, input_size: [640, 640], score_threshold: 0.35}
  inputs: {image: input.image}
)";

Preprocess preprocess_from(const graph::Params& p) {
  const std::vector<double>& size = p.get_list("input_size");
  const int stride = static_cast<int>(p.get_int("stride"));
  Preprocess pre;
  pre.width = static_cast<int>(size[0]);
  pre.height = static_cast<int>(size[1]);
  if (pre.width != size[0] || pre.height != size[1] || pre.width % stride != 0 ||
      pre.height % stride != 0)
    throw graph::NodeError("input_size [" + std::to_string(size[0]) + ", " +
                           std::to_string(size[1]) + "] must be whole multiples of stride " +
                           std::to_string(stride) + " (the network's largest down-sampling)");
  pre.resize = Resize::Letterbox;
  pre.pad_value = p.get_double("pad_value");
  pre.swap_rb = p.get_bool("swap_rb");
  return pre;
}

class OnnxDetector final : public graph::Node {
 public:
  explicit OnnxDetector(const graph::Params& p)
      : pre_(preprocess_from(p)),
        names_(class_names(p.get_string("classes"), p.get_string("classes_file"), {})),
        model_(p.get_string("model"), pre_),
        nms_iou_(p.get_double("nms_iou")),
        max_detections_(static_cast<std::size_t>(p.get_int("max_detections"))),
        class_agnostic_(p.get_bool("class_agnostic_nms")) {
    const std::vector<int>& shape = model_.output_shapes().front();
    const std::string& layout = p.get_string("layout");
    const std::string where =
        "model '" + model_.file().string() + "': output shape " + shape_text(shape);
    const int named = static_cast<int>(names_.size());
    if (layout == "auto") {
      const auto found = detect_layout(shape, named);
      if (!found)
        throw graph::NodeError(
            where + " fits neither YOLOv5 [1, N, 5 + C] nor YOLOv8 [1, 4 + C, N]" +
            (named > 0 ? " with C = " + std::to_string(named) + " classes (the names in 'classes')"
                       : std::string()));
      options_.layout = *found;
    } else {
      options_.layout = layout == "v5" ? YoloLayout::V5 : YoloLayout::V8;
    }
    const int classes = layout_classes(shape, options_.layout);
    const char* expected =
        options_.layout == YoloLayout::V5 ? "YOLOv5 [1, N, 5 + C]" : "YOLOv8 [1, 4 + C, N]";
    if (classes < 1) throw graph::NodeError(where + " is not " + std::string(expected));
    if (named > 0 && classes != named)
      throw graph::NodeError(where + " has " + std::to_string(classes) + " classes as " + expected +
                             ", but 'classes' names " + std::to_string(named) +
                             ": give one name per class");
    if (names_.empty())
      for (int c = 0; c < classes; ++c) names_.push_back(std::to_string(c));
    options_.score_threshold = p.get_double("score_threshold");
    options_.class_thresholds = p.get_list("class_score_thresholds");
    if (!options_.class_thresholds.empty() &&
        options_.class_thresholds.size() != static_cast<std::size_t>(classes))
      throw graph::NodeError("'class_score_thresholds' gives " +
                             std::to_string(options_.class_thresholds.size()) +
                             " thresholds, but " + where + " has " + std::to_string(classes) +
                             " classes: give one per class, in class order");
    options_.keep_class = class_filter(p.get_string("class_filter"), names_);
  }

  void process(graph::ProcessContext& ctx) override {
    const auto image = ctx.get(kImage);
    if (!image) throw graph::NodeError("input 'image' is missing");
    InputMapping mapping;
    const cv::Mat blob = make_blob(image->mat, pre_, mapping);
    const std::vector<cv::Mat> outputs = model_.forward(blob);
    std::vector<RawBox> raw = non_max_suppression(decode_yolo(outputs.front(), options_), nms_iou_,
                                                  max_detections_, class_agnostic_);
    const double w = mapping.image_width, h = mapping.image_height;
    Boxes boxes;
    boxes.reserve(raw.size());
    for (const RawBox& r : raw) {
      Box box;
      box.class_name = names_[static_cast<std::size_t>(r.class_id)];
      box.x0 = std::clamp(mapping.image_x(r.x0), 0.0, w);
      box.y0 = std::clamp(mapping.image_y(r.y0), 0.0, h);
      box.x1 = std::clamp(mapping.image_x(r.x1), 0.0, w);
      box.y1 = std::clamp(mapping.image_y(r.y1), 0.0, h);
      box.score = r.score;
      // A box wholly in the letterbox border has nothing of the image in it.
      if (box.x1 > box.x0 && box.y1 > box.y0) boxes.push_back(std::move(box));
    }
    ctx.emplace(kBoxes, std::move(boxes));
  }

 private:
  Preprocess pre_;
  std::vector<std::string> names_;
  OnnxModel model_;
  DecodeOptions options_;
  double nms_iou_;
  std::size_t max_detections_;
  bool class_agnostic_;
};

}  // namespace

graph::NodeSpec onnx_spec() {
  return graph::SpecBuilder("detect.onnx",
                            "YOLOv5/YOLOv8 detector from an ONNX file, run by OpenCV DNN "
                            "(letterbox, decoding, class filter, NMS).")
      .input(kImage)
      .output(kBoxes)
      .param_string("model", std::nullopt,
                    "ONNX file of the detector (exported at input_size; docs/detect.md)")
      .param_list("input_size", std::vector<double>{640, 640}, 2, "px",
                  "[width, height] of the network input; multiples of stride", 32, 8192)
      .param_int("stride", 32, "px", 1, 256, "the network's largest down-sampling factor")
      .param_enum("layout", "auto", {"auto", "v5", "v8"},
                  "output layout: v5 [1, N, 5 + C] with objectness, v8 [1, 4 + C, N] without; "
                  "auto decides from the shape and the class count")
      .param_string("classes", "door,handle",
                    "class names by id, comma-separated (empty with no classes_file: the ids "
                    "as names); must match the model's class count")
      .param_string("classes_file", "",
                    "file with one class name per line; replaces classes when given")
      .param_string("class_filter", "", "comma-separated class names to keep (empty: all)")
      .param_double("score_threshold", 0.25, "", 0, 1,
                    "minimum score (v5: objectness x class score; v8: class score)")
      .param_list("class_score_thresholds", std::vector<double>{}, 0, "",
                  "one score threshold per class, in class order (empty: score_threshold for "
                  "every class)",
                  0.0, 1.0)
      .param_double("nms_iou", 0.45, "", 0, 1,
                    "a box overlapping a better one of its class by more IoU is dropped")
      .param_bool("class_agnostic_nms", false, "NMS across classes instead of per class")
      .param_int("max_detections", 100, "", 1, 100000, "at most this many boxes per frame")
      .param_double("pad_value", 114, "grey level", 0, 255, "letterbox border colour")
      .param_bool("swap_rb", true, "feed RGB (YOLOv5/v8 exports expect RGB; false: BGR)")
      .example(kExample)
      .make<OnnxDetector>();
}

}  // namespace lintel::detect
