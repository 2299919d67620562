// `lintel sim`: a scenario YAML in, a dataset folder out (docs/formats.md: sensor.yaml,
// frames.csv, sensor folders, groundtruth.json). docs/sim.md documents scenarios and sensors.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sim/error.hpp"

namespace lintel::sim {

struct SimOptions {
  std::optional<int> frames;  // override the scenario's frame count
  std::uint64_t seed = 1;     // all noise; same seed -> byte-identical dataset
  std::function<void(int done, int total)> on_progress;  // may be empty
};

struct SimSummary {
  int frames = 0;
  std::vector<std::string> sensors;  // dataset sensor names written (cloud, depth, ...)
  std::string scenario;              // the scenario's name
};

// Loads a scenario YAML and writes a dataset folder. Throws SimError naming file:line:column
// for a bad scenario and the folder for I/O problems. Writes into OUT.partial and renames it to
// OUT at the end, so an interrupted run never looks complete; refuses to overwrite a non-empty
// OUT unless it is a previous lintel dataset.
SimSummary simulate(const std::string& scenario_path, const std::string& out_dir,
                    const SimOptions& options);

}  // namespace lintel::sim
