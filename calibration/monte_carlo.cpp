// Monte-Carlo evaluation (see monte_carlo.hpp).
#include "calibration/monte_carlo.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "calibration/handeye.hpp"
#include "calibration/synthetic.hpp"

namespace lintel::calibration {

std::vector<MonteCarloRow> run_monte_carlo(const MonteCarloOptions& options) {
  struct Noise {
    double pixel, rotation_deg, translation_mm;
  };
  const std::array<Noise, 4> noises = {Noise{0.3, 0.05, 0.5}, Noise{0.3, 0.1, 1.0},
                                       Noise{1.0, 0.05, 0.5}, Noise{1.0, 0.1, 1.0}};
  std::vector<MonteCarloRow> rows;
  int row_index = 0;
  for (int poses : {10, 20, 40}) {
    for (const Noise& noise : noises) {
      MonteCarloRow row;
      row.poses = poses;
      row.pixel_sigma = noise.pixel;
      row.robot_rotation_deg = noise.rotation_deg;
      row.robot_translation_mm = noise.translation_mm;
      double r2 = 0, t2 = 0, sr2 = 0, st2 = 0;
      std::array<double, 5> cr2{}, ct2{};
      for (int trial = 0; trial < options.trials; ++trial) {
        SyntheticSetup setup = default_synthetic_setup(Mode::kEyeInHand);
        setup.poses = poses;
        setup.pixel_sigma = noise.pixel;
        setup.robot_rotation_sigma_deg = noise.rotation_deg;
        setup.robot_translation_sigma_mm = noise.translation_mm;
        setup.seed = options.seed * 1000003ULL + static_cast<std::uint64_t>(row_index) * 10007ULL +
                     static_cast<std::uint64_t>(trial);
        const SyntheticData data = make_synthetic(setup);
        // The robot's repeatability is known to the user (datasheet); the pixel noise is
        // estimated from the residuals.
        SolverOptions solver;
        solver.robot_rotation_sigma_deg = noise.rotation_deg;
        solver.robot_translation_sigma_mm = noise.translation_mm;
        const CalibrationResult result = calibrate(data.input, solver);
        const double r = rotation_error_deg(result.transform, setup.hand_eye);
        const double t = translation_error_mm(result.transform, setup.hand_eye);
        r2 += r * r;
        t2 += t * t;
        sr2 += result.sigma_rotation_deg * result.sigma_rotation_deg;
        st2 += result.sigma_translation_mm * result.sigma_translation_mm;
        const std::vector<Eigen::Isometry3d> board = board_poses_in_camera(data.input);
        for (std::size_t m = 0; m < kAllMethods.size(); ++m) {
          const Eigen::Isometry3d X =
              opencv_hand_eye(data.input.T_base_ee, board, Mode::kEyeInHand, kAllMethods[m]);
          const double cr = rotation_error_deg(X, setup.hand_eye),
                       ct = translation_error_mm(X, setup.hand_eye);
          cr2[m] += cr * cr;
          ct2[m] += ct * ct;
        }
      }
      const double n = options.trials;
      row.trials = options.trials;
      row.ours_rotation_deg = std::sqrt(r2 / n);
      row.ours_translation_mm = std::sqrt(t2 / n);
      row.sigma_rotation_deg = std::sqrt(sr2 / n);
      row.sigma_translation_mm = std::sqrt(st2 / n);
      for (std::size_t m = 0; m < 5; ++m) {
        row.opencv_rotation_deg[m] = std::sqrt(cr2[m] / n);
        row.opencv_translation_mm[m] = std::sqrt(ct2[m] / n);
      }
      rows.push_back(row);
      ++row_index;
      if (options.progress) {
        std::ostringstream msg;
        msg.precision(3);
        msg << "monte carlo: " << poses << " poses, " << noise.pixel << " px, "
            << noise.rotation_deg << " deg / " << noise.translation_mm << " mm: ours "
            << row.ours_translation_mm << " mm, best OpenCV "
            << *std::min_element(row.opencv_translation_mm.begin(), row.opencv_translation_mm.end())
            << " mm";
        options.progress(msg.str());
      }
    }
  }
  return rows;
}

namespace {

std::string fixed(double value, int digits) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(digits);
  out << value;
  return out.str();
}

std::string setting(const MonteCarloRow& row) {
  return std::to_string(row.poses) + " | " + fixed(row.pixel_sigma, 1) + " | " +
         fixed(row.robot_rotation_deg, 2) + "° / " + fixed(row.robot_translation_mm, 1) + " mm";
}

}  // namespace

std::string monte_carlo_markdown(const std::vector<MonteCarloRow>& rows,
                                 const MonteCarloOptions& options) {
  std::ostringstream out;
  const int trials = rows.empty() ? 0 : rows.front().trials;
  out << "Command: `./build/lintel calibrate --monte-carlo --trials " << options.trials
      << " --seed " << options.seed << "`\n\n"
      << "Synthetic eye-in-hand data, " << trials
      << " trials per row: the simulator's 5 × 7 tag36h11 board "
      << "(40 mm tags) and 800 × 600 camera (fx 600, with distortion), camera 0.35-0.50 m from the "
         "board centre "
      << "at elevations 35-82°, azimuths over 165°, rolls ±35°. Corners are projected through the "
         "pinhole + "
      << "distortion model directly (no rendering) and get Gaussian noise of the given σ per "
         "coordinate; robot "
      << "poses get per-axis Gaussian rotation / translation noise in the end-effector frame. Our "
         "solver is told "
      << "the robot σ and estimates the pixel σ. Errors are the RMS over trials of the rotation "
         "angle and "
      << "translation distance between the estimated and true T_ee_camera; OpenCV methods get the "
         "same "
      << "per-view board poses (solvePnP IPPE + iterative refinement).\n\n";
  out << "### Translation error (mm)\n\n"
      << "| Poses | Pixel σ (px) | Robot σ | **lintel** | Tsai | Park | Horaud | Andreff | "
         "Daniilidis | Best OpenCV / lintel | ≥ 1.3× |\n"
      << "|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---|\n";
  int met = 0;
  for (const MonteCarloRow& row : rows) {
    const double best =
        *std::min_element(row.opencv_translation_mm.begin(), row.opencv_translation_mm.end());
    const double gain = best / row.ours_translation_mm;
    met += gain >= 1.3;
    out << "| " << setting(row) << " | **" << fixed(row.ours_translation_mm, 3) << "**";
    for (double value : row.opencv_translation_mm) out << " | " << fixed(value, 3);
    out << " | " << fixed(gain, 2) << "× | " << (gain >= 1.3 ? "yes" : "**no**") << " |\n";
  }
  out << "\n"
      << met << " of " << rows.size()
      << " rows meet the target (≥ 1.3× lower translation error than "
      << "the best OpenCV method).\n\n";
  out << "### Rotation error (deg)\n\n"
      << "| Poses | Pixel σ (px) | Robot σ | **lintel** | Tsai | Park | Horaud | Andreff | "
         "Daniilidis |\n"
      << "|---:|---:|---|---:|---:|---:|---:|---:|---:|\n";
  for (const MonteCarloRow& row : rows) {
    out << "| " << setting(row) << " | **" << fixed(row.ours_rotation_deg, 4) << "**";
    for (double value : row.opencv_rotation_deg) out << " | " << fixed(value, 4);
    out << " |\n";
  }
  out << "\n### Reported 1-σ against the observed error\n\n"
      << "1-σ is the square root of the trace of the rotation / translation block of the Ceres "
         "covariance "
      << "(the predicted RMS error magnitude), RMS over trials; the ratio is reported / observed "
         "(target: "
      << "within a factor 1.5, i.e. 0.67-1.5).\n\n"
      << "| Poses | Pixel σ (px) | Robot σ | 1-σ rot (deg) | observed (deg) | ratio | 1-σ trans "
         "(mm) | observed (mm) | ratio | within 1.5× |\n"
      << "|---:|---:|---|---:|---:|---:|---:|---:|---:|---|\n";
  int consistent = 0;
  for (const MonteCarloRow& row : rows) {
    const double rr = row.sigma_rotation_deg / row.ours_rotation_deg;
    const double rt = row.sigma_translation_mm / row.ours_translation_mm;
    const bool ok = rr <= 1.5 && rr >= 1 / 1.5 && rt <= 1.5 && rt >= 1 / 1.5;
    consistent += ok;
    out << "| " << setting(row) << " | " << fixed(row.sigma_rotation_deg, 4) << " | "
        << fixed(row.ours_rotation_deg, 4) << " | " << fixed(rr, 2) << " | "
        << fixed(row.sigma_translation_mm, 3) << " | " << fixed(row.ours_translation_mm, 3) << " | "
        << fixed(rt, 2) << " | " << (ok ? "yes" : "**no**") << " |\n";
  }
  out << "\n"
      << consistent << " of " << rows.size()
      << " rows have both 1-σ within a factor 1.5 of the observed error.\n";
  return out.str();
}

}  // namespace lintel::calibration
