#include "groundtruth/door_pose.hpp"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <cmath>
#include <limits>

namespace lintel::groundtruth {
namespace {

// Pinhole reprojection of one object point; pose = angle-axis (3) + translation (3).
struct CornerResidual {
  CornerResidual(const Eigen::Vector3d& object, const Eigen::Vector2d& image,
                 const TagCamera& camera)
      : object_(object),
        image_(image),
        fx_(camera.fx),
        fy_(camera.fy),
        cx_(camera.cx),
        cy_(camera.cy) {}

  template <typename T>
  bool operator()(const T* const pose, T* residual) const {
    const T p[3] = {T(object_.x()), T(object_.y()), T(object_.z())};
    T q[3];
    ceres::AngleAxisRotatePoint(pose, p, q);
    for (int i = 0; i < 3; ++i) q[i] += pose[3 + i];
    residual[0] = T(fx_) * q[0] / q[2] + T(cx_) - T(image_.x());
    residual[1] = T(fy_) * q[1] / q[2] + T(cy_) - T(image_.y());
    return true;
  }

  Eigen::Vector3d object_;
  Eigen::Vector2d image_;
  double fx_, fy_, cx_, cy_;
};

struct Errors {
  double rms = 0, max = 0, sum_sq = 0;
};

Errors reprojection(const std::vector<TagCorrespondence>& seen, const TagCamera& camera,
                    const Eigen::Isometry3d& T_camera_object) {
  Errors e;
  int n = 0;
  for (const auto& s : seen)
    for (std::size_t k = 0; k < 4; ++k) {
      const Eigen::Vector3d p = T_camera_object * s.object[k];
      if (p.z() <= 1e-6) {
        e.sum_sq = e.max = std::numeric_limits<double>::infinity();
        return e;
      }
      const Eigen::Vector2d q(camera.fx * p.x() / p.z() + camera.cx,
                              camera.fy * p.y() / p.z() + camera.cy);
      const double d = (q - s.image[k]).norm();
      e.sum_sq += d * d;
      e.max = std::max(e.max, d);
      ++n;
    }
  e.rms = n > 0 ? std::sqrt(e.sum_sq / n) : 0;
  return e;
}

}  // namespace

std::optional<RigidFit> fit_rigid_tags(const std::vector<TagCorrespondence>& seen,
                                       const TagCamera& camera, const RigidFitOptions& options) {
  // Start: the single-tag pose (moved to the object frame) that explains all corners best.
  std::optional<Eigen::Isometry3d> start;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& s : seen) {
    if (!s.T_camera_tag) continue;
    const Eigen::Isometry3d candidate = *s.T_camera_tag * s.T_object_tag.inverse();
    const double cost = reprojection(seen, camera, candidate).sum_sq;
    if (cost < best) best = cost, start = candidate;
  }
  if (!start) return std::nullopt;

  double pose[6];
  const Eigen::AngleAxisd aa(start->linear());
  const Eigen::Vector3d rvec = aa.angle() * aa.axis();
  for (int i = 0; i < 3; ++i) pose[i] = rvec[i], pose[3 + i] = start->translation()[i];
  ceres::Problem problem;
  for (const auto& s : seen)
    for (std::size_t k = 0; k < 4; ++k)
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<CornerResidual, 2, 6>(
                                   new CornerResidual(s.object[k], s.image[k], camera)),
                               new ceres::HuberLoss(options.huber_px), pose);
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = 1e-12;
  solver.parameter_tolerance = 1e-12;
  solver.logging_type = ceres::SILENT;
  solver.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);

  RigidFit fit;
  const Eigen::Vector3d r(pose[0], pose[1], pose[2]);
  fit.T_camera_object = Eigen::Isometry3d::Identity();
  if (r.norm() > 1e-15)
    fit.T_camera_object.linear() = Eigen::AngleAxisd(r.norm(), r.normalized()).toRotationMatrix();
  fit.T_camera_object.translation() = Eigen::Vector3d(pose[3], pose[4], pose[5]);
  Errors e = reprojection(seen, camera, fit.T_camera_object);
  if (!summary.IsSolutionUsable() || !std::isfinite(e.sum_sq) || e.sum_sq > best) {
    fit.T_camera_object = *start;  // never worse than the start
    e = reprojection(seen, camera, *start);
  }
  fit.rms_px = e.rms;
  fit.max_px = e.max;
  fit.tags = static_cast<int>(seen.size());
  for (const auto& s : seen) fit.tag_ids.push_back(s.id);
  return fit;
}

LayoutMatches match_layout(const DoorTagLayout& layout, const std::vector<TagDetection>& detections,
                           const TagCamera& camera) {
  LayoutMatches m;
  for (const auto& d : detections) {
    if (d.family != layout.family) continue;
    const LayoutTag* tag = layout.find(d.id);
    if (tag == nullptr) continue;
    auto& list = tag->on_frame ? m.frame : m.leaf;
    bool twice = false;  // the same id seen twice in one image is ambiguous: drop both
    for (auto it = list.begin(); it != list.end(); ++it)
      if (it->id == d.id) {
        list.erase(it);
        twice = true;
        break;
      }
    if (twice) continue;
    TagCorrespondence c;
    c.id = d.id;
    c.object = tag->corners_door();
    c.image = undistort_corners(d.corners, camera);
    c.T_object_tag = tag->T_door_tag;
    if (const auto pose = estimate_pose(d, tag->size, camera)) c.T_camera_tag = pose->T_camera_tag;
    list.push_back(c);
  }
  return m;
}

}  // namespace lintel::groundtruth
