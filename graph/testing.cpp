#include "graph/testing.hpp"

#include "graph/validator.hpp"

namespace lintel::graph {
namespace {
const NodeSpec& find_spec(const Registry& registry, const std::string& type) {
  const NodeSpec* spec = registry.find(type);
  if (spec == nullptr) throw std::logic_error("no node type '" + type + "' registered");
  return *spec;
}
std::size_t port_index(const std::vector<PortSpec>& ports, const std::string& name) {
  for (std::size_t i = 0; i < ports.size(); ++i)
    if (ports[i].name == name) return i;
  throw std::logic_error("no port '" + name + "'");
}
}  // namespace

Params resolve_params(const NodeSpec& spec, const std::string& params_yaml) {
  Diagnostics diagnostics;
  const Loc loc{"<test params>", 0, 0};
  const YAML::Node given = YAML::Load(params_yaml);
  std::map<std::string, ParamValue> values;
  for (auto it = given.begin(); it != given.end(); ++it) {
    const std::string name = it->first.Scalar();
    const ParamSpec* param = spec.find_param(name);
    if (param == nullptr) {
      diagnostics.error(loc, "unknown parameter '" + name + "'");
      continue;
    }
    if (auto value = convert_param(*param, it->second, loc, spec.type, diagnostics))
      values[name] = *value;
  }
  for (const auto& param : spec.params) {
    if (values.count(param.name)) continue;
    if (param.default_value) {
      values[param.name] = *param.default_value;
    } else {
      diagnostics.error(loc, "missing parameter '" + param.name + "'");
    }
  }
  if (diagnostics.has_errors()) throw ConfigError(diagnostics);
  return Params(std::move(values));
}

NodeHarness::NodeHarness(const Registry& registry, const std::string& type,
                         const std::string& params_yaml)
    : spec_(&find_spec(registry, type)) {
  if (!spec_->make_node) throw std::logic_error(type + " is a source; use SourceHarness");
  node_ = spec_->make_node(resolve_params(*spec_, params_yaml));
  inputs_.resize(spec_->inputs.size());
  outputs_.resize(spec_->outputs.size());
}

NodeHarness& NodeHarness::feed_packet(const std::string& port, Packet packet) {
  inputs_[port_index(spec_->inputs, port)] = std::move(packet);
  return *this;
}

void NodeHarness::run(const FrameInfo& frame) {
  std::vector<const Packet*> inputs;
  for (const auto& packet : inputs_) inputs.push_back(packet.data ? &packet : nullptr);
  outputs_.assign(spec_->outputs.size(), Packet{});
  ProcessContext ctx(*spec_, frame, inputs.data(), outputs_.data(), nullptr);
  node_->process(ctx);
  for (std::size_t i = 0; i < outputs_.size(); ++i)
    if (!outputs_[i].data) throw NodeError("did not set output '" + spec_->outputs[i].name + "'");
}

const Packet& NodeHarness::output_packet(const std::string& port) const {
  return outputs_[port_index(spec_->outputs, port)];
}

SourceHarness::SourceHarness(const Registry& registry, const std::string& type,
                             const std::string& params_yaml)
    : spec_(&find_spec(registry, type)) {
  if (!spec_->make_source) throw std::logic_error(type + " is not a source");
  source_ = spec_->make_source(resolve_params(*spec_, params_yaml));
}

bool SourceHarness::next() {
  frame_ = FrameInfo{};
  frame_.seq = seq_;
  frame_.frame = static_cast<std::int64_t>(seq_);
  outputs_.assign(spec_->outputs.size(), Packet{});
  SourceContext ctx(*spec_, frame_, outputs_.data());
  ++seq_;
  return source_->next(ctx);
}

const Packet& SourceHarness::output_packet(const std::string& port) const {
  return outputs_[port_index(spec_->outputs, port)];
}

}  // namespace lintel::graph
