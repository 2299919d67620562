// Parameter specs and resolved parameter values.
//
// A ParamSpec is the only place a parameter is described: it validates YAML, fills in
// defaults, and generates `lintel nodes` and docs/nodes.md.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace lintel::graph {

enum class ParamType { Bool, Int, Double, String, Enum, DoubleList };

std::string_view to_string(ParamType type);

using ParamValue = std::variant<bool, std::int64_t, double, std::string, std::vector<double>>;

// Human-readable rendering of a value, as it would be written in YAML.
std::string format_value(const ParamValue& value);

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::Double;
  std::optional<ParamValue> default_value;  // nullopt: the parameter is required
  std::string unit;                         // "m", "deg", "ms", "" for none
  std::optional<double> min;                // numeric range (Int, Double, each list element)
  std::optional<double> max;
  std::vector<std::string> choices;  // Enum only
  std::size_t list_size = 0;         // DoubleList: required length, 0 for any
  std::string doc;
};

// Validated values for one node instance: every spec'd parameter is present.
class Params {
 public:
  Params() = default;
  explicit Params(std::map<std::string, ParamValue> values) : values_(std::move(values)) {}

  bool get_bool(const std::string& name) const { return std::get<bool>(at(name)); }
  std::int64_t get_int(const std::string& name) const { return std::get<std::int64_t>(at(name)); }
  double get_double(const std::string& name) const { return std::get<double>(at(name)); }
  const std::string& get_string(const std::string& name) const {
    return std::get<std::string>(at(name));
  }
  const std::vector<double>& get_list(const std::string& name) const {
    return std::get<std::vector<double>>(at(name));
  }
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  const std::map<std::string, ParamValue>& values() const { return values_; }

 private:
  const ParamValue& at(const std::string& name) const;
  std::map<std::string, ParamValue> values_;
};

}  // namespace lintel::graph
