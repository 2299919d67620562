// Joint pose of a rigid set of tags (a door leaf, or the frame/wall tags) from one image: the
// best single-tag pose as the start, then Ceres over the corner reprojection errors of every
// visible tag of the set with a Huber loss (thesis section 3.4 tracks the tag corners; using all
// of them jointly is this project's step beyond per-tag poses). Ceres stays in door_pose.cpp.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <vector>

#include "groundtruth/door_layout.hpp"
#include "groundtruth/tag_detector.hpp"

namespace lintel::groundtruth {

// One seen tag of the set: its corners in the object (door) frame and on the undistorted image.
struct TagCorrespondence {
  int id = 0;
  std::array<Eigen::Vector3d, 4> object;
  std::array<Eigen::Vector2d, 4> image;           // ideal pinhole pixels (OpenCV convention)
  std::optional<Eigen::Isometry3d> T_camera_tag;  // per-tag pose, when one was found
  Eigen::Isometry3d T_object_tag = Eigen::Isometry3d::Identity();
};

struct RigidFit {
  Eigen::Isometry3d T_camera_object = Eigen::Isometry3d::Identity();
  double rms_px = 0;  // over all corners after the fit
  double max_px = 0;
  int tags = 0;
  std::vector<int> tag_ids;
};

struct RigidFitOptions {
  double huber_px = 1.0;
  int max_iterations = 50;
};

// nullopt when no tag of the set has a pose to start from. `camera` without distortion.
std::optional<RigidFit> fit_rigid_tags(const std::vector<TagCorrespondence>& seen,
                                       const TagCamera& camera,
                                       const RigidFitOptions& options = {});

// The leaf's and the frame's correspondences of one image's detections under a layout
// (detections of other ids or families are ignored).
struct LayoutMatches {
  std::vector<TagCorrespondence> leaf, frame;
};
LayoutMatches match_layout(const DoorTagLayout& layout, const std::vector<TagDetection>& detections,
                           const TagCamera& camera);

}  // namespace lintel::groundtruth
