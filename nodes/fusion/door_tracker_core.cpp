#include "nodes/fusion/door_tracker_core.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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

// The leaf edges a measurement places, as coordinates along the door frame's lateral (D.col(1))
// and vertical (D.col(2)) axes, the lower coordinate first, and whether each is in view (its
// image side is not cut). Image sides: 0 left, 1 right, 2 top, 3 bottom.
struct Edges {
  double lateral[2], vertical[2];
  bool lateral_seen[2], vertical_seen[2];
};

Edges edges_of(const DoorMeasurement& m, const Eigen::Isometry3d& T_world_camera,
               const Eigen::Matrix3d& D, const bool side_cut[4]) {
  const auto& c = m.corners;  // camera frame: top-left, top-right, bottom-right, bottom-left
  const double left = D.col(1).dot(T_world_camera * (0.5 * (c[0] + c[3])));
  const double right = D.col(1).dot(T_world_camera * (0.5 * (c[1] + c[2])));
  const double top = D.col(2).dot(T_world_camera * (0.5 * (c[0] + c[1])));
  const double bottom = D.col(2).dot(T_world_camera * (0.5 * (c[2] + c[3])));
  Edges e{};
  const bool left_low = left <= right, bottom_low = bottom <= top;
  e.lateral[0] = left_low ? left : right;
  e.lateral[1] = left_low ? right : left;
  e.lateral_seen[0] = !side_cut[left_low ? 0 : 1];
  e.lateral_seen[1] = !side_cut[left_low ? 1 : 0];
  e.vertical[0] = bottom_low ? bottom : top;
  e.vertical[1] = bottom_low ? top : bottom;
  e.vertical_seen[0] = !side_cut[bottom_low ? 3 : 2];
  e.vertical_seen[1] = !side_cut[bottom_low ? 2 : 3];
  return e;
}

}  // namespace

HandleSource handle_source_from_name(const std::string& name) {
  if (name == "boxes") return HandleSource::Boxes;
  if (name == "network") return HandleSource::Network;
  if (name == "auto") return HandleSource::Auto;
  throw std::invalid_argument("unknown handle_source '" + name + "' (boxes, network or auto)");
}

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
  const Eigen::Matrix3d D = door_rotation(filter_.normal());
  const double lateral = D.col(1).dot(filter_.handle() - filter_.centre());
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
    handle.position = T_base_world * filter_.handle();
    handle.axis = T_base_world.linear() * D.col(1);  // a lever along the leaf's width
    handle.score = last_score_;
    handle.cue = handle_from_network_ ? "heatmap" : "geometry";
    door.handle = handle;
  }
  return door;
}

// x0 = z0 (eq. 2.11) along what the first view saw; along a dimension it cut, the size starts
// at the prior (or the part seen, if larger) and the centre half of it from the edge in view,
// with the prior's spread in P along the direction that keeps that edge where it was seen.
void DoorTracker::initialise(const DoorMeasurement& m, const Eigen::Isometry3d& T_world_camera,
                             const MeasurementSigmas& sig, const bool side_cut[4]) {
  const Eigen::Vector3d normal = (T_world_camera.linear() * m.normal).normalized();
  const Eigen::Matrix3d D = door_rotation(normal);
  const Edges e = edges_of(m, T_world_camera, D, side_cut);
  const Eigen::Vector3d measured = T_world_camera * m.center;
  double size[2] = {m.height, m.width};                                // state rows 6, 7
  double along[2] = {D.col(2).dot(measured), D.col(1).dot(measured)};  // up, lateral
  DoorCovariance extra = DoorCovariance::Zero();
  auto place = [&](int k, int axis, const double edge[2], const bool seen[2], double prior,
                   double prior_sigma) {
    if (seen[0] && seen[1]) return;
    const double part = size[k];
    size[k] = std::max(part, prior);
    Eigen::Matrix<double, 11, 1> v = Eigen::Matrix<double, 11, 1>::Zero();
    v(6 + k) = 1;
    if (seen[0]) {
      along[k] = edge[0] + 0.5 * size[k];
      v.segment<3>(0) = 0.5 * D.col(axis);
    } else if (seen[1]) {
      along[k] = edge[1] - 0.5 * size[k];
      v.segment<3>(0) = -0.5 * D.col(axis);
    } else {  // no edge: the centre is anywhere that keeps the part seen on the leaf
      const double free = 0.5 * (size[k] - part) + prior_sigma;
      extra.block<3, 3>(0, 0) += free * free * D.col(axis) * D.col(axis).transpose();
    }
    extra += prior_sigma * prior_sigma * v * v.transpose();
  };
  place(0, 2, e.vertical, e.vertical_seen, params_.prior_height, params_.prior_height_sigma);
  place(1, 1, e.lateral, e.lateral_seen, params_.prior_width, params_.prior_width_sigma);
  StateMeasurement z;
  z.R = covariance_of(sig, normal);
  z.normal = normal;
  z.centre = measured + D.col(2) * (along[0] - D.col(2).dot(measured)) +
             D.col(1) * (along[1] - D.col(1).dot(measured));
  z.size = Eigen::Vector2d(size[0], size[1]);
  filter_.initialise(z);  // x0 = z0, P0 = sigma^2 I (eq. 2.11-2.12)
  filter_.inflate(extra);
  reference_normal_ = filter_.normal();
}

// The update of eq. 2.15-2.19 in two steps: the normal first; then, in the door frame of the
// updated normal (the centre's uncertainty turned with it), the plane's offset (the centre
// along the normal, always observed) and one row per leaf edge in view: lateral edges give
// centre -+ width / 2, the top and bottom centre -+ height / 2. An edge out of view gives no
// row, so what the view does not observe (e.g. the centre along the leaf and the width, when
// only the latch edge is in view) keeps its estimate instead of following the part seen.
void DoorTracker::update_door(const DoorMeasurement& m, const Eigen::Isometry3d& T_world_camera,
                              const MeasurementSigmas& sig, const bool side_cut[4],
                              std::vector<Block>& updated, std::vector<Block>& gated) {
  Eigen::Vector3d normal = (T_world_camera.linear() * m.normal).normalized();
  if (normal.dot(filter_.normal()) < 0) normal = -normal;
  const Eigen::Matrix3d D_before = door_rotation(filter_.normal());
  Eigen::MatrixXd Hn = Eigen::MatrixXd::Zero(3, 11);
  Hn.block<3, 3>(0, 3).setIdentity();
  const UpdateResult rn = filter_.update_rows(
      Hn, normal, Eigen::MatrixXd::Identity(3, 3) * (sig.normal * sig.normal), {Block::Normal});
  if (!rn.gated.empty()) {  // a bad normal spoils the whole door measurement
    gated = {Block::Normal, Block::Centre, Block::Size};
    return;
  }
  updated = rn.updated;
  const Eigen::Matrix3d D = door_rotation(filter_.normal());
  filter_.turn_centre_uncertainty(D * D_before.transpose());

  const Edges e = edges_of(m, T_world_camera, D, side_cut);
  // At most 5 rows: the plane's offset and 4 edges.
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(5, 11);
  Eigen::VectorXd z(5), sigma(5);
  int n = 0;
  auto row = [&](int axis, int size_index, double half_sign, double value, double s) {
    H.block<1, 3>(n, 0) = D.col(axis).transpose();
    if (size_index >= 0) H(n, size_index) = half_sign * 0.5;
    z(n) = value;
    sigma(n) = s;
    ++n;
  };
  row(0, -1, 0, D.col(0).dot(T_world_camera * m.center), sig.centre_normal);
  for (int k = 0; k < 2; ++k) {
    if (e.lateral_seen[k]) row(1, 7, k == 0 ? -1 : 1, e.lateral[k], sig.edge);
    if (e.vertical_seen[k]) row(2, 6, k == 0 ? -1 : 1, e.vertical[k], sig.edge);
  }
  const Eigen::MatrixXd R = sigma.head(n).array().square().matrix().asDiagonal();
  std::vector<Block> blocks{Block::Centre};
  if (n > 1) blocks.push_back(Block::Size);
  const UpdateResult r = filter_.update_rows(H.topRows(n), z.head(n), R, blocks);
  updated.insert(updated.end(), r.updated.begin(), r.updated.end());
  gated = r.gated;
}

// Which network handle is this door's: one standing network_handle_min..max_offset in front of
// the leaf plane this frame measured (the same plane the box-based handle's points are taken
// against, so both sources are held to one reference) and inside the leaf's extent in the door
// frame of the filter, just updated with this frame. The extent is taken from the state rather
// than from the selected door box's re-projection: it is in metres and filtered, so a loose or
// partial box (a camera at the handle sees part of the leaf) neither admits a handle on the
// casing or wall beside the leaf nor refuses one on the part of the leaf out of the box.
std::optional<Eigen::Vector3d> DoorTracker::network_handle(
    const Handles& handles, const DoorMeasurement& m, const Eigen::Isometry3d& T_world_base,
    const Eigen::Isometry3d& T_world_camera) const {
  const Eigen::Isometry3d T_camera_world = T_world_camera.inverse();
  const Eigen::Matrix3d D = door_rotation(filter_.normal());
  std::optional<Eigen::Vector3d> best;
  double best_score = -1;
  for (const Handle& h : handles) {
    if (!h.position.allFinite() || h.score <= best_score) continue;
    const Eigen::Vector3d world = T_world_base * h.position;
    const double offset = m.normal.dot(T_camera_world * world - m.center);  // towards the camera
    if (offset < params_.network_handle_min_offset || offset > params_.network_handle_max_offset)
      continue;
    const Eigen::Vector3d in_door = D.transpose() * (world - filter_.centre());
    if (std::abs(in_door.y()) > 0.5 * filter_.width() ||
        std::abs(in_door.z()) > 0.5 * filter_.height())
      continue;
    best = world;
    best_score = h.score;
  }
  return best;
}

TrackerFrame DoorTracker::step(const Boxes& detections, const Depth& depth, const Camera& camera,
                               const Eigen::Isometry3d& T_world_base,
                               const Handles* network_handles) {
  TrackerFrame out;
  DoorTrack track;
  track.strategy = name_of(params_.strategy);
  const Eigen::Isometry3d T_world_camera = T_world_base * camera.T_base_camera;
  const bool was_initialised = filter_.initialised();
  const double margin = std::max(params_.margin_px, params_.measurement.border_margin);
  auto cut = [&](const std::optional<Box>& b, int side) {
    return b && box_cut(*b, side, camera.width, camera.height, margin);
  };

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
    // A handle box at the image border holds part of the handle, whose centre would be off
    // the grasp point: such a handle is not measured (the door still is).
    bool handle_whole = selection.handle.has_value();
    for (int side = 0; side < 4 && handle_whole; ++side)
      handle_whole = !cut(selection.handle, side);
    m = measure_door(depth, camera, *selection.door, handle_whole ? &*selection.handle : nullptr,
                     mp, &why);
    if (!m) out.note = "measurement skipped: " + why;
  } else {
    out.note = was_initialised ? (validation.box ? "no detection matches the validation box"
                                                 : "the target re-projects outside the image")
                               : "no door detection to start from";
  }

  std::vector<Block> updated, gated;
  std::optional<bool> width_seen, height_seen;
  if (m) {
    // Which sides of the leaf are in view (thesis 3.5.1, refined per dimension): a side is cut
    // when the selected box or the re-projected state reaches that image border.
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
      initialise(*m, T_world_camera, sig, side_cut);
      updated = {Block::Centre, Block::Normal, Block::Size};
    } else {
      update_door(*m, T_world_camera, sig, side_cut, updated, gated);
    }
    width_seen = lateral_ok;
    height_seen = vertical_ok;
    // The handle, a world point (kalman.hpp); it needs the leaf's plane measured (its points
    // are those standing off the plane), and the whole width in view only when asked to.
    // Its source (handle_source): the handle box's points, or the network's handle on this
    // door; either goes through the same handle block, gate and R (the network gives no
    // per-handle spread to build another R from; docs/fusion.md).
    const bool door_ok = filter_.initialised() && !has(gated, Block::Normal);
    std::optional<Eigen::Vector3d> handle_world;
    bool from_network = false;
    if (door_ok && network_handles != nullptr && params_.handle_source != HandleSource::Boxes) {
      handle_world = network_handle(*network_handles, *m, T_world_base, T_world_camera);
      from_network = handle_world.has_value();
    }
    if (!handle_world && m->handle && params_.handle_source != HandleSource::Network)
      handle_world = T_world_camera * *m->handle;
    if (door_ok && handle_world && (lateral_ok || !params_.handle_needs_complete_door)) {
      StateMeasurement zh;
      zh.handle = *handle_world;
      zh.R = covariance_of(sig, filter_.normal());
      const UpdateResult r = filter_.update(zh);
      updated.insert(updated.end(), r.updated.begin(), r.updated.end());
      gated.insert(gated.end(), r.gated.begin(), r.gated.end());
      if (has(r.updated, Block::Handle)) handle_from_network_ = from_network;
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
  track.handle_in_door =
      door_rotation(filter_.normal()).transpose() * (filter_.handle() - filter_.centre());

  Door door = door_in_base(T_world_base.inverse());
  door.width_seen = width_seen;
  door.height_seen = height_seen;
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
