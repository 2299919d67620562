// Per-frame detections read from files, so that recorded detector output (or the simulator's
// labels) drives a pipeline in place of a live detector (the YOLO stage of thesis section 2.2;
// the box selector of section 2.3 consumes the boxes).
// Matching files to frames: the source names each frame's file in FrameInfo.source
// (io.image_source: `color/000012.png` for a dataset, `a.jpg` for a photo folder), and the box
// file of a frame is `<path>/<stem>.txt` or `.json`, the stem of that name (`match: stem`);
// `match: frame` uses the frame number instead, `<path>/000012.txt` (six digits) or
// `<path>/12.txt`; `auto` (default) tries the stem, then the frame number. A `lintel sim`
// dataset's labels are `labels/<stem>.txt` with `labels/classes.txt`, so
// `path: <dataset>/labels` reads them directly.
// Formats (nodes/detect/box_file.hpp, docs/detect.md): YOLO txt `class cx cy w h [score]`
// normalised, or JSON {"boxes": [{"class", "xyxy", "score"}]} in pixels. `format: auto` takes
// the extension. Boxes sticking out of the image are clipped; malformed lines, non-finite
// values, boxes wholly outside the image and unknown classes fail the frame naming file:line.
// Departures: none from the thesis (it ran the detector live); this node replays it.
// Inputs:  image   Image   the frame (only its size is used, to scale YOLO boxes and clip)
// Outputs: boxes   Boxes   the file's boxes, after class filter and min_score
// Params:  path (required), format auto, match auto, classes "", classes_file "",
//          class_filter "", min_score 0, missing empty
// Example:
//   - id: detections
//     type: detect.box_file
//     params: {path: recordings/run3/labels, class_filter: door, min_score: 0.3}
//     inputs: {image: input.image}
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "graph/node.hpp"
#include "nodes/common/image_types.hpp"
#include "nodes/detect/box_file.hpp"
#include "nodes/detect/class_names.hpp"

namespace lintel::detect {
namespace fs = std::filesystem;
namespace {

constexpr graph::Input<Image> kImage{"image",
                                     "the frame's image (its size scales and clips the boxes)"};
constexpr graph::Output<Boxes> kBoxes{"boxes", "the frame's boxes from its file"};

constexpr const char* kExample = R"(- id: detections
  type: detect.box_file
  params: {path: recordings/run3/labels, class_filter: door, min_score: 0.3}
  inputs: {image: input.image}
)";

bool is_box_file(const fs::path& file) {
  const std::string ext = file.extension().string();
  return (ext == ".txt" || ext == ".json") && file.filename() != "classes.txt";
}

class BoxFile final : public graph::Node {
 public:
  explicit BoxFile(const graph::Params& p)
      : folder_(p.get_string("path")),
        format_(p.get_string("format")),
        match_(p.get_string("match")),
        min_score_(p.get_double("min_score")),
        missing_is_error_(p.get_string("missing") == "error") {
    if (folder_.empty())
      throw graph::NodeError("parameter 'path' is empty: give the folder of box files");
    if (!fs::is_directory(folder_))
      throw graph::NodeError("box folder '" + folder_.string() +
                             "' does not exist (or is not a folder)");
    bool any = false;
    for (const auto& entry : fs::directory_iterator(folder_))
      if (entry.is_regular_file() && is_box_file(entry.path())) {
        any = true;
        break;
      }
    if (!any)
      throw graph::NodeError("box folder '" + folder_.string() +
                             "' holds no box files (.txt YOLO or .json, one per frame)");
    std::vector<std::string> fallback = {"door", "handle"};
    if (p.get_string("classes").empty() && p.get_string("classes_file").empty() &&
        fs::is_regular_file(folder_ / "classes.txt"))
      fallback = read_class_file(folder_ / "classes.txt");
    names_ = class_names(p.get_string("classes"), p.get_string("classes_file"), fallback);
    keep_ = class_filter(p.get_string("class_filter"), names_);
  }

  void process(graph::ProcessContext& ctx) override {
    const auto image = ctx.get(kImage);
    if (!image) throw graph::NodeError("input 'image' is missing");
    if (image->mat.empty()) throw graph::NodeError("input 'image' is empty");
    const fs::path file = find_file(ctx.frame());
    Boxes boxes;
    if (file.empty()) {
      if (missing_is_error_)
        throw graph::NodeError("no box file for frame " + std::to_string(ctx.frame().frame) +
                               " (source '" + ctx.frame().source + "') in '" + folder_.string() +
                               "' (match: " + match_ + ")");
      ctx.emplace(kBoxes, std::move(boxes));
      return;
    }
    std::ifstream in(file, std::ios::binary);
    if (!in) throw graph::NodeError("cannot read box file '" + file.string() + "'");
    std::ostringstream text;
    text << in.rdbuf();
    const std::string format = format_ != "auto"             ? format_
                               : file.extension() == ".json" ? "json"
                                                             : "yolo";
    Boxes parsed;
    try {
      parsed = parse_box_text(text.str(), format, image->mat.cols, image->mat.rows, names_,
                              file.string());
    } catch (const BoxFileError& e) {
      throw graph::NodeError(e.what());
    }
    for (Box& box : parsed) {
      if (box.score < min_score_) continue;
      if (!keep_.empty()) {
        const auto it = std::find(names_.begin(), names_.end(), box.class_name);
        if (it == names_.end() || !keep_[static_cast<std::size_t>(it - names_.begin())]) continue;
      }
      boxes.push_back(std::move(box));
    }
    ctx.emplace(kBoxes, std::move(boxes));
  }

 private:
  // The frame's box file, or an empty path when there is none.
  fs::path find_file(const graph::FrameInfo& frame) const {
    std::vector<std::string> stems;
    if (match_ != "frame" && !frame.source.empty())
      stems.push_back(fs::path(frame.source).stem().string());
    if (match_ != "stem") {
      char padded[32];
      std::snprintf(padded, sizeof padded, "%06lld", static_cast<long long>(frame.frame));
      stems.emplace_back(padded);
      stems.push_back(std::to_string(frame.frame));
    }
    for (const std::string& stem : stems) {
      const fs::path txt = folder_ / (stem + ".txt"), json = folder_ / (stem + ".json");
      const bool has_txt = format_ != "json" && fs::is_regular_file(txt);
      const bool has_json = format_ != "yolo" && fs::is_regular_file(json);
      if (has_txt && has_json)
        throw graph::NodeError("both '" + txt.string() + "' and '" + json.string() +
                               "' exist: set format to yolo or json");
      if (has_txt) return txt;
      if (has_json) return json;
    }
    return {};
  }

  fs::path folder_;
  std::string format_, match_;
  double min_score_;
  bool missing_is_error_;
  std::vector<std::string> names_;
  std::vector<bool> keep_;
};

}  // namespace

graph::NodeSpec box_file_spec() {
  return graph::SpecBuilder("detect.box_file",
                            "Per-frame boxes from a folder of YOLO txt or JSON files (recorded "
                            "detector output, simulator labels).")
      .input(kImage)
      .output(kBoxes)
      .param_string("path", std::nullopt,
                    "folder of per-frame box files, <stem>.txt / <stem>.json (a lintel sim "
                    "dataset: <dataset>/labels)")
      .param_enum("format", "auto", {"auto", "yolo", "json"},
                  "box file format; auto: by extension (.txt YOLO, .json JSON)")
      .param_enum("match", "auto", {"auto", "stem", "frame"},
                  "how a frame finds its file: stem of the frame's source file, frame number "
                  "(000012 or 12), or auto (stem, then frame number)")
      .param_string("classes", "",
                    "class names by id, comma-separated; empty: classes.txt in the folder when "
                    "there, else door,handle")
      .param_string("classes_file", "", "file with one class name per line; replaces classes")
      .param_string("class_filter", "", "comma-separated class names to keep (empty: all)")
      .param_double("min_score", 0, "", 0, 1, "drop boxes scoring less (absent scores are 1)")
      .param_enum("missing", "empty", {"empty", "error"},
                  "a frame without a box file: no boxes (detectors write no file for an empty "
                  "frame) or a failed frame")
      .example(kExample)
      .make<BoxFile>();
}

}  // namespace lintel::detect
