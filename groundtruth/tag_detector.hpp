// AprilTag detection and per-tag pose over Debian's libapriltag 3.3 (thesis section 3.4,
// "AprilTag based approach": tags on the door are detected and their corners tracked).
//
// Conventions (docs/groundtruth.md, "Detector"):
// - `TagDetection::corners` are in the OpenCV pixel convention (the centre of pixel (0, 0) is at
//   (0, 0)). libapriltag puts pixel centres at +0.5, so its raw corners are ours + 0.5;
//   `raw_corners()` gives them back for comparisons with the detector's own output.
// - Corner order is the detector's `p[0..3]`: bottom-left, bottom-right, top-right, top-left of the
//   upright tag, which runs clockwise on screen.
// - `TagPose::T_camera_tag` uses the tag frame of apriltag_pose.h: origin at the tag centre, x
//   right, y down, z into the tag; corner i is at (∓s/2, ±s/2, 0) as in docs/sim.md.
//
// libapriltag quirks handled here: only estimate_tag_pose is exported (not the homography or the
// orthogonal-iteration functions, nor matd_*), and its rotation can come back with det(R) = −1;
// such a pose is replaced by OpenCV's IPPE-square solution on the same corners.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace lintel::groundtruth {

class TagError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TagDetectorParams {
  std::string family = "tag36h11";  // see tag_families()
  double decimation = 2.0;  // quad_decimate: detect quads on an image this many times smaller
  double blur = 0.0;        // quad_sigma: Gaussian blur sigma in px (negative sharpens)
  int threads = 1;
  bool refine_edges = true;  // snap quad edges to the strongest gradient (full resolution)
  int max_hamming = 1;       // bit errors corrected (0-2; more costs memory and false ids)
  // Re-measure the outer border edges to a fraction of a pixel and intersect them
  // (groundtruth/tag_subpixel.hpp); `srgb`: the image's 8-bit values are sRGB-encoded.
  bool subpixel = false;
  bool srgb = true;
};

// An 8-bit grey image owned by the caller (row-major, `stride` bytes per row).
struct GrayView {
  const std::uint8_t* data = nullptr;
  int width = 0, height = 0, stride = 0;
};

struct TagDetection {
  int id = 0;
  std::string family;
  int hamming = 0;
  double decision_margin = 0;
  std::array<Eigen::Vector2d, 4> corners;  // OpenCV convention, detector order
  Eigen::Vector2d center = Eigen::Vector2d::Zero();

  std::array<Eigen::Vector2d, 4> raw_corners() const;  // libapriltag's convention (+0.5 px)
};

// Pinhole camera with optional OpenCV distortion (k1 k2 p1 p2 [k3 ...]), OpenCV pixel convention.
struct TagCamera {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::vector<double> distortion;
};

// Families the Debian build ships and this wrapper accepts.
const std::vector<std::string>& tag_families();

class TagDetector {
 public:
  explicit TagDetector(const TagDetectorParams& params = {});  // throws TagError
  ~TagDetector();
  TagDetector(const TagDetector&) = delete;
  TagDetector& operator=(const TagDetector&) = delete;

  // Not thread-safe on one detector (libapriltag keeps a worker pool per detector).
  std::vector<TagDetection> detect(const GrayView& image) const;
  const TagDetectorParams& params() const { return params_; }

 private:
  struct Impl;
  TagDetectorParams params_;
  std::unique_ptr<Impl> impl_;
};

// Corners without lens distortion (ideal pinhole pixels); a copy when the camera has none.
std::array<Eigen::Vector2d, 4> undistort_corners(const std::array<Eigen::Vector2d, 4>& corners,
                                                 const TagCamera& camera);

// Projects a camera-frame point with the camera's distortion (OpenCV model).
Eigen::Vector2d project_point(const TagCamera& camera, const Eigen::Vector3d& p_camera);

struct TagPose {
  Eigen::Isometry3d T_camera_tag = Eigen::Isometry3d::Identity();
  double reprojection_rms_px = 0;  // of the four corners, on the (undistorted) image
  bool from_fallback = false;      // libapriltag's pose was improper (det R < 0); IPPE used
};

// Pose of one tag of edge `size_m`, from its (possibly distorted) corners. nullopt when no proper
// pose could be found.
std::optional<TagPose> estimate_pose(const TagDetection& detection, double size_m,
                                     const TagCamera& camera);

// The tag's corners in its own frame (apriltag_pose.h), detector order.
std::array<Eigen::Vector3d, 4> tag_object_corners(double size_m);

}  // namespace lintel::groundtruth
