#include "graph/report.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>

namespace lintel::graph {

std::string format_profile(const std::vector<NodeStats>& stats) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%-24s %-26s %8s %10s %10s %10s %10s\n", "node", "type", "count",
                "mean ms", "p50 ms", "p95 ms", "max ms");
  out += line;
  for (const auto& s : stats) {
    std::snprintf(line, sizeof line, "%-24s %-26s %8zu %10.3f %10.3f %10.3f %10.3f\n", s.id.c_str(),
                  s.type.c_str(), s.count, s.mean_ms, s.p50_ms, s.p95_ms, s.max_ms);
    out += line;
  }
  return out;
}

std::string profile_json(const std::vector<NodeStats>& stats, const RunReport& report) {
  nlohmann::json nodes = nlohmann::json::array();
  for (const auto& s : stats)
    nodes.push_back({{"id", s.id},
                     {"type", s.type},
                     {"count", s.count},
                     {"mean_ms", s.mean_ms},
                     {"p50_ms", s.p50_ms},
                     {"p95_ms", s.p95_ms},
                     {"max_ms", s.max_ms}});
  nlohmann::json root = {{"frames", report.frames},
                         {"failed_frames", report.failed_frames},
                         {"wall_s", report.wall_s},
                         {"peak_in_flight", report.peak_in_flight},
                         {"nodes", nodes}};
  return root.dump(2) + "\n";
}

namespace {
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}
}  // namespace

std::string to_dot(const Plan& plan) {
  std::string out = "digraph " + quoted(plan.name.empty() ? "pipeline" : plan.name) + " {\n";
  out += "  rankdir=LR;\n  node [shape=record, fontname=\"Helvetica\", fontsize=10];\n";
  out += "  edge [fontname=\"Helvetica\", fontsize=9];\n";
  for (const auto& node : plan.nodes) {
    const char* style = node.spec->is_source()       ? ", style=filled, fillcolor=\"#dde8f5\""
                        : node.spec->outputs.empty() ? ", style=filled, fillcolor=\"#e6f2dd\""
                                                     : "";
    out += "  " + quoted(node.id) +
           " [label=" + quoted("{" + node.id + "|" + node.spec->type + "}") + style + "];\n";
  }
  for (const auto& node : plan.nodes) {
    for (std::size_t p = 0; p < node.inputs.size(); ++p) {
      if (!node.inputs[p]) continue;
      const PlanNode& producer = plan.nodes[node.inputs[p]->node];
      const std::size_t port = node.inputs[p]->port;
      const PortType* type = producer.output_types[port];
      const std::string label = producer.spec->outputs[port].name + " -> " +
                                node.spec->inputs[p].name + " : " +
                                std::string(type ? type->name : "?");
      out += "  " + quoted(producer.id) + " -> " + quoted(node.id) + " [label=" + quoted(label) +
             "];\n";
    }
  }
  return out + "}\n";
}

}  // namespace lintel::graph
