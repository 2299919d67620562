#include "graph/validator.hpp"

#include <cmath>
#include <functional>
#include <map>
#include <set>

namespace lintel::graph {
namespace {

std::optional<double> parse_number(const std::string& text) {
  if (text.empty()) return std::nullopt;
  const char* begin = text.c_str();
  char* end = nullptr;
  const double value = std::strtod(begin, &end);
  if (end != begin + text.size()) return std::nullopt;
  return value;
}

std::optional<std::int64_t> parse_integer(const std::string& text) {
  if (text.empty()) return std::nullopt;
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const long long value = std::strtoll(begin, &end, 10);
  if (end != begin + text.size() || errno == ERANGE) return std::nullopt;
  return value;
}

std::string range_text(const ParamSpec& spec) {
  std::string text = "[";
  text += spec.min ? format_value(*spec.min) : "-inf";
  text += ", ";
  text += spec.max ? format_value(*spec.max) : "inf";
  text += "]";
  if (!spec.unit.empty()) text += " " + spec.unit;
  return text;
}

bool in_range(const ParamSpec& spec, double value) {
  return (!spec.min || value >= *spec.min) && (!spec.max || value <= *spec.max);
}

std::string shown(const YAML::Node& value) {
  if (value.IsScalar()) return "'" + value.Scalar() + "'";
  if (value.IsSequence()) return "a list";
  if (value.IsMap()) return "a mapping";
  return "nothing";
}

}  // namespace

std::optional<ParamValue> convert_param(const ParamSpec& spec, const YAML::Node& value,
                                        const Loc& loc, const std::string& node_id,
                                        Diagnostics& diagnostics) {
  const std::string where = "parameter '" + spec.name + "' of node '" + node_id + "'";
  auto wrong_type = [&](const std::string& expected) {
    diagnostics.error(loc, where + " expects " + expected + ", got " + shown(value));
    return std::nullopt;
  };
  const std::string text = value.IsScalar() ? value.Scalar() : "";
  switch (spec.type) {
    case ParamType::Bool: {
      if (text == "true" || text == "false") return ParamValue{text == "true"};
      return wrong_type("true or false");
    }
    case ParamType::Int: {
      const auto number = value.IsScalar() ? parse_integer(text) : std::nullopt;
      if (!number) return wrong_type("an integer");
      if (!in_range(spec, static_cast<double>(*number))) {
        diagnostics.error(loc, where + " = " + text + " is out of range " + range_text(spec));
        return std::nullopt;
      }
      return ParamValue{*number};
    }
    case ParamType::Double: {
      const auto number = value.IsScalar() ? parse_number(text) : std::nullopt;
      if (!number) return wrong_type("a number");
      if (!std::isfinite(*number)) {
        diagnostics.error(loc, where + " must be finite, got " + text);
        return std::nullopt;
      }
      if (!in_range(spec, *number)) {
        diagnostics.error(loc, where + " = " + text + " is out of range " + range_text(spec));
        return std::nullopt;
      }
      return ParamValue{*number};
    }
    case ParamType::String: {
      if (!value.IsScalar()) return wrong_type("a string");
      return ParamValue{text};
    }
    case ParamType::Enum: {
      if (!value.IsScalar()) return wrong_type("one of its choices");
      if (std::find(spec.choices.begin(), spec.choices.end(), text) == spec.choices.end()) {
        std::string choices;
        for (const auto& c : spec.choices) choices += (choices.empty() ? "" : ", ") + c;
        diagnostics.error(loc, where + " = '" + text + "' is not one of: " + choices +
                                   did_you_mean(text, spec.choices));
        return std::nullopt;
      }
      return ParamValue{text};
    }
    case ParamType::DoubleList: {
      if (!value.IsSequence()) return wrong_type("a list of numbers");
      std::vector<double> list;
      for (const auto& item : value) {
        const auto number = item.IsScalar() ? parse_number(item.Scalar()) : std::nullopt;
        if (!number || !std::isfinite(*number)) return wrong_type("a list of finite numbers");
        if (!in_range(spec, *number)) {
          diagnostics.error(
              loc, where + " element " + item.Scalar() + " is out of range " + range_text(spec));
          return std::nullopt;
        }
        list.push_back(*number);
      }
      if (spec.list_size != 0 && list.size() != spec.list_size && !list.empty()) {
        diagnostics.error(loc, where + " expects " + std::to_string(spec.list_size) +
                                   " numbers, got " + std::to_string(list.size()));
        return std::nullopt;
      }
      return ParamValue{std::move(list)};
    }
  }
  return std::nullopt;
}

namespace {

struct Checked {
  const NodeDecl* decl = nullptr;
  const NodeSpec* spec = nullptr;
  std::map<std::string, ParamValue> params;
  std::vector<const InputDecl*> inputs;  // per spec input
  std::vector<const PortType*> output_types;
  bool params_ok = true;
};

class Validator {
 public:
  Validator(const PipelineDoc& doc, const Registry& registry, Diagnostics& diagnostics)
      : doc_(doc), registry_(registry), diagnostics_(diagnostics) {}

  std::optional<Plan> run() {
    check_nodes();
    const std::vector<std::size_t> order = topological_order();
    resolve_types(order);
    warn_unused_outputs();
    if (diagnostics_.has_errors()) return std::nullopt;
    return make_plan(order);
  }

 private:
  void check_nodes() {
    std::map<std::string, const NodeDecl*> first_seen;
    for (const auto& decl : doc_.nodes) {
      auto [it, inserted] = first_seen.emplace(decl.id, &decl);
      if (!inserted && !decl.id.empty())
        diagnostics_.error(decl.loc, "duplicate node id '" + decl.id + "' (first defined at " +
                                         to_string(it->second->loc) + ")");
    }
    for (const auto& decl : doc_.nodes) {
      Checked checked;
      checked.decl = &decl;
      checked.spec = decl.type.empty() ? nullptr : registry_.find(decl.type);
      if (checked.spec == nullptr && !decl.type.empty()) {
        diagnostics_.error(decl.type_loc, "unknown node type '" + decl.type + "'" +
                                              did_you_mean(decl.type, registry_.type_names()));
      }
      if (checked.spec != nullptr) {
        if (decl.is_source && !checked.spec->is_source())
          diagnostics_.error(decl.type_loc, "'" + decl.type + "' is not a source node type");
        if (!decl.is_source && checked.spec->is_source())
          diagnostics_.error(decl.type_loc,
                             "'" + decl.type + "' is a source; declare it under 'source:'");
        check_params(checked);
      }
      index_.emplace(decl.id, nodes_.size());
      nodes_.push_back(std::move(checked));
    }
    for (auto& checked : nodes_)
      if (checked.spec != nullptr) check_inputs(checked);
  }

  void check_params(Checked& checked) {
    const NodeDecl& decl = *checked.decl;
    const NodeSpec& spec = *checked.spec;
    std::vector<std::string> names;
    for (const auto& p : spec.params) names.push_back(p.name);
    for (const auto& given : decl.params) {
      const ParamSpec* param = spec.find_param(given.name);
      if (param == nullptr) {
        diagnostics_.error(given.key_loc, "unknown parameter '" + given.name + "' for node '" +
                                              decl.id + "' (" + spec.type + ")" +
                                              did_you_mean(given.name, names));
        checked.params_ok = false;
        continue;
      }
      if (auto value = convert_param(*param, given.value, given.loc, decl.id, diagnostics_)) {
        checked.params[param->name] = std::move(*value);
      } else {
        checked.params_ok = false;
      }
    }
    for (const auto& param : spec.params) {
      if (checked.params.count(param.name)) continue;
      if (param.default_value) {
        checked.params[param.name] = *param.default_value;
      } else if (checked.params_ok) {
        diagnostics_.error(decl.loc, "node '" + decl.id + "' (" + spec.type +
                                         ") needs parameter '" + param.name + "': " + param.doc);
        checked.params_ok = false;
      }
    }
  }

  void check_inputs(Checked& checked) {
    const NodeDecl& decl = *checked.decl;
    const NodeSpec& spec = *checked.spec;
    checked.inputs.assign(spec.inputs.size(), nullptr);
    std::vector<std::string> ports;
    for (const auto& p : spec.inputs) ports.push_back(p.name);
    for (const auto& input : decl.inputs) {
      const auto it = std::find(ports.begin(), ports.end(), input.port);
      if (it == ports.end()) {
        diagnostics_.error(input.loc, "node '" + decl.id + "' (" + spec.type + ") has no input '" +
                                          input.port + "'" + did_you_mean(input.port, ports));
        continue;
      }
      const std::size_t index = static_cast<std::size_t>(it - ports.begin());
      if (checked.inputs[index] != nullptr) {
        diagnostics_.error(input.loc, "input '" + input.port + "' of node '" + decl.id +
                                          "' is fed twice (also at " +
                                          to_string(checked.inputs[index]->loc) + ")");
        continue;
      }
      if (!check_reference(input)) continue;
      checked.inputs[index] = &input;
    }
    for (std::size_t i = 0; i < spec.inputs.size(); ++i) {
      if (checked.inputs[i] == nullptr && !spec.inputs[i].optional &&
          !has_input_decl(decl, spec.inputs[i].name))
        diagnostics_.error(decl.loc, "input '" + spec.inputs[i].name + "' of node '" + decl.id +
                                         "' (" + spec.type + ") is not connected");
    }
  }

  static bool has_input_decl(const NodeDecl& decl, const std::string& port) {
    for (const auto& input : decl.inputs)
      if (input.port == port) return true;
    return false;
  }

  bool check_reference(const InputDecl& input) {
    const auto producer = index_.find(input.node);
    if (producer == index_.end()) {
      std::vector<std::string> ids;
      for (const auto& [id, index] : index_) ids.push_back(id);
      diagnostics_.error(input.loc, "unknown node '" + input.node + "' in '" + input.node + "." +
                                        input.output + "'" + did_you_mean(input.node, ids));
      return false;
    }
    const Checked& source = nodes_[producer->second];
    if (source.spec == nullptr) return false;  // already reported as unknown type
    if (source.spec->find_output(input.output) == nullptr) {
      std::vector<std::string> outputs;
      for (const auto& p : source.spec->outputs) outputs.push_back(p.name);
      diagnostics_.error(input.loc, "node '" + input.node + "' (" + source.spec->type +
                                        ") has no output '" + input.output + "'" +
                                        did_you_mean(input.output, outputs));
      return false;
    }
    return true;
  }

  // Kahn's algorithm; nodes left over are on or behind a cycle, which is reported.
  std::vector<std::size_t> topological_order() {
    const std::size_t n = nodes_.size();
    std::vector<std::vector<std::size_t>> consumers(n);
    std::vector<std::size_t> pending(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t producer : producers(i)) {
        consumers[producer].push_back(i);
        ++pending[i];
      }
    }
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < n; ++i)
      if (pending[i] == 0) order.push_back(i);
    for (std::size_t head = 0; head < order.size(); ++head)
      for (std::size_t consumer : consumers[order[head]])
        if (--pending[consumer] == 0) order.push_back(consumer);
    if (order.size() < n) report_cycle(pending);
    return order;
  }

  // Distinct producers of node i, in input order.
  std::vector<std::size_t> producers(std::size_t i) const {
    std::vector<std::size_t> out;
    for (const InputDecl* input : nodes_[i].inputs) {
      if (input == nullptr) continue;
      const std::size_t producer = index_.at(input->node);
      if (std::find(out.begin(), out.end(), producer) == out.end()) out.push_back(producer);
    }
    return out;
  }

  void report_cycle(const std::vector<std::size_t>& pending) {
    // Walk producers from a blocked node until one repeats: that loop is a cycle.
    std::size_t start = 0;
    while (pending[start] == 0) ++start;
    std::vector<std::size_t> path{start};
    while (true) {
      std::size_t next = path.back();
      for (std::size_t producer : producers(path.back()))
        if (pending[producer] != 0) {
          next = producer;
          break;
        }
      const auto seen = std::find(path.begin(), path.end(), next);
      if (seen != path.end()) {
        std::vector<std::size_t> cycle(path.rbegin(), std::make_reverse_iterator(seen));
        // A long cycle (e.g. a generated pipeline) is named by its first few nodes.
        constexpr std::size_t kShown = 6;
        std::string text;
        for (std::size_t k = 0; k < cycle.size() && k < kShown; ++k)
          text += nodes_[cycle[k]].decl->id + " -> ";
        if (cycle.size() > kShown) text += "... -> ";
        text += nodes_[path.back()].decl->id;
        if (cycle.size() > kShown) text += " (" + std::to_string(cycle.size()) + " nodes)";
        diagnostics_.error(nodes_[next].decl->loc, "cycle: " + text);
        return;
      }
      path.push_back(next);
    }
  }

  void resolve_types(const std::vector<std::size_t>& order) {
    for (std::size_t i : order) {
      Checked& checked = nodes_[i];
      if (checked.spec == nullptr || checked.inputs.size() != checked.spec->inputs.size()) continue;
      const NodeSpec& spec = *checked.spec;
      std::vector<const PortType*> input_types(spec.inputs.size(), nullptr);
      for (std::size_t p = 0; p < spec.inputs.size(); ++p) {
        const InputDecl* input = checked.inputs[p];
        if (input == nullptr) continue;
        const Checked& producer = nodes_[index_.at(input->node)];
        const PortSpec* out = producer.spec->find_output(input->output);
        const std::size_t out_index = static_cast<std::size_t>(out - producer.spec->outputs.data());
        if (producer.output_types.size() <= out_index) continue;  // unresolved upstream
        const PortType* produced = producer.output_types[out_index];
        if (produced == nullptr) continue;
        if (!spec.inputs[p].type->accepts(*produced)) {
          diagnostics_.error(input->loc, "port type mismatch: " + input->node + "." +
                                             input->output + " (" + std::string(produced->name) +
                                             ") cannot feed " + checked.decl->id + "." +
                                             spec.inputs[p].name + " (" +
                                             std::string(spec.inputs[p].type->name) + ")");
          continue;
        }
        input_types[p] = produced;
      }
      const Params params(checked.params);
      for (const auto& out : spec.outputs) {
        const PortType* type = out.type;
        if (!out.same_as.empty()) {
          const PortSpec* in = spec.find_input(out.same_as);
          type = in ? input_types[static_cast<std::size_t>(in - spec.inputs.data())] : nullptr;
        } else if (out.type_from_params && checked.params_ok) {
          type = out.type_from_params(params);
        }
        checked.output_types.push_back(type);
      }
    }
  }

  void warn_unused_outputs() {
    std::set<std::pair<std::string, std::string>> used_outputs;
    for (const auto& consumer : nodes_)
      for (const auto& input : consumer.decl->inputs)
        used_outputs.emplace(input.node, input.output);
    for (const auto& checked : nodes_) {
      if (checked.spec == nullptr) continue;
      for (const auto& out : checked.spec->outputs) {
        const bool used = used_outputs.count({checked.decl->id, out.name}) != 0;
        if (!used)
          diagnostics_.warning(checked.decl->loc,
                               "output '" + checked.decl->id + "." + out.name + "' is not used");
      }
    }
  }

  Plan make_plan(const std::vector<std::size_t>& order) {
    Plan plan;
    plan.file = doc_.file;
    plan.name = doc_.name;
    plan.max_in_flight = doc_.max_in_flight;
    plan.on_error = doc_.on_error;
    plan.node_timeout_s = doc_.node_timeout_s;
    std::map<std::string, std::size_t> position;
    std::vector<std::size_t> sorted = order;
    // The source has no inputs, so it is among the first; put it at index 0.
    std::stable_partition(sorted.begin(), sorted.end(),
                          [&](std::size_t i) { return nodes_[i].decl->is_source; });
    for (std::size_t i : sorted) {
      const Checked& checked = nodes_[i];
      PlanNode node;
      node.id = checked.decl->id;
      node.spec = checked.spec;
      node.params = Params(checked.params);
      node.output_types = checked.output_types;
      node.loc = checked.decl->loc;
      for (const InputDecl* input : checked.inputs) {
        if (input == nullptr) {
          node.inputs.emplace_back(std::nullopt);
          continue;
        }
        const Checked& producer = nodes_[index_.at(input->node)];
        const PortSpec* out = producer.spec->find_output(input->output);
        node.inputs.emplace_back(
            PortRef{position.at(input->node),
                    static_cast<std::size_t>(out - producer.spec->outputs.data())});
      }
      position[node.id] = plan.nodes.size();
      plan.nodes.push_back(std::move(node));
    }
    return plan;
  }

  const PipelineDoc& doc_;
  const Registry& registry_;
  Diagnostics& diagnostics_;
  std::vector<Checked> nodes_;
  std::map<std::string, std::size_t> index_;
};

}  // namespace

std::optional<Plan> validate(const PipelineDoc& doc, const Registry& registry,
                             Diagnostics& diagnostics) {
  if (doc.nodes.empty() || !doc.nodes.front().is_source) return std::nullopt;
  return Validator(doc, registry, diagnostics).run();
}

}  // namespace lintel::graph
