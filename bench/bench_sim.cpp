// Render time per sensor frame of the default scenario (sim/scenarios/default.yaml): Kinect
// depth 640x480, a UTM-30 laser sweep (1081 beams x 61 tilt steps), RGB 640x480, and the
// ground-truth visibility of one frame. Arg = TBB threads (1 = one core).
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "sim/groundtruth.hpp"
#include "sim/scenario.hpp"

#ifndef LINTEL_SOURCE_DIR
#define LINTEL_SOURCE_DIR "."
#endif

namespace lintel::sim {
namespace {

struct Fixture {
  Scenario scenario = load_scenario(std::string(LINTEL_SOURCE_DIR) + "/sim/scenarios/default.yaml");
  Scene scene;
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  Fixture() { build_scene(scenario.scene, scene); }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_DepthFrame(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                              static_cast<std::size_t>(state.range(0)));
  Fixture& f = fixture();
  const World world(f.scene, 0);
  int frame = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(render_depth(
        world, *f.scenario.depth, f.base * f.scenario.depth->mount.T_base_sensor(), 1, frame++));
  state.counters["px/s"] = benchmark::Counter(
      640.0 * 480.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DepthFrame)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_LaserSweep(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                              static_cast<std::size_t>(state.range(0)));
  Fixture& f = fixture();
  const World world(f.scene, 0);
  LaserSpec laser;  // UTM-30 defaults: 1081 beams, -30..30 deg in 1 deg steps
  int frame = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        render_laser(world, laser, f.base * laser.mount.T_base_sensor(), 1, frame++));
}
BENCHMARK(BM_LaserSweep)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_ColorFrame(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                              static_cast<std::size_t>(state.range(0)));
  Fixture& f = fixture();
  const World world(f.scene, 0);
  const std::vector<Eigen::Isometry3d> poses{f.base * f.scenario.color->mount.T_base_sensor()};
  int frame = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(render_color(world, *f.scenario.color, poses, 1, frame++, 3));
}
BENCHMARK(BM_ColorFrame)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_Visibility(benchmark::State& state) {
  Fixture& f = fixture();
  const World world(f.scene, 0);
  const Eigen::Isometry3d T = f.base * f.scenario.depth->mount.T_base_sensor();
  const FieldOfView fov = [](const Eigen::Vector3d& p) { return p.z() > 0.5; };
  for (auto _ : state)
    for (const DoorTruth& d : f.scene.doors)
      benchmark::DoNotOptimize(visible_fraction(world, d.corners, {d.object}, T, fov));
}
BENCHMARK(BM_Visibility)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace lintel::sim

BENCHMARK_MAIN();
