#include "nodes/detect/onnx_model.hpp"

#include <cmath>
#include <fstream>
#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include "graph/node.hpp"

namespace lintel::detect {
namespace fs = std::filesystem;

namespace {

// The first line of an OpenCV exception: the rest repeats the source location.
std::string first_line(const std::string& text) {
  const std::string line = text.substr(0, text.find('\n'));
  const auto error = line.find("error: ");
  return error == std::string::npos ? line : line.substr(error + 7);
}

}  // namespace

struct OnnxModel::Impl {
  mutable std::mutex mutex;
  mutable cv::dnn::Net net;
  std::vector<std::string> output_names;
};

cv::Mat make_blob(const cv::Mat& image, const Preprocess& pre, InputMapping& mapping) {
  if (image.empty()) throw graph::NodeError("input 'image' is empty");
  if (image.depth() != CV_8U || (image.channels() != 3 && image.channels() != 1))
    throw graph::NodeError("input 'image' must be 8-bit BGR or grey");
  cv::Mat bgr = image;
  if (image.channels() == 1) cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  mapping.image_width = bgr.cols;
  mapping.image_height = bgr.rows;
  cv::Mat placed;
  if (pre.resize == Resize::Stretch) {
    cv::resize(bgr, placed, cv::Size(pre.width, pre.height), 0, 0, cv::INTER_LINEAR);
    mapping.scale_x = static_cast<double>(pre.width) / bgr.cols;
    mapping.scale_y = static_cast<double>(pre.height) / bgr.rows;
    mapping.pad_x = mapping.pad_y = 0;
  } else {
    const double r = std::min(static_cast<double>(pre.width) / bgr.cols,
                              static_cast<double>(pre.height) / bgr.rows);
    const int w = std::max(1, static_cast<int>(std::lround(bgr.cols * r)));
    const int h = std::max(1, static_cast<int>(std::lround(bgr.rows * r)));
    cv::Mat resized;
    if (w == bgr.cols && h == bgr.rows) {
      resized = bgr;
    } else {
      cv::resize(bgr, resized, cv::Size(w, h), 0, 0, cv::INTER_LINEAR);
    }
    // Split the padding as YOLOv5/v8's letterbox does (the odd pixel goes right / bottom).
    const double dw = (pre.width - w) / 2.0, dh = (pre.height - h) / 2.0;
    const int left = static_cast<int>(std::lround(dw - 0.1));
    const int top = static_cast<int>(std::lround(dh - 0.1));
    cv::copyMakeBorder(resized, placed, top, pre.height - h - top, left, pre.width - w - left,
                       cv::BORDER_CONSTANT, cv::Scalar::all(pre.pad_value));
    mapping.scale_x = static_cast<double>(w) / bgr.cols;
    mapping.scale_y = static_cast<double>(h) / bgr.rows;
    mapping.pad_x = left;
    mapping.pad_y = top;
  }
  return cv::dnn::blobFromImage(placed, pre.pixel_scale, cv::Size(), cv::Scalar(), pre.swap_rb,
                                false, CV_32F);
}

cv::Mat add_depth_plane(const cv::Mat& blob, const cv::Mat& depth, const Preprocess& pre,
                        const InputMapping& mapping, double depth_max_m) {
  if (blob.dims != 4 || blob.size[1] != 3 || blob.size[2] != pre.height ||
      blob.size[3] != pre.width || blob.type() != CV_32F)
    throw graph::NodeError("add_depth_plane: not a 1x3xHxW blob of the input size");
  if (depth.type() != CV_32FC1) throw graph::NodeError("input 'depth' must be CV_32FC1 metres");
  if (!(depth_max_m > 0)) throw graph::NodeError("depth_max_m must be > 0");
  cv::Mat clean(depth.size(), CV_32FC1);
  for (int r = 0; r < depth.rows; ++r) {
    const float* in = depth.ptr<float>(r);
    float* out = clean.ptr<float>(r);
    for (int c = 0; c < depth.cols; ++c)
      out[c] = std::isfinite(in[c]) && in[c] > 0
                   ? static_cast<float>(std::min<double>(in[c], depth_max_m) / depth_max_m)
                   : 0.0f;
  }
  cv::Mat placed;
  if (pre.resize == Resize::Stretch) {
    cv::resize(clean, placed, cv::Size(pre.width, pre.height), 0, 0, cv::INTER_NEAREST);
  } else {
    const int w = std::max(1, static_cast<int>(std::lround(depth.cols * mapping.scale_x)));
    const int h = std::max(1, static_cast<int>(std::lround(depth.rows * mapping.scale_y)));
    cv::Mat resized;
    cv::resize(clean, resized, cv::Size(w, h), 0, 0, cv::INTER_NEAREST);
    const int left = static_cast<int>(mapping.pad_x), top = static_cast<int>(mapping.pad_y);
    cv::copyMakeBorder(resized, placed, top, pre.height - h - top, left, pre.width - w - left,
                       cv::BORDER_CONSTANT, cv::Scalar::all(0));
  }
  const int shape[] = {1, 4, pre.height, pre.width};
  cv::Mat out(4, shape, CV_32F);
  const std::size_t plane = static_cast<std::size_t>(pre.height) * pre.width;
  std::copy(blob.ptr<float>(), blob.ptr<float>() + 3 * plane, out.ptr<float>());
  float* dst = out.ptr<float>() + 3 * plane;
  for (int r = 0; r < pre.height; ++r) {
    const float* row = placed.ptr<float>(r);
    std::copy(row, row + pre.width, dst + static_cast<std::size_t>(r) * pre.width);
  }
  return out;
}

std::vector<int> mat_shape(const cv::Mat& mat) {
  std::vector<int> shape(mat.size.p, mat.size.p + mat.dims);
  return shape;
}

std::string shape_text(const std::vector<int>& shape) {
  std::string text = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i > 0) text += ", ";
    text += std::to_string(shape[i]);
  }
  text += "]";
  return text;
}

OnnxModel::OnnxModel(const fs::path& file, const Preprocess& pre)
    : file_(file), impl_(std::make_shared<Impl>()) {
  const std::string name = file.string();
  if (name.empty()) throw graph::NodeError("parameter 'model' is empty: give the ONNX file");
  if (!fs::is_regular_file(file))
    throw graph::NodeError("model file '" + name + "' does not exist (or is not a file)");
  {
    // An ONNX file is a protobuf ModelProto, whose first field is ir_version (tag 0x08).
    std::ifstream in(file, std::ios::binary);
    char first = 0;
    if (!in.get(first) || first != 0x08)
      throw graph::NodeError("model file '" + name +
                             "' is not an ONNX model (it does not start like an ONNX "
                             "ModelProto; export the network with torch.onnx / yolo export)");
  }
  try {
    impl_->net = cv::dnn::readNetFromONNX(name);
  } catch (const cv::Exception& e) {
    throw graph::NodeError("model file '" + name +
                           "' cannot be loaded by OpenCV DNN: " + first_line(e.what()));
  }
  if (impl_->net.empty())
    throw graph::NodeError("model file '" + name + "' holds no network OpenCV DNN can run");
  impl_->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  impl_->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  impl_->output_names = impl_->net.getUnconnectedOutLayersNames();

  const cv::Mat blank(pre.height, pre.width, CV_8UC3, cv::Scalar::all(pre.pad_value));
  InputMapping mapping;
  std::vector<cv::Mat> outputs;
  try {
    cv::Mat blob = make_blob(blank, pre, mapping);
    if (pre.depth_channels > 0)
      blob = add_depth_plane(blob, cv::Mat(pre.height, pre.width, CV_32FC1, cv::Scalar(0)), pre,
                             mapping, 1.0);
    outputs = forward(blob);
  } catch (const cv::Exception& e) {
    throw graph::NodeError(
        "model '" + name + "' does not run on a 1x" + std::to_string(3 + pre.depth_channels) + "x" +
        std::to_string(pre.height) + "x" + std::to_string(pre.width) +
        " input (set input_size to the size it was exported with): " + first_line(e.what()));
  }
  if (outputs.empty()) throw graph::NodeError("model '" + name + "' has no outputs");
  for (const cv::Mat& out : outputs) output_shapes_.push_back(mat_shape(out));
}

std::vector<cv::Mat> OnnxModel::forward(const cv::Mat& blob) const {
  std::lock_guard lock(impl_->mutex);
  impl_->net.setInput(blob);
  std::vector<cv::Mat> outputs;
  impl_->net.forward(outputs, impl_->output_names);
  // The Net reuses its buffers on the next call: hand out copies.
  for (cv::Mat& out : outputs) out = out.clone();
  return outputs;
}

}  // namespace lintel::detect
