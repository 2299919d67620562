// Human- and machine-readable views of a plan and a run: the profile table, its JSON,
// and Graphviz dot with port types on the edges.
#pragma once

#include <string>
#include <vector>

#include "graph/executor.hpp"

namespace lintel::graph {

// Fixed-width table: node, type, count, mean, p50, p95, max (ms).
std::string format_profile(const std::vector<NodeStats>& stats);
std::string profile_json(const std::vector<NodeStats>& stats, const RunReport& report);

// digraph with one box per node (id and type) and one edge per connected input,
// labelled "output -> input : Type".
std::string to_dot(const Plan& plan);

}  // namespace lintel::graph
