#include "graph/registry.hpp"

#include <stdexcept>

namespace lintel::graph {

void Registry::add(NodeSpec spec) {
  if (spec.type.find('.') == std::string::npos)
    throw std::logic_error("node type '" + spec.type + "' must be dotted (family.name)");
  if (!spec.make_node && !spec.make_source)
    throw std::logic_error("node type '" + spec.type + "' has no factory");
  std::string name = spec.type;
  if (!specs_.emplace(name, std::move(spec)).second)
    throw std::logic_error("node type '" + name + "' registered twice");
}

const NodeSpec* Registry::find(const std::string& type) const {
  auto it = specs_.find(type);
  return it == specs_.end() ? nullptr : &it->second;
}

std::vector<std::string> Registry::type_names() const {
  std::vector<std::string> names;
  names.reserve(specs_.size());
  for (const auto& [name, spec] : specs_) names.push_back(name);
  return names;
}

}  // namespace lintel::graph
