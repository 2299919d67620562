// Disparity of a rectified stereo pair by semi-global block matching, reprojected to 3D points
// (DRC stereo poster, section B "Reproject the image in the 3D space").
// The poster takes the Multisense head's own disparity; here OpenCV's StereoSGBM computes it,
// optionally on a downscaled pair for speed (the disparity is scaled back and upsampled with
// nearest neighbours, so depth edges are not smeared). Points: Q built from the left camera and
// the baseline (OpenCV's Q for a right camera at +baseline along x, with a fy/fx row so that
// fx != fy reprojects correctly): X = (u - cx) Z / fx, Y = (v - cy) Z / fy, Z = fx b / d.
// Disparities below min_depth_disparity, the speckle-filtered ones and unmatched pixels are NaN.
// Inputs:  left    Image          rectified left image (BGR8 or grey8)
//          right   Image          rectified right image, same size and type
//          stereo  StereoCamera   left intrinsics (known), baseline > 0
// Outputs: disparity  Disparity   full-resolution disparity (px of the left image) and points
//                                 (CV_32FC3, left optical frame, m; NaN = none)
// Params:  num_disparities 96 (px at the matching resolution, multiple of 16), block_size 5,
//          p1 0 / p2 0 (0 = 8·c·b² / 32·c·b²), uniqueness 10 %, speckle_window 100 px,
//          speckle_range 2 px, disp12_max_diff 1, pre_filter_cap 31, mode sgbm_3way,
//          downscale 2, max_depth_m 8, pad_left true (match the left border too: SGBM alone
//          leaves the first num_disparities columns empty, where a near door's left edge is)
// Example:
//   - id: disparity
//     type: stereo.disparity
//     params: {num_disparities: 96, block_size: 5, downscale: 2}
//     inputs: {left: input.left, right: input.right, stereo: input.stereo}
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "graph/node.hpp"
#include "nodes/common/image_types.hpp"
#include "nodes/image/image_ops.hpp"
#include "nodes/stereo/stereo_geometry.hpp"

namespace lintel::stereo {
namespace {

constexpr graph::Input<Image> kLeft{"left", "rectified left image (BGR8 or grey8)"};
constexpr graph::Input<Image> kRight{"right", "rectified right image, same size and type"};
constexpr graph::Input<StereoCamera> kStereo{"stereo", "rectified rig: left intrinsics, baseline"};
constexpr graph::Output<Disparity> kDisparity{
    "disparity", "disparity of the left image (px, full resolution) and its 3D points (m)"};

constexpr const char* kExample = R"(- id: disparity
  type: stereo.disparity
  params: {num_disparities: 96, block_size: 5, downscale: 2}
  inputs: {left: input.left, right: input.right, stereo: input.stereo}
)";

int sgbm_mode(const std::string& mode) {
  if (mode == "sgbm") return cv::StereoSGBM::MODE_SGBM;
  if (mode == "hh") return cv::StereoSGBM::MODE_HH;
  if (mode == "hh4") return cv::StereoSGBM::MODE_HH4;
  return cv::StereoSGBM::MODE_SGBM_3WAY;
}

std::string size_text(const cv::Mat& m) {
  std::string s = std::to_string(m.cols);
  s += "x";
  s += std::to_string(m.rows);
  return s;
}

class DisparityNode final : public graph::Node {
 public:
  explicit DisparityNode(const graph::Params& params)
      : num_disparities_(static_cast<int>(params.get_int("num_disparities"))),
        block_size_(static_cast<int>(params.get_int("block_size"))),
        p1_(static_cast<int>(params.get_int("p1"))),
        p2_(static_cast<int>(params.get_int("p2"))),
        uniqueness_(static_cast<int>(params.get_int("uniqueness"))),
        speckle_window_(static_cast<int>(params.get_int("speckle_window"))),
        speckle_range_(static_cast<int>(params.get_int("speckle_range"))),
        disp12_max_diff_(static_cast<int>(params.get_int("disp12_max_diff"))),
        pre_filter_cap_(static_cast<int>(params.get_int("pre_filter_cap"))),
        mode_(sgbm_mode(params.get_string("mode"))),
        downscale_(static_cast<int>(params.get_int("downscale"))),
        max_depth_m_(params.get_double("max_depth_m")),
        pad_left_(params.get_bool("pad_left")) {
    if (num_disparities_ % 16 != 0)
      throw graph::NodeError("num_disparities must be a multiple of 16, got " +
                             std::to_string(num_disparities_));
    if (block_size_ % 2 == 0)
      throw graph::NodeError("block_size must be odd, got " + std::to_string(block_size_));
    if (p1_ > 0 && p2_ > 0 && p2_ <= p1_)
      throw graph::NodeError("p2 must exceed p1 (SGBM smoothness penalties)");
  }

  void process(graph::ProcessContext& ctx) override {
    const auto left = ctx.get(kLeft);
    const auto right = ctx.get(kRight);
    const auto rig = ctx.get(kStereo);
    check_inputs(left->mat, right->mat, *rig);
    const cv::Mat left_grey = image::to_grey(left->mat, "input 'left'");
    const cv::Mat right_grey = image::to_grey(right->mat, "input 'right'");

    cv::Mat small_left = left_grey, small_right = right_grey;
    if (downscale_ > 1) {
      const cv::Size small(left_grey.cols / downscale_, left_grey.rows / downscale_);
      cv::resize(left_grey, small_left, small, 0, 0, cv::INTER_AREA);
      cv::resize(right_grey, small_right, small, 0, 0, cv::INTER_AREA);
    }
    // One matcher per call: StereoSGBM keeps scratch buffers and this node is stateless.
    const int channels = 1;
    const int p1 = p1_ > 0 ? p1_ : 8 * channels * block_size_ * block_size_;
    const int p2 = p2_ > 0 ? p2_ : 32 * channels * block_size_ * block_size_;
    auto matcher = cv::StereoSGBM::create(0, num_disparities_, block_size_, p1, p2,
                                          disp12_max_diff_, pre_filter_cap_, uniqueness_,
                                          speckle_window_, speckle_range_, mode_);
    // SGBM leaves the first num_disparities columns unmatched (the search would leave the
    // right image). Padding both images on the left lets those pixels match wherever their
    // true match is inside the right image (d <= u), e.g. a near door's left edge.
    const int pad = pad_left_ ? num_disparities_ : 0;
    if (pad > 0) {
      cv::Mat padded_left, padded_right;  // new buffers: small_* may alias the inputs
      cv::copyMakeBorder(small_left, padded_left, 0, 0, pad, 0, cv::BORDER_REPLICATE);
      cv::copyMakeBorder(small_right, padded_right, 0, 0, pad, 0, cv::BORDER_REPLICATE);
      small_left = padded_left;
      small_right = padded_right;
    }
    cv::Mat fixed_point;  // CV_16S, disparity x 16, (minDisparity - 1) x 16 = no match
    matcher->compute(small_left, small_right, fixed_point);
    if (pad > 0) fixed_point = fixed_point.colRange(pad, fixed_point.cols);

    Disparity out;
    cv::Mat small_disparity;
    fixed_point.convertTo(small_disparity, CV_32F, static_cast<double>(downscale_) / 16.0);
    if (downscale_ > 1)
      cv::resize(small_disparity, out.disparity, left_grey.size(), 0, 0, cv::INTER_NEAREST);
    else
      out.disparity = small_disparity;
    const double min_disparity = rig->left.fx * rig->baseline / max_depth_m_;
    out.points = reproject(out.disparity, *rig, min_disparity);
    ctx.emplace(kDisparity, std::move(out));
  }

 private:
  void check_inputs(const cv::Mat& left, const cv::Mat& right, const StereoCamera& rig) const {
    if (left.empty() || right.empty())
      throw graph::NodeError(std::string("empty ") + (left.empty() ? "left" : "right") + " image");
    if (left.size() != right.size() || left.type() != right.type())
      throw graph::NodeError("left image " + size_text(left) + " and right image " +
                             size_text(right) +
                             " differ in size or type; a rectified pair is needed");
    if (left.depth() != CV_8U ||
        (left.channels() != 1 && left.channels() != 3 && left.channels() != 4))
      throw graph::NodeError("images must be 8-bit grey, BGR or BGRA");
    check_rig(rig, left.cols, left.rows);
    if (left.cols / downscale_ <= num_disparities_ + block_size_)
      throw graph::NodeError("image " + size_text(left) + " at downscale " +
                             std::to_string(downscale_) + " is too narrow for num_disparities " +
                             std::to_string(num_disparities_));
  }

  int num_disparities_, block_size_, p1_, p2_, uniqueness_, speckle_window_, speckle_range_,
      disp12_max_diff_, pre_filter_cap_, mode_, downscale_;
  double max_depth_m_;
  bool pad_left_;
};

}  // namespace

graph::NodeSpec disparity_spec() {
  return graph::SpecBuilder(
             "stereo.disparity",
             "Rectified stereo pair -> SGBM disparity and 3D points (Q reprojection).")
      .input(kLeft)
      .input(kRight)
      .input(kStereo)
      .output(kDisparity)
      .param_int("num_disparities", 96, "px", 16, 512,
                 "disparity search range at the matching resolution, multiple of 16; the nearest "
                 "depth seen is fx·b / (downscale·num_disparities) (96 at downscale 2, fx 400, "
                 "b 0.12: 0.25 m)")
      .param_int("block_size", 5, "px", 1, 21, "SGBM matched block size, odd")
      .param_int("p1", 0, "", 0, 100000,
                 "SGBM penalty for disparity changes of 1 between neighbours; 0 = 8·block_size²")
      .param_int("p2", 0, "", 0, 400000,
                 "SGBM penalty for larger disparity changes, > p1; 0 = 32·block_size²")
      .param_int("uniqueness", 10, "%", 0, 100,
                 "margin by which the best cost must beat the second best")
      .param_int("speckle_window", 100, "px", 0, 10000,
                 "largest connected disparity blob treated as speckle and removed (0 = off)")
      .param_int("speckle_range", 2, "px", 0, 64,
                 "disparity variation within one connected component (x16 internally)")
      .param_int("disp12_max_diff", 1, "px", -1, 64,
                 "left-right consistency check tolerance (-1 = off)")
      .param_int("pre_filter_cap", 31, "", 1, 63, "truncation of the prefiltered x-derivative")
      .param_enum("mode", "sgbm_3way", {"sgbm", "sgbm_3way", "hh", "hh4"},
                  "SGBM variant: 5-direction sgbm, 3-way (fastest), full 8-direction hh, hh4")
      .param_int("downscale", 2, "", 1, 4,
                 "match on the pair shrunk by this factor (INTER_AREA), then scale the disparity "
                 "back to full resolution")
      .param_double("max_depth_m", 8.0, "m", 0.1, 1000,
                    "points farther than this (disparity below fx·b / max_depth) are NaN")
      .param_bool("pad_left", true,
                  "pad the pair on the left by num_disparities columns so the left image's first "
                  "columns are matched too (OpenCV leaves them empty); costs that much more width")
      .example(kExample)
      .make<DisparityNode>();
}

}  // namespace lintel::stereo
