// Hand-eye calibration speed (issue 7 target: 20 views in <= 1 s): the full calibrate()
// (checks, PnP per view, all five OpenCV starts, Ceres refinement in three passes,
// covariance) on synthetic eye-in-hand views of the simulator's 5 x 7 board (140 corners per
// view at most), and the stages alone.
#include <benchmark/benchmark.h>

#include "calibration/handeye.hpp"
#include "calibration/synthetic.hpp"

namespace lc = lintel::calibration;

namespace {

lc::SyntheticData data(int poses) {
  lc::SyntheticSetup setup = lc::default_synthetic_setup();
  setup.poses = poses;
  setup.pixel_sigma = 0.3;
  setup.robot_rotation_sigma_deg = 0.05;
  setup.robot_translation_sigma_mm = 0.5;
  return lc::make_synthetic(setup);
}

void BM_Calibrate(benchmark::State& state) {
  const lc::SyntheticData d = data(static_cast<int>(state.range(0)));
  std::size_t corners = 0;
  for (const auto& view : d.input.views) corners += view.pixels.size();
  for (auto _ : state) benchmark::DoNotOptimize(lc::calibrate(d.input, lc::SolverOptions{}));
  state.counters["corners"] = static_cast<double>(corners);
}
BENCHMARK(BM_Calibrate)->Arg(10)->Arg(20)->Arg(40)->Unit(benchmark::kMillisecond);

void BM_CalibrateNoCovariance(benchmark::State& state) {
  const lc::SyntheticData d = data(static_cast<int>(state.range(0)));
  lc::SolverOptions options;
  options.compute_covariance = false;
  for (auto _ : state) benchmark::DoNotOptimize(lc::calibrate(d.input, options));
}
BENCHMARK(BM_CalibrateNoCovariance)->Arg(20)->Unit(benchmark::kMillisecond);

void BM_OpenCvHandEyePark(benchmark::State& state) {
  const lc::SyntheticData d = data(static_cast<int>(state.range(0)));
  const auto board = lc::board_poses_in_camera(d.input);
  for (auto _ : state)
    benchmark::DoNotOptimize(lc::opencv_hand_eye(d.input.T_base_ee, board, lc::Mode::kEyeInHand,
                                                 lc::HandEyeMethod::kPark));
}
BENCHMARK(BM_OpenCvHandEyePark)->Arg(20)->Unit(benchmark::kMillisecond);

void BM_BoardPosesPnP(benchmark::State& state) {
  const lc::SyntheticData d = data(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(lc::board_poses_in_camera(d.input));
}
BENCHMARK(BM_BoardPosesPnP)->Arg(20)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
