// Writes a dataset from a scenario without the lintel CLI (for development and CI scripts).
// Usage: lintel_sim_run SCENARIO.yaml OUT_FOLDER [SEED] [FRAMES]
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "sim/simulate.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s SCENARIO.yaml OUT_FOLDER [SEED] [FRAMES]\n", argv[0]);
    return 2;
  }
  lintel::sim::SimOptions options;
  if (argc > 3) options.seed = std::strtoull(argv[3], nullptr, 10);
  if (argc > 4) options.frames = std::atoi(argv[4]);
  try {
    const auto summary = lintel::sim::simulate(argv[1], argv[2], options);
    std::printf("%s: %d frames, %zu sensors -> %s\n", summary.scenario.c_str(), summary.frames,
                summary.sensors.size(), argv[2]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
