// Soak test: a real pipeline over many frames with bounded memory (docs/robustness.md).
//
// Simulates a small depth-camera dataset once (the wheelchair ajar-door scenario with an
// 80x60 depth image, 15 frames), then runs bench/pipelines/soak_wheelchair.yaml (transform ->
// doorway.detect -> io.jsonl_sink) over it, played again and again by io.dataset_source's
// `repeat`, for --frames frames (default 100,000). At checkpoints (1k, 10k, 100k frames, and
// every decade in between) it prints the peak RSS (getrusage ru_maxrss) and the current RSS
// (/proc/self/statm). Memory is bounded when the peak stops growing once the first frames are
// through: the program fails (exit 1) when the peak RSS grows by more than --max-growth-mib
// (default 32 MiB) between the first checkpoint after 10% of the frames and the end.
//   ./build/bench_soak --frames 100000
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "graph/executor.hpp"
#include "graph/registry.hpp"
#include "graph/validator.hpp"
#include "nodes/register_all.hpp"
#include "sim/simulate.hpp"

namespace fs = std::filesystem;
using namespace lintel;

namespace {

double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux: KiB
}

double current_rss_mib() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / 1048576.0;
}

struct Checkpoint {
  std::size_t frames;
  double seconds, peak_mib, current_mib;
};

std::string scenario_text() {
  std::ifstream in(std::string(LINTEL_SOURCE_DIR) + "/sim/scenarios/wheelchair_ajar_door.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // A small depth image keeps a frame cheap; the pipeline and its nodes stay the real ones.
  const std::string mount = "    mount: {xyz: [0.3, 0.0, 0.9], rpy_deg: [-95, 0, -90]}\n";
  const auto at = text.find(mount);
  if (at == std::string::npos) throw std::runtime_error("scenario changed: no depth mount line");
  text.insert(at + mount.size(),
              "    intrinsics: {width: 80, height: 60, fx: 65.6, fy: 65.6, cx: 39.5, cy: 29.5}\n");
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t frames = 100000;
  double max_growth_mib = 32;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--frames") frames = std::stoul(argv[i + 1]);
    if (key == "--max-growth-mib") max_growth_mib = std::stod(argv[i + 1]);
  }
  const fs::path work = fs::temp_directory_path() / ("lintel-soak-" + std::to_string(getpid()));
  fs::create_directories(work);
  const fs::path scenario = work / "scenario.yaml";
  std::ofstream(scenario) << scenario_text();
  const int sim_frames = 15;
  sim::SimOptions sim_options;
  sim_options.frames = sim_frames;
  const int simulated =
      sim::simulate(scenario.string(), (work / "dataset").string(), sim_options).frames;
  // Whole passes over the dataset: the frame count is rounded up to a multiple of it.
  const std::size_t repeat =
      (frames + static_cast<std::size_t>(simulated) - 1) / static_cast<std::size_t>(simulated);
  frames = repeat * static_cast<std::size_t>(simulated);

  graph::Registry registry;
  register_all(registry);
  graph::LoadOptions load;
  load.vars["dataset"] = (work / "dataset").string();
  load.vars["repeat"] = std::to_string(repeat);
  load.outputs_sink_type = "io.jsonl_sink";
  load.outputs_params.push_back({"path", YAML::Node((work / "results.jsonl").string()), {}, {}});
  graph::Diagnostics diagnostics;
  const auto doc = graph::load_pipeline(
      std::string(LINTEL_SOURCE_DIR) + "/bench/pipelines/soak_wheelchair.yaml", load, diagnostics);
  auto plan = diagnostics.has_errors() ? std::nullopt : graph::validate(doc, registry, diagnostics);
  if (!plan) {
    std::fprintf(stderr, "%s", diagnostics.format().c_str());
    return 2;
  }

  std::vector<std::size_t> marks;
  for (std::size_t m = 1000; m < frames; m *= 10) marks.push_back(m);
  for (std::size_t m = 2; m <= 9; ++m)
    if (m * frames / 10 > marks.back()) marks.push_back(m * frames / 10);
  std::sort(marks.begin(), marks.end());
  marks.push_back(frames);
  std::vector<Checkpoint> checkpoints;
  std::size_t next_mark = 0;
  graph::RunOptions options;
  options.progress_interval_s = 0;  // every frame: the callback is a comparison
  options.on_progress = [&](const graph::Progress& p) {
    while (next_mark < marks.size() && p.done >= marks[next_mark]) {
      checkpoints.push_back({marks[next_mark], p.elapsed_s, peak_rss_mib(), current_rss_mib()});
      ++next_mark;
    }
  };
  const double rss_before = peak_rss_mib();
  graph::Executor executor(*plan, options);
  const auto report = executor.run();
  std::size_t lines = 0;
  {
    std::ifstream results(work / "results.jsonl");
    std::string line;
    while (std::getline(results, line)) ++lines;
  }
  fs::remove_all(work);

  std::printf("soak: %zu frames (%d simulated, %s), %zu failed, %.1f s, %.0f frames/s\n",
              report.frames, simulated, "80x60 depth", report.failed_frames, report.wall_s,
              static_cast<double>(report.frames) / report.wall_s);
  std::printf("peak RSS before the run: %.1f MiB\n", rss_before);
  std::printf("%10s %10s %14s %14s\n", "frames", "seconds", "peak RSS MiB", "current MiB");
  for (const auto& c : checkpoints)
    std::printf("%10zu %10.1f %14.1f %14.1f\n", c.frames, c.seconds, c.peak_mib, c.current_mib);
  if (!report.ok() || report.frames != frames || lines != report.frames) {
    std::fprintf(stderr, "soak: run not clean (ok %d, %zu result lines for %zu frames)\n",
                 report.ok(), lines, report.frames);
    return 1;
  }
  // Growth after the first tenth: what a leak per frame would show.
  const Checkpoint* early = nullptr;
  for (const auto& c : checkpoints)
    if (!early && c.frames >= frames / 10) early = &c;
  const double growth = checkpoints.back().peak_mib - (early ? early->peak_mib : rss_before);
  std::printf("peak RSS growth from %zu to %zu frames: %.1f MiB (limit %.0f): %s\n",
              early ? early->frames : 0, checkpoints.back().frames, growth, max_growth_mib,
              growth <= max_growth_mib ? "bounded" : "GROWING");
  return growth <= max_growth_mib ? 0 : 1;
}
