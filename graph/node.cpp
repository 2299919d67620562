#include "graph/node.hpp"

#include <cmath>
#include <sstream>

LINTEL_DEFINE_PORT_TYPE(lintel::graph::Int64Value, "Int64", nullptr)

namespace lintel::graph {

std::string_view to_string(ParamType type) {
  switch (type) {
    case ParamType::Bool:
      return "bool";
    case ParamType::Int:
      return "int";
    case ParamType::Double:
      return "double";
    case ParamType::String:
      return "string";
    case ParamType::Enum:
      return "enum";
    case ParamType::DoubleList:
      return "list";
  }
  return "?";
}

namespace {
std::string format_double(double v) {
  if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 1e15) {
    std::ostringstream out;
    out << static_cast<long long>(v);
    return out.str();
  }
  std::ostringstream out;
  out.precision(10);
  out << v;
  return out.str();
}
}  // namespace

std::string format_value(const ParamValue& value) {
  struct Visitor {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const { return format_double(d); }
    std::string operator()(const std::string& s) const { return s.empty() ? "\"\"" : s; }
    std::string operator()(const std::vector<double>& list) const {
      std::string out = "[";
      for (std::size_t i = 0; i < list.size(); ++i) {
        if (i) out += ", ";
        out += format_double(list[i]);
      }
      return out + "]";
    }
  };
  return std::visit(Visitor{}, value);
}

const ParamValue& Params::at(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end())
    throw std::logic_error("node asked for undeclared parameter '" + name + "'");
  return it->second;
}

const PortSpec* NodeSpec::find_input(std::string_view name) const {
  for (const auto& port : inputs)
    if (port.name == name) return &port;
  return nullptr;
}
const PortSpec* NodeSpec::find_output(std::string_view name) const {
  for (const auto& port : outputs)
    if (port.name == name) return &port;
  return nullptr;
}
const ParamSpec* NodeSpec::find_param(std::string_view name) const {
  for (const auto& param : params)
    if (param.name == name) return &param;
  return nullptr;
}

SpecBuilder::SpecBuilder(std::string type, std::string doc) {
  spec_.type = std::move(type);
  spec_.doc = std::move(doc);
}

SpecBuilder& SpecBuilder::param_bool(std::string name, bool def, std::string doc) {
  spec_.params.push_back(
      {std::move(name), ParamType::Bool, ParamValue{def}, "", {}, {}, {}, 0, std::move(doc)});
  return *this;
}

SpecBuilder& SpecBuilder::param_int(std::string name, std::optional<std::int64_t> def,
                                    std::string unit, std::optional<double> min,
                                    std::optional<double> max, std::string doc) {
  std::optional<ParamValue> value;
  if (def) value = ParamValue{*def};
  spec_.params.push_back(
      {std::move(name), ParamType::Int, value, std::move(unit), min, max, {}, 0, std::move(doc)});
  return *this;
}

SpecBuilder& SpecBuilder::param_double(std::string name, std::optional<double> def,
                                       std::string unit, std::optional<double> min,
                                       std::optional<double> max, std::string doc) {
  std::optional<ParamValue> value;
  if (def) value = ParamValue{*def};
  spec_.params.push_back({std::move(name),
                          ParamType::Double,
                          value,
                          std::move(unit),
                          min,
                          max,
                          {},
                          0,
                          std::move(doc)});
  return *this;
}

SpecBuilder& SpecBuilder::param_string(std::string name, std::optional<std::string> def,
                                       std::string doc) {
  std::optional<ParamValue> value;
  if (def) value = ParamValue{*def};
  spec_.params.push_back(
      {std::move(name), ParamType::String, value, "", {}, {}, {}, 0, std::move(doc)});
  return *this;
}

SpecBuilder& SpecBuilder::param_enum(std::string name, std::string def,
                                     std::vector<std::string> choices, std::string doc) {
  spec_.params.push_back({std::move(name),
                          ParamType::Enum,
                          ParamValue{std::move(def)},
                          "",
                          {},
                          {},
                          std::move(choices),
                          0,
                          std::move(doc)});
  return *this;
}

SpecBuilder& SpecBuilder::param_list(std::string name, std::optional<std::vector<double>> def,
                                     std::size_t size, std::string unit, std::string doc,
                                     std::optional<double> min, std::optional<double> max) {
  std::optional<ParamValue> value;
  if (def) value = ParamValue{std::move(*def)};
  spec_.params.push_back({std::move(name),
                          ParamType::DoubleList,
                          value,
                          std::move(unit),
                          min,
                          max,
                          {},
                          size,
                          std::move(doc)});
  return *this;
}

std::size_t ProcessContext::input_index(std::string_view name) const {
  for (std::size_t i = 0; i < spec_.inputs.size(); ++i)
    if (spec_.inputs[i].name == name) return i;
  throw std::logic_error("node " + spec_.type + " has no input port '" + std::string(name) + "'");
}

namespace {
void store_output(const NodeSpec& spec, Packet* outputs, std::string_view name, Packet packet) {
  for (std::size_t i = 0; i < spec.outputs.size(); ++i) {
    if (spec.outputs[i].name != name) continue;
    if (!packet.data) throw NodeError("output '" + std::string(name) + "' set to null");
    outputs[i] = std::move(packet);
    return;
  }
  throw std::logic_error("node " + spec.type + " has no output port '" + std::string(name) + "'");
}
}  // namespace

void ProcessContext::set_packet(std::string_view name, Packet packet) {
  store_output(spec_, outputs_, name, std::move(packet));
}

void SourceContext::set_packet(std::string_view name, Packet packet) {
  store_output(spec_, outputs_, name, std::move(packet));
}

}  // namespace lintel::graph
