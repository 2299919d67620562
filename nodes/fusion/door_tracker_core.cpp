#include "nodes/fusion/door_tracker_core.hpp"

#include <algorithm>
#include <cmath>

#include "nodes/fusion/reprojection.hpp"

namespace lintel::fusion {
namespace {

constexpr double kPi = 3.14159265358979323846;

// R (world frame) of one door measurement from the noise model (kalman.hpp): the centre's
// along-normal and in-plane sigmas rotated into the world, isotropic normal and handle sigmas.
DoorCovariance covariance_of(const MeasurementSigmas& s, const Eigen::Vector3d& normal_world) {
  DoorCovariance R = DoorCovariance::Zero();
  const Eigen::Matrix3d D = door_rotation(normal_world);
  const Eigen::Vector3d var(s.centre_normal * s.centre_normal, s.centre_plane * s.centre_plane,
                            s.centre_plane * s.centre_plane);
  R.block<3, 3>(0, 0) = D * var.asDiagonal() * D.transpose();
  R.block<3, 3>(3, 3) = Eigen::Matrix3d::Identity() * (s.normal * s.normal);
  R.block<2, 2>(6, 6) = Eigen::Matrix2d::Identity() * (s.size * s.size);
  R.block<3, 3>(8, 8) = Eigen::Matrix3d::Identity() * (s.handle * s.handle);
  return R;
}

bool has(const std::vector<Block>& blocks, Block b) {
  return std::find(blocks.begin(), blocks.end(), b) != blocks.end();
}

}  // namespace

DoorTracker::DoorTracker(TrackerParams params)
    : params_(std::move(params)), filter_(params_.kalman) {}

std::array<Eigen::Vector3d, 4> DoorTracker::corners_world() const {
  const Eigen::Matrix3d D = door_rotation(filter_.normal());
  const Eigen::Vector3d c = filter_.centre();
  const Eigen::Vector3d half_w = 0.5 * filter_.width() * D.col(1);
  const Eigen::Vector3d half_h = 0.5 * filter_.height() * D.col(2);
  // Hinge on the viewer's left (-y) unless the handle says otherwise.
  const double hinge_sign = hinge() == "right" ? 1.0 : -1.0;
  const Eigen::Vector3d hinge_edge = hinge_sign * half_w;
  return {c + hinge_edge - half_h, c - hinge_edge - half_h, c - hinge_edge + half_h,
          c + hinge_edge + half_h};
}

std::string DoorTracker::hinge() const {
  if (!filter_.initialised() || !filter_.handle_known()) return "unknown";
  const double lateral = filter_.handle_in_door().y();
  if (std::abs(lateral) < params_.hinge_min_offset) return "unknown";
  return lateral > 0 ? "left" : "right";  // the hinge is opposite the handle (thesis 3.2)
}

Door DoorTracker::door_in_base(const Eigen::Isometry3d& T_base_world) const {
  Door door;
  const Eigen::Matrix3d D = door_rotation(filter_.normal());
  door.center = T_base_world * filter_.centre();
  door.normal = T_base_world.linear() * filter_.normal();
  door.width = filter_.width();
  door.height = filter_.height();
  for (const auto& c : corners_world()) door.corners.push_back(T_base_world * c);
  // Opening angle: of the normal against the first measured one, about the vertical.
  const Eigen::Vector2d now(filter_.normal().x(), filter_.normal().y());
  const Eigen::Vector2d first(reference_normal_.x(), reference_normal_.y());
  double angle = 0;
  if (now.norm() > 1e-6 && first.norm() > 1e-6)
    angle =
        std::acos(std::clamp(now.normalized().dot(first.normalized()), -1.0, 1.0)) * 180.0 / kPi;
  door.angle_deg = angle;
  door.state = angle < 2 ? "closed" : angle <= 45 ? "ajar" : "open";
  door.score = last_score_;
  if (filter_.handle_known()) {
    Handle handle;
    handle.position = T_base_world * (filter_.centre() + D * filter_.handle_in_door());
    handle.axis = T_base_world.linear() * D.col(1);  // a lever along the leaf's width
    handle.score = last_score_;
    handle.cue = "geometry";
    door.handle = handle;
  }
  return door;
}

TrackerFrame DoorTracker::step(const Boxes& detections, const Depth& depth, const Camera& camera,
                               const Eigen::Isometry3d& T_world_base) {
  TrackerFrame out;
  DoorTrack track;
  track.strategy = name_of(params_.strategy);
  const Eigen::Isometry3d T_world_camera = T_world_base * camera.T_base_camera;
  const bool was_initialised = filter_.initialised();

  // Predict (eq. 2.13-2.14) and re-project the prior (section 2.6).
  Reprojection validation;
  Selection selection;
  if (was_initialised) {
    filter_.predict();
    validation =
        reproject(corners_world(), T_world_camera, camera, params_.near_m, params_.margin_px);
    selection = select_box(detections, validation.box, params_.strategy, params_.iou_threshold,
                           params_.door_class, params_.handle_class);
  } else {
    selection.door = select_initial(detections, params_.initial_roi, params_.door_class,
                                    std::make_pair(camera.cx, camera.cy));
    if (selection.door)
      selection.handle = handle_inside(detections, *selection.door, params_.handle_class);
  }
  track.iou = selection.from_validation ? std::nullopt : selection.iou;

  std::optional<DoorMeasurement> m;
  if (selection.door) {
    MeasurementParams mp = params_.measurement;
    mp.up = T_world_camera.linear().transpose() * Eigen::Vector3d::UnitZ();
    std::string why;
    m = measure_door(depth, camera, *selection.door,
                     selection.handle ? &*selection.handle : nullptr, mp, &why);
    if (!m) out.note = "measurement skipped: " + why;
  } else {
    out.note = was_initialised ? (validation.box ? "no detection matches the validation box"
                                                 : "the target re-projects outside the image")
                               : "no door detection to start from";
  }

  std::vector<Block> updated, gated;
  if (m) {
    const Eigen::Vector3d centre = T_world_camera * m->center;
    Eigen::Vector3d normal = (T_world_camera.linear() * m->normal).normalized();
    // Which sides of the leaf are in view (thesis 3.5.1, refined per dimension): a side is cut
    // when the selected box or the re-projected state reaches that image border.
    const double margin = std::max(params_.margin_px, params_.measurement.border_margin);
    auto cut = [&](const std::optional<Box>& b, int side) {
      if (!b) return false;
      switch (side) {
        case 0:
          return b->x0 <= margin;
        case 1:
          return b->x1 >= camera.width - margin;
        case 2:
          return b->y0 <= margin;
        default:
          return b->y1 >= camera.height - margin;
      }
    };
    bool side_cut[4];
    for (int k = 0; k < 4; ++k) side_cut[k] = cut(selection.door, k) || cut(validation.box, k);
    const bool lateral_ok = !side_cut[0] && !side_cut[1];
    const bool vertical_ok = !side_cut[2] && !side_cut[3];
    const bool complete =
        lateral_ok && vertical_ok && (!was_initialised || validation.corners_inside);
    track.complete = complete;
    const double extent = std::max(0.1, std::min(m->width, m->height));
    const MeasurementSigmas sig = measurement_sigmas(m->range, m->inliers, extent, params_.noise);
    if (!was_initialised) {
      StateMeasurement z;
      z.R = covariance_of(sig, normal);
      z.normal = normal;
      z.centre = centre;
      z.size = Eigen::Vector2d(m->height, m->width);
      filter_.initialise(z);  // x0 = z0, P0 = sigma^2 I (eq. 2.11-2.12)
      // What the first view could not see starts as unknown.
      const Eigen::Matrix3d D = door_rotation(filter_.normal());
      const double big = filter_.unset_sigma() * filter_.unset_sigma();
      DoorCovariance extra = DoorCovariance::Zero();
      if (!lateral_ok) {
        extra.block<3, 3>(0, 0) += big * D.col(1) * D.col(1).transpose();
        extra(7, 7) += big;
      }
      if (!vertical_ok) {
        extra.block<3, 3>(0, 0) += big * D.col(2) * D.col(2).transpose();
        extra(6, 6) += big;
      }
      filter_.inflate(extra);
      reference_normal_ = filter_.normal();
      updated = {Block::Centre, Block::Normal, Block::Size};
    } else {
      if (normal.dot(filter_.normal()) < 0) normal = -normal;
      const Eigen::Matrix3d D = door_rotation(filter_.normal());
      // Rows: normal (3), centre along the normal (always: the plane), centre across and width
      // while both side edges are in view, centre up and height while top and bottom are.
      std::vector<std::pair<Eigen::Matrix<double, 1, 11>, std::pair<double, double>>> rows;
      auto row = [&](int col, double value, double sigma) {
        Eigen::Matrix<double, 1, 11> h = Eigen::Matrix<double, 1, 11>::Zero();
        h(col) = 1;
        rows.push_back({h, {value, sigma}});
      };
      auto centre_row = [&](int axis, double sigma) {
        Eigen::Matrix<double, 1, 11> h = Eigen::Matrix<double, 1, 11>::Zero();
        h.segment<3>(0) = D.col(axis).transpose();
        rows.push_back({h, {D.col(axis).dot(centre), sigma}});
      };
      for (int i = 0; i < 3; ++i) row(3 + i, normal(i), sig.normal);
      centre_row(0, sig.centre_normal);
      std::vector<Block> blocks{Block::Normal, Block::Centre};
      if (lateral_ok) {
        centre_row(1, sig.centre_plane);
        row(7, m->width, sig.size);
        blocks.push_back(Block::Size);
      }
      if (vertical_ok) {
        centre_row(2, sig.centre_plane);
        row(6, m->height, sig.size);
        if (blocks.back() != Block::Size) blocks.push_back(Block::Size);
      }
      const int n = static_cast<int>(rows.size());
      Eigen::MatrixXd H(n, 11);
      Eigen::VectorXd z(n);
      Eigen::MatrixXd R = Eigen::MatrixXd::Zero(n, n);
      for (int i = 0; i < n; ++i) {
        H.row(i) = rows[i].first;
        z(i) = rows[i].second.first;
        R(i, i) = rows[i].second.second * rows[i].second.second;
      }
      const UpdateResult r = filter_.update_rows(H, z, R, blocks);
      updated = r.updated;
      gated = r.gated;
    }
    // The handle, in the door frame of the updated state (docs/fusion.md: departure); it needs
    // the leaf's side edges in view (its lateral offset is from the centre line).
    const bool door_ok = filter_.initialised() && !has(gated, Block::Normal);
    if (door_ok && m->handle && (lateral_ok || !params_.handle_needs_complete_door)) {
      const Eigen::Matrix3d D = door_rotation(filter_.normal());
      StateMeasurement zh;
      zh.handle = D.transpose() * (T_world_camera * *m->handle - filter_.centre());
      zh.R = covariance_of(sig, normal);
      const UpdateResult r = filter_.update(zh);
      updated.insert(updated.end(), r.updated.begin(), r.updated.end());
      gated.insert(gated.end(), r.gated.begin(), r.gated.end());
    }
    if (!updated.empty()) {
      ++measurements_;
      frames_since_update_ = 0;
      last_score_ = selection.door->score;
    }
  }
  if (!filter_.initialised()) return out;  // no target yet: nothing to report
  if (updated.empty()) ++frames_since_update_;

  const bool door_updated =
      has(updated, Block::Centre) || has(updated, Block::Normal) || has(updated, Block::Size);
  if (door_updated) track.updated_blocks.push_back("door");
  if (has(updated, Block::Handle)) track.updated_blocks.push_back("handle");
  for (Block b : gated) track.gated_blocks.push_back(name_of(b));
  if (!was_initialised)
    track.status = "init";
  else if (!updated.empty())
    track.status = "updated";
  else if (m)
    track.status = "suspended";
  else if (frames_since_update_ > params_.lost_after || !validation.box)
    track.status = "lost";
  else
    track.status = "predicted";
  track.measurements = measurements_;
  track.hinge = hinge();
  track.handle_known = filter_.handle_known();
  track.handle_in_door = filter_.handle_in_door();

  Door door = door_in_base(T_world_base.inverse());
  door.track = track;
  out.door = std::move(door);
  if (selection.door) {
    Box b = *selection.door;
    b.class_name = params_.door_class;
    out.boxes.push_back(b);
    if (selection.handle) out.boxes.push_back(*selection.handle);
  }
  if (validation.box) out.boxes.push_back(*validation.box);
  return out;
}

}  // namespace lintel::fusion
