// Test access to what the probe nodes observed (graph/probe_nodes.cpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace lintel::graph {

struct CollectedRun {
  std::vector<std::uint64_t> seqs;  // frames seen, in call order
  std::vector<std::int64_t> values;
  std::vector<std::uint64_t> failed_seqs;
  bool finished = false;
  bool complete = false;
};

// What the probe.collect node with this `name` recorded during its last run.
CollectedRun collected(const std::string& name);

// Live probe.payload objects right now, and the most ever alive at once.
std::int64_t live_payloads();
std::int64_t peak_payloads();
void reset_peak_payloads();

}  // namespace lintel::graph
