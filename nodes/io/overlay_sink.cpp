// Draws what the image stages found over the frame's image and writes one PNG (or JPEG) per
// frame into a folder, for looking at failure cases: Canny edges (cyan tint), all Hough
// segments (thin yellow), door line pairs (left/right edges green, top edge blue, the door
// polygon outlined), boxes (door magenta, handle red, with scores), and 3D doors and handles
// projected through the camera (orange polygon, red cross). Any input but `image` may be left
// unconnected. Files are named <frame>_<source>.png (path separators become '_') and written
// to a temporary name first and renamed, so a crash never leaves a half-written picture.
// `path: ""` switches the sink off (pipelines ship with it off; `--set overlay.path=DIR`).
// Inputs:  image Image; edges Image; segments Segments2D; candidates DoorCandidates2D;
//          boxes Boxes; doors Doors; handles Handles; camera Camera; stereo StereoCamera;
//          T_world_base Pose (all optional but image)
// Outputs: none (sink)
// Params:  path "" (folder; empty = off), every_n 1, format png, frame base
// Example:
//   - id: overlay
//     type: io.overlay_sink
//     params: {path: out/overlays}
//     inputs: {image: input.image, edges: canny.edges, candidates: pairs.candidates}
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "graph/node.hpp"
#include "nodes/common/image_types.hpp"
#include "nodes/common/results.hpp"
#include "nodes/common/types.hpp"

namespace lintel::io {
namespace {
namespace fs = std::filesystem;

constexpr graph::Input<Image> kImage{"image", "the picture to draw on (BGR or grey)"};
constexpr graph::Input<Image> kEdges{"edges", "edge map (non-zero = edge), tinted cyan"};
constexpr graph::Input<Segments2D> kSegments{"segments", "line segments, thin yellow"};
constexpr graph::Input<DoorCandidates2D> kCandidates{"candidates", "door line pairs"};
constexpr graph::Input<Boxes> kBoxes{"boxes", "image boxes (door magenta, handle red)"};
constexpr graph::Input<Doors> kDoors{"doors", "3D doors, projected through the camera"};
constexpr graph::Input<Handles> kHandles{"handles", "3D handles, projected through the camera"};
constexpr graph::Input<Camera> kCamera{"camera", "camera for projecting 3D results"};
constexpr graph::Input<StereoCamera> kStereo{"stereo", "stereo rig: its left camera projects"};
constexpr graph::Input<Pose> kOdometry{"T_world_base", "odometry, for `frame: world` results"};

constexpr const char* kExample = R"(- id: overlay
  type: io.overlay_sink
  params: {path: out/overlays}
  inputs: {image: input.image, edges: canny.edges, candidates: pairs.candidates}
)";

const cv::Scalar kCyan(255, 255, 0), kYellow(0, 255, 255), kGreen(0, 200, 0), kBlue(255, 80, 0),
    kMagenta(255, 0, 255), kRed(0, 0, 255), kOrange(0, 140, 255);

cv::Point to_point(const Eigen::Vector2d& p) {
  return {static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y()))};
}

void draw_label(cv::Mat& canvas, const std::string& text, cv::Point at, const cv::Scalar& colour) {
  const double scale = std::max(0.4, canvas.cols / 1600.0);
  cv::putText(canvas, text, at + cv::Point(1, 1), cv::FONT_HERSHEY_SIMPLEX, scale,
              cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
  cv::putText(canvas, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

std::string score_text(double score) {
  char text[16];
  std::snprintf(text, sizeof text, "%.2f", score);
  return text;
}

// Pinhole projection of a base- (or world-) frame point; nullopt behind the camera.
class Projector {
 public:
  Projector(const Camera& camera, const Eigen::Isometry3d& T_base_frame)
      : camera_(camera), T_camera_frame_(camera.T_base_camera.inverse() * T_base_frame) {}
  std::optional<cv::Point> operator()(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d c = T_camera_frame_ * p;
    if (c.z() < 0.05) return std::nullopt;  // at the lens the picture would blow up
    const std::optional<Eigen::Vector2d> pixel = project(camera_, c);
    if (!pixel) return std::nullopt;
    return to_point(*pixel);
  }

 private:
  Camera camera_;
  Eigen::Isometry3d T_camera_frame_;
};

class OverlaySink final : public graph::Node {
 public:
  explicit OverlaySink(const graph::Params& params)
      : folder_(params.get_string("path")),
        every_n_(params.get_int("every_n")),
        extension_("." + params.get_string("format")),
        world_(params.get_string("frame") == "world") {
    if (!folder_.empty()) fs::create_directories(folder_);
  }

  void process(graph::ProcessContext& ctx) override {
    if (folder_.empty() || ctx.frame().seq % static_cast<std::uint64_t>(every_n_) != 0) return;
    const auto image = ctx.get(kImage);
    if (!image || image->mat.empty()) throw graph::NodeError("overlay: the image is empty");
    cv::Mat canvas;
    if (image->mat.channels() == 1) {
      cv::cvtColor(image->mat, canvas, cv::COLOR_GRAY2BGR);
    } else {
      canvas = image->mat.clone();
    }
    const int thickness = std::max(1, canvas.cols / 400);
    if (const auto edges = ctx.get(kEdges)) {
      if (edges->mat.size() != canvas.size())
        throw graph::NodeError("overlay: edges are " + size_text(edges->mat) + ", the image " +
                               size_text(canvas));
      canvas.setTo(kCyan, edges->mat);
    }
    if (const auto segments = ctx.get(kSegments)) {
      for (const Segment2D& s : *segments)
        cv::line(canvas, to_point(s.a), to_point(s.b), kYellow, 1, cv::LINE_AA);
    }
    if (const auto candidates = ctx.get(kCandidates)) {
      for (const DoorCandidate2D& c : *candidates) draw_candidate(canvas, c, thickness);
    }
    if (const auto boxes = ctx.get(kBoxes)) {
      for (const Box& b : *boxes) {
        const cv::Scalar colour = b.class_name == "handle" ? kRed : kMagenta;
        cv::rectangle(canvas, cv::Point2d(b.x0, b.y0), cv::Point2d(b.x1, b.y1), colour, thickness);
        draw_label(canvas, b.class_name + " " + score_text(b.score),
                   cv::Point(static_cast<int>(b.x0) + 3, static_cast<int>(b.y0) + 14), colour);
      }
    }
    draw_3d(ctx, canvas, thickness);
    write(ctx.frame(), canvas);
  }

 private:
  static std::string size_text(const cv::Mat& m) {
    return std::to_string(m.cols) + "x" + std::to_string(m.rows);
  }

  static void draw_candidate(cv::Mat& canvas, const DoorCandidate2D& c, int thickness) {
    const std::vector<cv::Point> polygon = {to_point(c.left.a), to_point(c.right.a),
                                            to_point(c.right.b), to_point(c.left.b)};
    cv::polylines(canvas, polygon, true, kGreen, 1, cv::LINE_AA);
    cv::line(canvas, to_point(c.left.a), to_point(c.left.b), kGreen, thickness + 1, cv::LINE_AA);
    cv::line(canvas, to_point(c.right.a), to_point(c.right.b), kGreen, thickness + 1, cv::LINE_AA);
    if (c.top) cv::line(canvas, to_point(c.top->a), to_point(c.top->b), kBlue, thickness + 1);
  }

  void draw_3d(graph::ProcessContext& ctx, cv::Mat& canvas, int thickness) const {
    const auto doors = ctx.get(kDoors);
    const auto handles = ctx.get(kHandles);
    if (!doors && !handles) return;
    std::optional<Camera> camera;
    if (const auto c = ctx.get(kCamera); c && c->known) camera = *c;
    if (const auto s = ctx.get(kStereo)) camera = s->left;
    if (!camera) return;  // nothing to project with (e.g. a bare photo)
    Eigen::Isometry3d T_base_frame = Eigen::Isometry3d::Identity();
    if (world_) {
      const auto odometry = ctx.get(kOdometry);
      if (!odometry) throw graph::NodeError("overlay: frame: world needs T_world_base connected");
      T_base_frame = odometry->T.inverse();
    }
    const Projector project(*camera, T_base_frame);
    auto draw_handle = [&](const Eigen::Vector3d& position) {
      if (const auto p = project(position))
        cv::drawMarker(canvas, *p, kRed, cv::MARKER_CROSS, 8 * thickness + 8, thickness + 1);
    };
    if (doors) {
      for (const Door& door : *doors) {
        std::vector<cv::Point> polygon;
        for (const Eigen::Vector3d& corner : door.corners)
          if (const auto p = project(corner)) polygon.push_back(*p);
        if (polygon.size() >= 2) cv::polylines(canvas, polygon, true, kOrange, thickness + 1);
        if (const auto centre = project(door.center))
          draw_label(canvas, "door w " + score_text(door.width) + " m", *centre, kOrange);
        if (door.handle) draw_handle(door.handle->position);
      }
    }
    if (handles) {
      for (const Handle& handle : *handles) draw_handle(handle.position);
    }
  }

  void write(const graph::FrameInfo& frame, const cv::Mat& canvas) const {
    std::string name = fs::path(frame.source).replace_extension().generic_string();
    for (char& c : name)
      if (c == '/' || c == '\\' || c == ':') c = '_';
    char number[24];
    std::snprintf(number, sizeof number, "%06lld", static_cast<long long>(frame.frame));
    std::string file_name = number;
    if (!name.empty()) file_name += "_" + name;
    const fs::path final_path = fs::path(folder_) / (file_name + extension_);
    const fs::path temporary = fs::path(folder_) / (file_name + ".partial" + extension_);
    if (!cv::imwrite(temporary.string(), canvas))
      throw graph::NodeError("overlay: cannot write " + temporary.string());
    fs::rename(temporary, final_path);
  }

  std::string folder_;
  std::int64_t every_n_ = 1;
  std::string extension_;
  bool world_ = false;
};

}  // namespace

graph::NodeSpec overlay_sink_spec() {
  return graph::SpecBuilder("io.overlay_sink",
                            "Writes one picture per frame with edges, lines, door pairs, boxes "
                            "and projected 3D doors drawn on the image.")
      .input(kImage)
      .input(kEdges, /*optional=*/true)
      .input(kSegments, /*optional=*/true)
      .input(kCandidates, /*optional=*/true)
      .input(kBoxes, /*optional=*/true)
      .input(kDoors, /*optional=*/true)
      .input(kHandles, /*optional=*/true)
      .input(kCamera, /*optional=*/true)
      .input(kStereo, /*optional=*/true)
      .input(kOdometry, /*optional=*/true)
      .param_string("path", "", "folder for the pictures (created); empty switches the sink off")
      .param_int("every_n", 1, "frames", 1, {}, "draw every n-th frame (1 = all)")
      .param_enum("format", "png", {"png", "jpg"}, "picture format")
      .param_enum("frame", "base", {"base", "world"},
                  "frame of the 3D doors and handles: base, or world (needs T_world_base)")
      .example(kExample)
      .make<OverlaySink>();
}

}  // namespace lintel::io
