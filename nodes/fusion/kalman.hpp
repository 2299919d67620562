// The door Kalman filter of the Kalman thesis (section 2.5): an 11-D state
//   x = [door centre (world, 3), door normal (world, 3), height, width,
//        handle position (world, 3)]
// with F = H = I (a static door, eq. 2.6-2.8), x0 = z0 and P0 = sigma^2 I (eq. 2.11-2.12),
// predict (2.13-2.14) and update (2.15-2.19). Additions to the thesis, all documented in
// docs/fusion.md ("Tracker"):
// - block-wise updates: a measurement carries only the blocks that may be used this frame
//   (suspension rules of section 3.5.1 are decided by the caller), H selects those rows;
// - innovation gating: a block whose Mahalanobis distance exceeds a chi-square threshold is
//   not used (a person in front, a wrong box);
// - the normal is renormalised after each update, and a measured normal is flipped to agree
//   with the state before the update (a plane fit's normal has no sign);
// - R from the sensor's axial/lateral noise model (measurement_noise below);
// - the handle is a world point, not a point in the door frame: the thesis's door-frame handle
//   moves whenever the door centre does, and with the door only partly in view (a hand-held
//   camera at the handle) the centre along the leaf is not observed and wanders;
// - the centre's covariance is turned with the door frame when the normal changes
//   (turn_centre_uncertainty), so that a large uncertainty along the leaf does not leak into
//   the direction of the normal, where the plane measures the centre to millimetres.
//
// Door frame {D}: origin at the door centre; x = the door normal (towards the side it was first
// seen from), z = world up made orthogonal to the normal, y = z x x (to the right of a viewer
// facing the leaf from the normal side, i.e. along the width).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

namespace lintel::fusion {

using DoorState = Eigen::Matrix<double, 11, 1>;
using DoorCovariance = Eigen::Matrix<double, 11, 11>;

// Index ranges of the state blocks.
enum class Block { Centre, Normal, Size, Handle };
struct BlockRange {
  int first;
  int size;
};
BlockRange range_of(Block block);
const char* name_of(Block block);  // "centre", "normal", "size", "handle"

// One measurement in the state's form (world frame), with its
// covariance. Blocks that are absent are not measured.
struct StateMeasurement {
  std::optional<Eigen::Vector3d> centre, normal;
  std::optional<Eigen::Vector2d> size;  // height, width
  std::optional<Eigen::Vector3d> handle;
  DoorCovariance R = DoorCovariance::Identity();  // only the measured blocks' entries are read
};

struct KalmanParams {
  double initial_sigma = 0.1;  // P0 = sigma^2 I for the blocks of z0 (eq. 2.12)
  double unset_sigma = 10.0;   // P0 of a block z0 lacks (e.g. no handle yet)
  double q_centre = 1e-3;      // m per frame (process noise sigma, per block)
  double q_normal = 1e-3;      // per frame
  double q_size = 1e-3;        // m per frame
  double q_handle = 1e-3;      // m per frame
  double gate_chi2 = 0;        // per-block Mahalanobis^2 threshold; 0 = no gating
};

struct UpdateResult {
  std::vector<Block> updated;  // blocks that went into the update
  std::vector<Block> gated;    // blocks refused by the innovation gate
  std::vector<double>
      mahalanobis2;  // per measured block, in the order centre, normal, size, handle
};

class DoorKalman {
 public:
  explicit DoorKalman(KalmanParams params = {}) : params_(params) {}

  bool initialised() const { return initialised_; }
  // x0 = z0 (missing blocks: zero with unset_sigma), P0 = sigma^2 I. Needs centre, normal, size.
  void initialise(const StateMeasurement& z0);
  // F = I: x unchanged, P += Q.
  void predict();
  // Updates with the blocks z carries that pass the gate. The centre, normal and size blocks
  // are gated together (one door measurement: a bad box spoils all three); the handle alone.
  // The measured normal is flipped first when it points against the state's.
  UpdateResult update(const StateMeasurement& z);

  // A general linear update z = H x + v, v ~ N(0, R), gated as one group (the tracker's door
  // rows: the centre along chosen door-frame axes, the normal, width and height separately).
  // `blocks` are the state blocks the rows touch (reported in the result).
  UpdateResult update_rows(const Eigen::MatrixXd& H, const Eigen::VectorXd& z,
                           const Eigen::MatrixXd& R, const std::vector<Block>& blocks);
  // Adds to P (e.g. a prior along a dimension the first measurement could not see).
  void inflate(const DoorCovariance& extra) { P_ += extra; }
  // Turns the centre block's uncertainty (its rows and columns of P) by `R`, e.g. the rotation
  // from the door frame before a normal update to the one after it.
  void turn_centre_uncertainty(const Eigen::Matrix3d& R);

  const DoorState& x() const { return x_; }
  const DoorCovariance& P() const { return P_; }
  bool handle_known() const { return handle_known_; }

  Eigen::Vector3d centre() const { return x_.segment<3>(0); }
  Eigen::Vector3d normal() const { return x_.segment<3>(3); }
  double height() const { return x_(6); }
  double width() const { return x_(7); }
  Eigen::Vector3d handle() const { return x_.segment<3>(8); }  // world

 private:
  KalmanParams params_;
  bool initialised_ = false;
  bool handle_known_ = false;
  DoorState x_ = DoorState::Zero();
  DoorCovariance P_ = DoorCovariance::Identity();
};

// The rotation R_world_door of a door with unit normal `normal` (columns: normal, lateral, up),
// for the door frame above. `up` is the world's up (z).
Eigen::Matrix3d door_rotation(const Eigen::Vector3d& normal);

// Measurement noise of one plane-fit door measurement (docs/fusion.md, "Measurement noise"):
// per-point axial sigma_z(z) = 1.2 mm + 1.9 mm (z - 0.4)^2 and lateral sigma_l = 0.8 px * z / f
// (Nguyen et al. 2012), scaled to what a fit over `points` points gives with at most
// `max_independent_points` of them independent, plus floors for what no averaging removes:
// the box edges (size, in-plane centre) and the model. Standard deviations, metres / unit normal.
struct NoiseModelParams {
  double focal_px = 525;
  int max_independent_points = 100;
  double centre_floor = 0.01;   // m, in-plane centre
  double size_floor = 0.02;     // m, width and height
  double normal_floor = 0.01;   // unit-vector components (about 0.6 deg)
  double handle_floor = 0.008;  // m, per axis
};
struct MeasurementSigmas {
  double centre_normal = 0;  // along the normal
  double centre_plane = 0;   // in the leaf plane
  double edge = 0;           // one leaf edge's position in the leaf plane
  double normal = 0;         // per normal component
  double size = 0;           // width and height
  double handle = 0;         // per axis (door frame)
};
MeasurementSigmas measurement_sigmas(double range_m, int points, double extent_m,
                                     const NoiseModelParams& params);
// Axial sigma of one depth return at range z (Nguyen et al.), metres.
double axial_sigma(double z_m);

}  // namespace lintel::fusion
