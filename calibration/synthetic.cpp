// Synthetic hand-eye views (see synthetic.hpp).
#include "calibration/synthetic.hpp"

#include <cmath>
#include <random>

namespace lintel::calibration {
namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Isometry3d from_xyz_rpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy_deg) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = (Eigen::AngleAxisd(rpy_deg[2] * kDeg, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(rpy_deg[1] * kDeg, Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(rpy_deg[0] * kDeg, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  pose.translation() = xyz;
  return pose;
}

Eigen::Isometry3d perturb(const Eigen::Isometry3d& pose, std::mt19937_64& rng, double rot_sigma_rad,
                          double trans_sigma_m) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const Eigen::Vector3d r(normal(rng) * rot_sigma_rad, normal(rng) * rot_sigma_rad,
                          normal(rng) * rot_sigma_rad);
  const Eigen::Vector3d t(normal(rng) * trans_sigma_m, normal(rng) * trans_sigma_m,
                          normal(rng) * trans_sigma_m);
  Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
  if (r.norm() > 0) delta.linear() = Eigen::AngleAxisd(r.norm(), r.normalized()).toRotationMatrix();
  delta.translation() = t;
  return pose * delta;
}

}  // namespace

Eigen::Vector2d project(const CameraIntrinsics& K, const Eigen::Vector3d& p) {
  const double u = p.x() / p.z(), v = p.y() / p.z();
  const double r2 = u * u + v * v;
  const auto& d = K.distortion;
  const double radial = 1 + d[0] * r2 + d[1] * r2 * r2 + d[4] * r2 * r2 * r2;
  const double ud = u * radial + 2 * d[2] * u * v + d[3] * (r2 + 2 * u * u);
  const double vd = v * radial + d[2] * (r2 + 2 * v * v) + 2 * d[3] * u * v;
  return {K.fx * ud + K.cx, K.fy * vd + K.cy};
}

SyntheticSetup default_synthetic_setup(Mode mode) {
  SyntheticSetup setup;
  setup.mode = mode;
  setup.board = BoardLayout{"tag36h11", 5, 7, 0.04, 0.012, 0};
  setup.intrinsics =
      CameraIntrinsics{600, 600, 399.5, 299.5, 800, 600, {-0.05, 0.01, 0.0005, -0.0003, 0}};
  if (mode == Mode::kEyeInHand) {
    setup.hand_eye = from_xyz_rpy({0.03, -0.05, 0.06}, {1.5, -2.0, 90});
    // Board origin (bottom-left corner) of the simulator's board centred at (0.6, 0, 0.755).
    setup.target = from_xyz_rpy({0.6, 0, 0.755}, {0, 0, 0});
    setup.target.translation() -= setup.board.center();
  } else {
    // A camera 1.2 m in front of the base looking back at the workspace; board on the flange.
    setup.hand_eye = from_xyz_rpy({1.3, 0.1, 0.9}, {-110, 0, 95});
    setup.target = from_xyz_rpy({-0.08, -0.1, 0.05}, {3, -2, 4});
  }
  return setup;
}

SyntheticData make_synthetic(const SyntheticSetup& setup) {
  std::mt19937_64 rng(setup.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto uniform = [&](double a, double b) { return a + (b - a) * unit(rng); };
  SyntheticData data;
  data.input.mode = setup.mode;
  data.input.intrinsics = setup.intrinsics;
  const Eigen::Vector3d centre = setup.board.center();
  std::normal_distribution<double> pixel_noise(0.0,
                                               setup.pixel_sigma > 0 ? setup.pixel_sigma : 1.0);
  const int max_attempts = setup.poses * 50;
  for (int attempt = 0;
       attempt < max_attempts && static_cast<int>(data.input.views.size()) < setup.poses;
       ++attempt) {
    // Camera pose in the board frame, looking at the centre.
    const double distance = uniform(setup.min_distance_m, setup.max_distance_m);
    const double elevation = uniform(setup.min_elevation_deg, setup.max_elevation_deg) * kDeg;
    const double azimuth = (uniform(-0.5, 0.5) * setup.azimuth_span_deg - 90) * kDeg;
    const Eigen::Vector3d position =
        centre + distance * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                            std::cos(elevation) * std::sin(azimuth),
                                            std::sin(elevation));
    const Eigen::Vector3d aim =
        centre + Eigen::Vector3d(uniform(-0.03, 0.03), uniform(-0.03, 0.03), 0);
    const Eigen::Vector3d z = (aim - position).normalized();
    Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitY());
    if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitX();
    x.normalize();
    const Eigen::Vector3d y = z.cross(x);
    Eigen::Matrix3d R;
    R << x, y, z;
    R = R * Eigen::AngleAxisd(uniform(-setup.max_roll_deg, setup.max_roll_deg) * kDeg,
                              Eigen::Vector3d::UnitZ())
                .toRotationMatrix();
    Eigen::Isometry3d T_board_camera = Eigen::Isometry3d::Identity();
    T_board_camera.linear() = R;
    T_board_camera.translation() = position;
    const Eigen::Isometry3d T_camera_board = T_board_camera.inverse();

    ViewCorners view;
    view.name = "view " + std::to_string(data.input.views.size());
    for (int id = setup.board.first_id;
         id < setup.board.first_id + setup.board.rows * setup.board.cols; ++id) {
      const auto corners = *setup.board.tag_corners(id);
      std::vector<Eigen::Vector2d> pixels;
      for (const Eigen::Vector3d& corner : corners) {
        const Eigen::Vector3d p = T_camera_board * corner;
        if (p.z() < 0.05) break;
        const Eigen::Vector2d px = project(setup.intrinsics, p);
        if (px.x() < 2 || px.y() < 2 || px.x() > setup.intrinsics.width - 3 ||
            px.y() > setup.intrinsics.height - 3)
          break;
        pixels.push_back(px);
      }
      if (pixels.size() != 4) continue;  // the detector needs the whole tag
      for (int k = 0; k < 4; ++k) {
        Eigen::Vector2d px = pixels[k];
        if (setup.pixel_sigma > 0) px += Eigen::Vector2d(pixel_noise(rng), pixel_noise(rng));
        view.pixels.push_back(px);
        view.board_points.push_back(corners[k]);
      }
    }
    if (view.pixels.size() < 40) continue;  // too little of the board in view: draw again
    Eigen::Isometry3d T_base_ee;
    if (setup.mode == Mode::kEyeInHand) {
      T_base_ee = setup.target * T_board_camera * setup.hand_eye.inverse();
    } else {
      T_base_ee = setup.hand_eye * T_camera_board * setup.target.inverse();
    }
    data.true_T_base_ee.push_back(T_base_ee);
    data.input.T_base_ee.push_back(perturb(T_base_ee, rng, setup.robot_rotation_sigma_deg * kDeg,
                                           setup.robot_translation_sigma_mm / 1000.0));
    data.input.views.push_back(std::move(view));
  }
  if (static_cast<int>(data.input.views.size()) < setup.poses)
    throw CalibrationError("synthetic setup: could not place " + std::to_string(setup.poses) +
                           " views");
  return data;
}

}  // namespace lintel::calibration
