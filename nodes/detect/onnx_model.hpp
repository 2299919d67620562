// An ONNX network run through OpenCV DNN, with the image pre-processing both ONNX nodes of the
// detect family share (detect.onnx, detect.handle_heatmap): letterbox or stretch to the
// network's input size, BGR -> RGB, scale to 0..1, NCHW float blob; and the inverse mapping
// from network-input coordinates back to the image.
#pragma once

#include <filesystem>
#include <memory>
#include <mutex>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace lintel::detect {

enum class Resize {
  Letterbox,  // keep the aspect ratio, pad the rest with `pad_value` (YOLOv5/v8 convention)
  Stretch,    // resize both axes to the input size independently
};

struct Preprocess {
  int width = 640, height = 640;  // network input, px
  Resize resize = Resize::Letterbox;
  double pad_value = 114;  // grey level of the letterbox border (8-bit)
  bool swap_rb = true;     // BGR images -> RGB network input
  double pixel_scale = 1 / 255.0;
  int depth_channels = 0;  // 1: the network takes a 4th plane, depth (make_depth_plane)
};

// Where the image landed inside the network input: net = image * scale + pad, per axis, in
// continuous coordinates (pixel i spans [i, i + 1]).
struct InputMapping {
  double scale_x = 1, scale_y = 1;
  double pad_x = 0, pad_y = 0;
  int image_width = 0, image_height = 0;

  // A box edge or any continuous coordinate, network input -> image.
  double image_x(double net_x) const { return (net_x - pad_x) / scale_x; }
  double image_y(double net_y) const { return (net_y - pad_y) / scale_y; }
  // A pixel centre (integer = centre, OpenCV's convention), network input -> image.
  double image_pixel_x(double net_px) const { return image_x(net_px + 0.5) - 0.5; }
  double image_pixel_y(double net_py) const { return image_y(net_py + 0.5) - 0.5; }
};

// The letterboxed (or stretched) image as a 1 x 3 x height x width CV_32F blob. `bgr` is
// 8-bit BGR or grey. `mapping` receives the placement.
cv::Mat make_blob(const cv::Mat& bgr, const Preprocess& pre, InputMapping& mapping);

// The 1 x 4 x height x width blob: `blob` (1 x 3 x h x w from make_blob) with the depth image
// placed exactly as the colour was (`mapping`; nearest neighbour, so that holes stay holes and
// edges are not blended) appended as a 4th plane, min(d, depth_max_m) / depth_max_m; holes (0,
// not finite) and the letterbox border are 0. `depth` is CV_32FC1 metres, the image's size.
cv::Mat add_depth_plane(const cv::Mat& blob, const cv::Mat& depth, const Preprocess& pre,
                        const InputMapping& mapping, double depth_max_m);

// A network loaded from an ONNX file. Loading checks the file and runs the network once on a
// blank input of `pre`'s size (3 planes, or 4 with `pre.depth_channels`) so that a model that
// cannot run at that size, or whose output is unusable, fails when the graph is built rather than
// on the first frame. Throws graph::NodeError naming the file. forward() is thread-safe (one call
// at a time: OpenCV's Net is not re-entrant, and it parallelises each call internally).
class OnnxModel {
 public:
  OnnxModel(const std::filesystem::path& file, const Preprocess& pre);
  const std::filesystem::path& file() const { return file_; }
  // Shapes of the outputs of the dry run (first output first).
  const std::vector<std::vector<int>>& output_shapes() const { return output_shapes_; }
  // The network's outputs, in the order of output_shapes().
  std::vector<cv::Mat> forward(const cv::Mat& blob) const;

 private:
  std::filesystem::path file_;
  struct Impl;
  std::shared_ptr<Impl> impl_;
  std::vector<std::vector<int>> output_shapes_;
};

// "[1, 25200, 85]"
std::string shape_text(const std::vector<int>& shape);
std::vector<int> mat_shape(const cv::Mat& mat);

}  // namespace lintel::detect
