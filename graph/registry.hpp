// Maps node type names to specs. Registration is explicit: each family exposes
// `register_<family>(Registry&)`, called from one place (nodes/register_all.cpp), so the
// linker can never drop a node.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "graph/node.hpp"

namespace lintel::graph {

class Registry {
 public:
  // Throws std::logic_error on a duplicate type name (a programming error).
  void add(NodeSpec spec);
  const NodeSpec* find(const std::string& type) const;
  std::vector<std::string> type_names() const;
  const std::map<std::string, NodeSpec>& specs() const { return specs_; }

 private:
  std::map<std::string, NodeSpec> specs_;
};

// Probe nodes for testing the framework itself (graph/probe_nodes.cpp).
void register_probe(Registry& registry);

}  // namespace lintel::graph
