// Checks a loaded pipeline against the registry and resolves it into a Plan: node specs,
// typed parameter values, producer of every input, concrete output types, and a
// topological order. Every problem is reported (with file:line:column), not just the first.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "graph/pipeline.hpp"
#include "graph/registry.hpp"

namespace lintel::graph {

struct PortRef {
  std::size_t node = 0;  // index into Plan::nodes
  std::size_t port = 0;  // output port index of that node
};

struct PlanNode {
  std::string id;
  const NodeSpec* spec = nullptr;
  Params params;
  std::vector<std::optional<PortRef>> inputs;  // per spec input; nullopt = unconnected optional
  std::vector<const PortType*> output_types;   // concrete type of every output port
  Loc loc;
};

struct Plan {
  std::string file;
  std::string name;
  std::int64_t max_in_flight = 8;
  OnError on_error = OnError::Skip;
  double node_timeout_s = 0;    // see PipelineDoc
  std::vector<PlanNode> nodes;  // topological order; nodes[0] is the source
};

std::optional<Plan> validate(const PipelineDoc& doc, const Registry& registry,
                             Diagnostics& diagnostics);

// Converts one YAML value to a parameter value, reporting type and range errors.
std::optional<ParamValue> convert_param(const ParamSpec& spec, const YAML::Node& value,
                                        const Loc& loc, const std::string& node_id,
                                        Diagnostics& diagnostics);

}  // namespace lintel::graph
