// Depth registered to the colour camera (nodes/io/depth_to_color.hpp).
#include "nodes/io/depth_to_color.hpp"

#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>

namespace lintel::io {
namespace {

// Metres of raw depth pixel (u, v): uint16 * scale, or the float itself; 0 for no return.
double metres_at(const cv::Mat& raw, int v, int u, double scale) {
  if (raw.type() == CV_16UC1) return raw.ptr<std::uint16_t>(v)[u] * scale;
  const float z = raw.ptr<float>(v)[u];
  return std::isfinite(z) ? z : 0.0;
}

}  // namespace

bool same_camera(const Camera& a, const Camera& b) {
  return a.fx == b.fx && a.fy == b.fy && a.cx == b.cx && a.cy == b.cy && a.width == b.width &&
         a.height == b.height && a.T_base_camera.isApprox(b.T_base_camera, 1e-12);
}

DepthToColor::DepthToColor(const Camera& depth, const Camera& color, double scale)
    : depth_(depth), color_(color), scale_(scale), pass_through_(same_camera(color, depth)) {
  T_color_depth_ = color_.T_base_camera.inverse() * depth_.T_base_camera;
  if (pass_through_ || !T_color_depth_.isApprox(Eigen::Isometry3d::Identity(), 1e-9)) return;
  resample_.assign(static_cast<std::size_t>(color_.width) * color_.height, -1);
  for (int v = 0; v < color_.height; ++v)
    for (int u = 0; u < color_.width; ++u) {
      const double x = (u - color_.cx) / color_.fx, y = (v - color_.cy) / color_.fy;
      const long du = std::lround(depth_.fx * x + depth_.cx);
      const long dv = std::lround(depth_.fy * y + depth_.cy);
      if (du < 0 || dv < 0 || du >= depth_.width || dv >= depth_.height) continue;
      resample_[static_cast<std::size_t>(v) * color_.width + u] =
          static_cast<int>(dv * depth_.width + du);
    }
}

cv::Mat DepthToColor::operator()(const cv::Mat& raw) const {
  if (pass_through_) {
    cv::Mat metres;
    raw.convertTo(metres, CV_32F, raw.type() == CV_16UC1 ? scale_ : 1.0);
    if (raw.type() == CV_32FC1) cv::patchNaNs(metres, 0.0);
    return metres;
  }
  return resample_.empty() ? reproject(raw) : resample(raw);
}

cv::Mat DepthToColor::resample(const cv::Mat& raw_in) const {
  const cv::Mat raw = raw_in.isContinuous() ? raw_in : raw_in.clone();
  cv::Mat out(color_.height, color_.width, CV_32FC1, cv::Scalar(0));
  auto* z = out.ptr<float>(0);
  if (raw.type() == CV_16UC1) {
    const auto* in = raw.ptr<std::uint16_t>(0);
    for (std::size_t i = 0; i < resample_.size(); ++i)
      if (resample_[i] >= 0) z[i] = static_cast<float>(in[resample_[i]] * scale_);
  } else {
    const auto* in = raw.ptr<float>(0);
    for (std::size_t i = 0; i < resample_.size(); ++i)
      if (resample_[i] >= 0 && std::isfinite(in[resample_[i]])) z[i] = in[resample_[i]];
  }
  return out;
}

cv::Mat DepthToColor::reproject(const cv::Mat& raw) const {
  cv::Mat out(color_.height, color_.width, CV_32FC1, cv::Scalar(0));
  const Eigen::Matrix3d R = T_color_depth_.linear();
  const Eigen::Vector3d t = T_color_depth_.translation();
  for (int v = 0; v < raw.rows; ++v) {
    for (int u = 0; u < raw.cols; ++u) {
      const double depth = metres_at(raw, v, u, scale_);
      if (!(depth > 0)) continue;
      const Eigen::Vector3d p = R * back_project(depth_, {u, v}, depth) + t;
      const std::optional<Eigen::Vector2d> pixel = project(color_, p);
      if (!pixel) continue;
      const long x = std::lround(pixel->x()), y = std::lround(pixel->y());
      if (x < 0 || y < 0 || x >= color_.width || y >= color_.height) continue;
      float& z = out.at<float>(static_cast<int>(y), static_cast<int>(x));
      if (z == 0.0f || p.z() < z) z = static_cast<float>(p.z());
    }
  }
  return out;
}

}  // namespace lintel::io
