// The door Kalman filter (nodes/fusion/kalman.hpp; Kalman thesis 2.5): covariance shrinks with
// updates, the estimate converges to the truth within the filter's own 3-sigma, the innovation
// gate refuses a 1 m outlier, suspended blocks stay untouched, the measured normal's sign is
// made to agree with the state, and the noise model grows with range.
#include <gtest/gtest.h>

#include <random>

#include "nodes/fusion/kalman.hpp"

namespace lintel::fusion {
namespace {

struct Truth {
  Eigen::Vector3d centre{3.0, 0.2, 1.0};
  Eigen::Vector3d normal{-1.0, 0.0, 0.0};
  double height = 2.0, width = 0.9;
  Eigen::Vector3d handle{0.06, 0.38, 0.0};
};

// A measurement of `truth` with Gaussian noise of standard deviation `sigma` (all components),
// and R = sigma^2 I: the filter's noise model is exactly right.
StateMeasurement noisy(const Truth& truth, double sigma, std::mt19937& rng,
                       bool with_handle = true) {
  std::normal_distribution<double> noise(0.0, sigma);
  auto jitter = [&](Eigen::Vector3d v) {
    for (int i = 0; i < 3; ++i) v(i) += noise(rng);
    return v;
  };
  StateMeasurement z;
  z.centre = jitter(truth.centre);
  z.normal = jitter(truth.normal).normalized();
  z.size = Eigen::Vector2d(truth.height + noise(rng), truth.width + noise(rng));
  if (with_handle) z.handle = jitter(truth.handle);
  z.R = DoorCovariance::Identity() * sigma * sigma;
  return z;
}

DoorState truth_state(const Truth& t) {
  DoorState x;
  x << t.centre, t.normal, t.height, t.width, t.handle;
  return x;
}

TEST(DoorKalman, CovarianceShrinksMonotonicallyWithUpdates) {
  Truth truth;
  std::mt19937 rng(1);
  DoorKalman filter;
  filter.initialise(noisy(truth, 0.02, rng));
  DoorCovariance previous = filter.P();
  for (int k = 0; k < 40; ++k) {
    filter.predict();
    const UpdateResult r = filter.update(noisy(truth, 0.02, rng));
    ASSERT_TRUE(r.gated.empty()) << "frame " << k;
    for (int i = 0; i < 11; ++i)
      EXPECT_LE(filter.P()(i, i), previous(i, i) + 1e-15) << "state " << i << " frame " << k;
    previous = filter.P();
  }
  // Steady state of a random walk (q) seen through noise (r): P ~ q r for q << r, far below P0.
  EXPECT_LT(filter.P()(0, 0), 0.01 * 0.1 * 0.1);
}

TEST(DoorKalman, ConvergesToTheTruthWithinThreeSigmaUnderNoise) {
  Truth truth;
  std::mt19937 rng(7);
  KalmanParams params;
  params.gate_chi2 = 30;
  DoorKalman filter(params);
  filter.initialise(noisy(truth, 0.03, rng));
  for (int k = 0; k < 100; ++k) {
    filter.predict();
    filter.update(noisy(truth, 0.03, rng));
  }
  const DoorState error = filter.x() - truth_state(truth);
  for (int i = 0; i < 11; ++i) {
    const double sigma = std::sqrt(filter.P()(i, i));
    EXPECT_LE(std::abs(error(i)), 3 * sigma) << "state " << i;
    // 100 measurements of 3 cm noise: the filter's sigma is well below a centimetre.
    EXPECT_LT(sigma, 0.01) << "state " << i;
  }
  EXPECT_NEAR(filter.normal().norm(), 1.0, 1e-12);
}

TEST(DoorKalman, GateRefusesAOneMetreOutlierAndKeepsTheState) {
  Truth truth;
  std::mt19937 rng(3);
  KalmanParams params;
  params.gate_chi2 = 30;
  DoorKalman filter(params);
  filter.initialise(noisy(truth, 0.02, rng));
  for (int k = 0; k < 20; ++k) {
    filter.predict();
    filter.update(noisy(truth, 0.02, rng));
  }
  const DoorState before = filter.x();
  filter.predict();
  StateMeasurement outlier = noisy(truth, 0.02, rng, false);
  *outlier.centre += Eigen::Vector3d(0.0, 1.0, 0.0);  // a door 1 m to the side
  const UpdateResult r = filter.update(outlier);
  EXPECT_TRUE(r.updated.empty());
  ASSERT_EQ(r.gated.size(), 3u);  // centre, normal and size are gated together
  ASSERT_FALSE(r.mahalanobis2.empty());
  EXPECT_GT(r.mahalanobis2.front(), 30);
  EXPECT_EQ(filter.x(), before);
  // A good measurement after the outlier is still taken.
  filter.predict();
  EXPECT_EQ(filter.update(noisy(truth, 0.02, rng)).gated.size(), 0u);
}

TEST(DoorKalman, SuspendedBlocksAreNotTouched) {
  Truth truth;
  std::mt19937 rng(5);
  DoorKalman filter;
  filter.initialise(noisy(truth, 0.02, rng));
  filter.update(noisy(truth, 0.02, rng));
  const DoorState before = filter.x();
  const DoorCovariance P_before = filter.P();
  // Incomplete door (thesis 3.5.1): only the normal is measured.
  StateMeasurement z;
  z.normal = Eigen::Vector3d(-0.98, 0.2, 0.0).normalized();
  z.R = DoorCovariance::Identity() * 0.02 * 0.02;
  const UpdateResult r = filter.update(z);
  ASSERT_EQ(r.updated.size(), 1u);
  EXPECT_EQ(r.updated[0], Block::Normal);
  for (int i : {0, 1, 2, 6, 7, 8, 9, 10}) {
    EXPECT_EQ(filter.x()(i), before(i)) << "state " << i;
    EXPECT_EQ(filter.P()(i, i), P_before(i, i)) << "state " << i;
  }
  EXPECT_NE(filter.x()(4), before(4));  // the normal did move towards the measurement
}

TEST(DoorKalman, MeasuredNormalIsFlippedToAgreeWithTheState) {
  Truth truth;
  std::mt19937 rng(9);
  DoorKalman filter;
  filter.initialise(noisy(truth, 0.01, rng));
  StateMeasurement z;
  z.normal = Eigen::Vector3d(0.99, 0.1, 0.0).normalized();  // the same plane, the other sign
  z.R = DoorCovariance::Identity() * 0.01 * 0.01;
  filter.update(z);
  EXPECT_LT(filter.normal().x(), -0.98);  // stayed on the state's side, not averaged to zero
  EXPECT_NEAR(filter.normal().norm(), 1.0, 1e-12);
  EXPECT_GT(filter.normal().dot(Eigen::Vector3d(-0.99, -0.1, 0.0).normalized()), 0.99);
}

TEST(DoorKalman, FirstHandleMeasurementStartsTheHandleBlock) {
  Truth truth;
  std::mt19937 rng(11);
  DoorKalman filter;
  filter.initialise(noisy(truth, 0.01, rng, /*with_handle=*/false));
  EXPECT_FALSE(filter.handle_known());
  StateMeasurement z;
  z.handle = truth.handle;
  z.R = DoorCovariance::Identity() * 0.01 * 0.01;
  filter.update(z);
  EXPECT_TRUE(filter.handle_known());
  EXPECT_TRUE(filter.handle().isApprox(truth.handle));
  EXPECT_NEAR(filter.P()(8, 8), 0.01 * 0.01, 1e-12);
}

TEST(DoorKalman, UpdateBeforeInitialiseAndIncompleteFirstMeasurementAreRefused) {
  DoorKalman filter;
  StateMeasurement z;
  z.normal = Eigen::Vector3d::UnitX();
  EXPECT_THROW(filter.update(z), std::logic_error);
  EXPECT_THROW(filter.initialise(z), std::invalid_argument);
}

TEST(DoorFrame, IsRightHandedWithUpAndLateralAxes) {
  const Eigen::Matrix3d R = door_rotation(Eigen::Vector3d(-1, 0, 0));
  EXPECT_TRUE((R.transpose() * R).isIdentity(1e-12));
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_TRUE(R.col(2).isApprox(Eigen::Vector3d::UnitZ()));
  // A viewer at -x looking at the leaf (normal towards the viewer, -x): the viewer's right is -y.
  EXPECT_TRUE(R.col(1).isApprox(Eigen::Vector3d(0, -1, 0)));
}

TEST(NoiseModel, FollowsNguyenAxialNoiseAndGrowsWithRange) {
  EXPECT_NEAR(axial_sigma(0.4), 0.0012, 1e-12);
  EXPECT_NEAR(axial_sigma(2.4), 0.0012 + 0.0019 * 4.0, 1e-12);
  NoiseModelParams p;
  const MeasurementSigmas near = measurement_sigmas(1.0, 5000, 0.9, p);
  const MeasurementSigmas far = measurement_sigmas(4.0, 5000, 0.9, p);
  EXPECT_LT(near.centre_normal, far.centre_normal);
  EXPECT_LT(near.centre_plane, far.centre_plane);
  EXPECT_LT(near.size, far.size);
  EXPECT_LE(near.normal, far.normal);
  // Never below the floors, whatever the number of points.
  EXPECT_GE(near.size, p.size_floor);
  EXPECT_GE(near.centre_plane, p.centre_floor);
  // Only max_independent_points count: 5000 and 100 points give the same R.
  EXPECT_DOUBLE_EQ(measurement_sigmas(2.0, 5000, 0.9, p).centre_normal,
                   measurement_sigmas(2.0, p.max_independent_points, 0.9, p).centre_normal);
}

}  // namespace
}  // namespace lintel::fusion
