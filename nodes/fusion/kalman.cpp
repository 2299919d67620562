#include "nodes/fusion/kalman.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lintel::fusion {

BlockRange range_of(Block block) {
  switch (block) {
    case Block::Centre:
      return {0, 3};
    case Block::Normal:
      return {3, 3};
    case Block::Size:
      return {6, 2};
    case Block::Handle:
      return {8, 3};
  }
  return {0, 0};
}

const char* name_of(Block block) {
  switch (block) {
    case Block::Centre:
      return "centre";
    case Block::Normal:
      return "normal";
    case Block::Size:
      return "size";
    case Block::Handle:
      return "handle";
  }
  return "?";
}

namespace {

// The measured values of z as an 11-vector (unmeasured blocks zero) and the blocks present.
DoorState stacked(const StateMeasurement& z, std::vector<Block>& present) {
  DoorState v = DoorState::Zero();
  if (z.centre) {
    v.segment<3>(0) = *z.centre;
    present.push_back(Block::Centre);
  }
  if (z.normal) {
    v.segment<3>(3) = *z.normal;
    present.push_back(Block::Normal);
  }
  if (z.size) {
    v.segment<2>(6) = *z.size;
    present.push_back(Block::Size);
  }
  if (z.handle) {
    v.segment<3>(8) = *z.handle;
    present.push_back(Block::Handle);
  }
  return v;
}

std::vector<int> indices_of(const std::vector<Block>& blocks) {
  std::vector<int> out;
  for (Block b : blocks) {
    const BlockRange r = range_of(b);
    for (int i = 0; i < r.size; ++i) out.push_back(r.first + i);
  }
  return out;
}

bool all_finite(const DoorState& v, const std::vector<int>& rows) {
  return std::all_of(rows.begin(), rows.end(), [&](int i) { return std::isfinite(v(i)); });
}

}  // namespace

void DoorKalman::initialise(const StateMeasurement& z0) {
  if (!z0.centre || !z0.normal || !z0.size)
    throw std::invalid_argument("door filter: the first measurement needs centre, normal and size");
  std::vector<Block> present;
  x_ = stacked(z0, present);
  if (!all_finite(x_, indices_of(present)))
    throw std::invalid_argument("door filter: the first measurement is not finite");
  x_.segment<3>(3).normalize();
  P_ = DoorCovariance::Identity() * (params_.initial_sigma * params_.initial_sigma);
  handle_known_ = z0.handle.has_value();
  if (!handle_known_) {
    const BlockRange h = range_of(Block::Handle);
    P_.block(h.first, h.first, h.size, h.size) =
        Eigen::Matrix3d::Identity() * (params_.unset_sigma * params_.unset_sigma);
  }
  initialised_ = true;
}

void DoorKalman::predict() {
  if (!initialised_) return;
  const double q[4] = {params_.q_centre, params_.q_normal, params_.q_size, params_.q_handle};
  const Block blocks[4] = {Block::Centre, Block::Normal, Block::Size, Block::Handle};
  for (int b = 0; b < 4; ++b) {
    const BlockRange r = range_of(blocks[b]);
    for (int i = 0; i < r.size; ++i) P_(r.first + i, r.first + i) += q[b] * q[b];
  }
}

UpdateResult DoorKalman::update(const StateMeasurement& z_in) {
  if (!initialised_) throw std::logic_error("door filter: update before initialise");
  StateMeasurement z = z_in;
  // A plane's normal has no sign: make the measured one agree with the state first.
  if (z.normal && z.normal->dot(normal()) < 0) *z.normal = -*z.normal;

  UpdateResult result;
  std::vector<Block> present;
  const DoorState measured = stacked(z, present);

  // Gate groups: the door geometry together, the handle alone.
  std::vector<std::vector<Block>> groups(2);
  for (Block b : present) groups[b == Block::Handle ? 1 : 0].push_back(b);

  for (const auto& group : groups) {
    if (group.empty()) continue;
    const std::vector<int> rows = indices_of(group);
    if (!all_finite(measured, rows)) {
      result.gated.insert(result.gated.end(), group.begin(), group.end());
      continue;
    }
    // The first handle measurement starts the handle block instead of updating it.
    if (group.front() == Block::Handle && !handle_known_) {
      const BlockRange h = range_of(Block::Handle);
      x_.segment<3>(h.first) = measured.segment<3>(h.first);
      P_.block(h.first, 0, h.size, 11).setZero();
      P_.block(0, h.first, 11, h.size).setZero();
      P_.block(h.first, h.first, h.size, h.size) =
          z.R.block(h.first, h.first, h.size, h.size).cwiseMax(0.0);
      if (P_.block(h.first, h.first, h.size, h.size).diagonal().minCoeff() <= 0)
        P_.block(h.first, h.first, h.size, h.size) =
            Eigen::Matrix3d::Identity() * (params_.initial_sigma * params_.initial_sigma);
      handle_known_ = true;
      result.updated.push_back(Block::Handle);
      result.mahalanobis2.push_back(0.0);
      continue;
    }
    const int m = static_cast<int>(rows.size());
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m, 11);
    Eigen::VectorXd innovation(m);
    Eigen::MatrixXd R(m, m);
    for (int i = 0; i < m; ++i) {
      H(i, rows[i]) = 1.0;
      innovation(i) = measured(rows[i]) - x_(rows[i]);  // eq. 2.15
      for (int j = 0; j < m; ++j) R(i, j) = z.R(rows[i], rows[j]);
    }
    const Eigen::MatrixXd S = H * P_ * H.transpose() + R;  // eq. 2.16
    const Eigen::LDLT<Eigen::MatrixXd> S_ldlt(S);
    const double d2 = innovation.dot(S_ldlt.solve(innovation));
    result.mahalanobis2.push_back(d2);
    if (!std::isfinite(d2) || (params_.gate_chi2 > 0 && d2 > params_.gate_chi2)) {
      result.gated.insert(result.gated.end(), group.begin(), group.end());
      continue;
    }
    const Eigen::MatrixXd K = S_ldlt.solve(H * P_).transpose();  // eq. 2.17: P H^T S^-1
    x_ += K * innovation;                                        // eq. 2.18
    // eq. 2.19 in Joseph form, which stays symmetric positive semi-definite in floating point.
    const Eigen::MatrixXd I_KH = DoorCovariance::Identity() - K * H;
    P_ = I_KH * P_ * I_KH.transpose() + K * R * K.transpose();
    P_ = 0.5 * (P_ + P_.transpose()).eval();
    result.updated.insert(result.updated.end(), group.begin(), group.end());
  }
  const double n = x_.segment<3>(3).norm();
  if (!result.updated.empty() && n > 1e-9) x_.segment<3>(3) /= n;
  return result;
}

UpdateResult DoorKalman::update_rows(const Eigen::MatrixXd& H, const Eigen::VectorXd& z,
                                     const Eigen::MatrixXd& R, const std::vector<Block>& blocks) {
  if (!initialised_) throw std::logic_error("door filter: update before initialise");
  UpdateResult result;
  if (H.rows() == 0) return result;
  const Eigen::VectorXd innovation = z - H * x_;
  if (!innovation.allFinite()) {
    result.gated = blocks;
    return result;
  }
  const Eigen::MatrixXd S = H * P_ * H.transpose() + R;
  const Eigen::LDLT<Eigen::MatrixXd> S_ldlt(S);
  const double d2 = innovation.dot(S_ldlt.solve(innovation));
  result.mahalanobis2.push_back(d2);
  if (!std::isfinite(d2) || (params_.gate_chi2 > 0 && d2 > params_.gate_chi2)) {
    result.gated = blocks;
    return result;
  }
  const Eigen::MatrixXd K = S_ldlt.solve(H * P_).transpose();
  x_ += K * innovation;
  const Eigen::MatrixXd I_KH = DoorCovariance::Identity() - K * H;
  P_ = I_KH * P_ * I_KH.transpose() + K * R * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  const double n = x_.segment<3>(3).norm();
  if (n > 1e-9) x_.segment<3>(3) /= n;
  result.updated = blocks;
  return result;
}

void DoorKalman::turn_centre_uncertainty(const Eigen::Matrix3d& R) {
  Eigen::Matrix<double, 11, 11> T = Eigen::Matrix<double, 11, 11>::Identity();
  T.block<3, 3>(0, 0) = R;
  P_ = T * P_ * T.transpose();
  P_ = 0.5 * (P_ + P_.transpose()).eval();
}

Eigen::Matrix3d door_rotation(const Eigen::Vector3d& normal_in) {
  Eigen::Vector3d n = normal_in.normalized();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ() - n.dot(Eigen::Vector3d::UnitZ()) * n;
  if (up.norm() < 1e-6) up = Eigen::Vector3d::UnitX() - n.dot(Eigen::Vector3d::UnitX()) * n;
  up.normalize();
  Eigen::Matrix3d R;
  R.col(0) = n;
  R.col(1) = up.cross(n);
  R.col(2) = up;
  return R;
}

double axial_sigma(double z_m) {
  return 0.0012 + 0.0019 * (z_m - 0.4) * (z_m - 0.4);
}

MeasurementSigmas measurement_sigmas(double range_m, int points, double extent_m,
                                     const NoiseModelParams& params) {
  const double range = std::max(range_m, 0.1);
  const double n_eff =
      std::max(1.0, static_cast<double>(std::min(points, params.max_independent_points)));
  const double s_axial = axial_sigma(range);
  const double s_lateral = 0.8 * range / params.focal_px;  // Nguyen et al.: 0.8 px
  const double pixel = range / params.focal_px;            // one pixel of box edge, metres
  const double s_edge = std::hypot(s_lateral, pixel);
  const double extent = std::max(extent_m, 0.1);
  MeasurementSigmas s;
  // The plane's offset averages the axial noise over the independent points; the voxel grid
  // and the camera's per-frame bias leave a few millimetres that no averaging removes.
  s.centre_normal = std::hypot(s_axial / std::sqrt(n_eff), 0.003);
  // In-plane centre and size come from the leaf's extreme points (edges): mean and difference
  // of two edge positions, plus what the box and outlier removal add (the floors).
  s.centre_plane = std::hypot(s_edge / std::sqrt(2.0), params.centre_floor);
  s.size = std::hypot(s_edge * std::sqrt(2.0), params.size_floor);
  // One edge: the centre is the mean of two edges and the width their difference, so one
  // edge's sigma is sqrt(2) times the centre's (and 1/sqrt(2) times the width's).
  s.edge = std::hypot(s_edge, std::sqrt(2.0) * params.centre_floor);
  // Tilt of a least-squares plane over an extent L: sigma ~ sqrt(12 / N) sigma_z / L.
  s.normal = std::hypot(std::sqrt(12.0 / n_eff) * s_axial / extent, params.normal_floor);
  s.handle = std::hypot(std::hypot(s_axial, s_lateral), params.handle_floor);
  return s;
}

}  // namespace lintel::fusion
