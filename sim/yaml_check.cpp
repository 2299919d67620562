#include "sim/yaml_check.hpp"

#include <cmath>
#include <sstream>

#include "graph/diagnostics.hpp"
#include "graph/parse.hpp"
#include "sim/error.hpp"

namespace lintel::sim {
namespace {

std::string format_number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

}  // namespace

std::string YamlCheck::where(const YAML::Node& node) const {
  std::string text = file_;
  const YAML::Mark mark = node.Mark();
  if (mark.line >= 0) {
    text += ":";
    text += std::to_string(mark.line + 1);
    text += ":";
    text += std::to_string(mark.column + 1);
  }
  return text;
}

void YamlCheck::fail(const YAML::Node& node, const std::string& message) const {
  std::string text = where(node);
  text += ": error: ";
  text += message;
  throw SimError(text);
}

void YamlCheck::expect_map(const YAML::Node& node, const std::string& what) const {
  if (!node.IsMap()) fail(node, what + " must be a mapping of key: value");
}

void YamlCheck::expect_list(const YAML::Node& node, const std::string& what) const {
  if (!node.IsSequence()) fail(node, what + " must be a list");
}

void YamlCheck::only_keys(const YAML::Node& map, const std::vector<std::string>& allowed,
                          const std::string& what) const {
  expect_map(map, what);
  for (auto it = map.begin(); it != map.end(); ++it) {
    const std::string key = it->first.Scalar();
    bool known = false;
    for (const auto& name : allowed) known = known || name == key;
    if (known) continue;
    std::string names;
    for (const auto& name : allowed) {
      if (!names.empty()) names += ", ";
      names += name;
    }
    std::string message = "unknown key '";
    message += key;
    message += "' in ";
    message += what;
    message += graph::did_you_mean(key, allowed);
    message += " (allowed: ";
    message += names;
    message += ")";
    fail(it->first, message);
  }
}

double YamlCheck::number(const YAML::Node& node, const std::string& what, double lo,
                         double hi) const {
  if (!node.IsScalar()) fail(node, what + " must be a number");
  const std::string& text = node.Scalar();
  const auto parsed = parse_finite(text);
  if (!parsed) fail(node, what + " must be a finite number, got '" + text + "'");
  const double value = *parsed;
  if (value < lo || value > hi)
    fail(node,
         what + " must be in [" + format_number(lo) + ", " + format_number(hi) + "], got " + text);
  return value;
}

double YamlCheck::get(const YAML::Node& map, const std::string& key, double fallback, double lo,
                      double hi, const std::string& what) const {
  const YAML::Node node = map[key];
  return node ? number(node, what + "." + key, lo, hi) : fallback;
}

double YamlCheck::need(const YAML::Node& map, const std::string& key, double lo, double hi,
                       const std::string& what) const {
  const YAML::Node node = map[key];
  if (!node) fail(map, what + " is missing '" + key + "'");
  return number(node, what + "." + key, lo, hi);
}

int YamlCheck::get_int(const YAML::Node& map, const std::string& key, int fallback, int lo, int hi,
                       const std::string& what) const {
  const YAML::Node node = map[key];
  if (!node) return fallback;
  const double value = number(node, what + "." + key, lo, hi);
  if (value != std::floor(value)) fail(node, what + "." + key + " must be an integer");
  return static_cast<int>(value);
}

bool YamlCheck::get_bool(const YAML::Node& map, const std::string& key, bool fallback,
                         const std::string& what) const {
  const YAML::Node node = map[key];
  if (!node) return fallback;
  if (node.IsScalar()) {
    const std::string& text = node.Scalar();
    if (text == "true") return true;
    if (text == "false") return false;
  }
  fail(node, what + "." + key + " must be true or false");
}

std::string YamlCheck::get_text(const YAML::Node& map, const std::string& key,
                                const std::string& fallback, const std::string& what) const {
  const YAML::Node node = map[key];
  if (!node) return fallback;
  if (!node.IsScalar()) fail(node, what + "." + key + " must be text");
  return node.Scalar();
}

std::string YamlCheck::get_choice(const YAML::Node& map, const std::string& key,
                                  const std::string& fallback,
                                  const std::vector<std::string>& choices,
                                  const std::string& what) const {
  const std::string value = get_text(map, key, fallback, what);
  for (const auto& choice : choices)
    if (choice == value) return value;
  std::string names;
  for (const auto& choice : choices) {
    if (!names.empty()) names += " | ";
    names += choice;
  }
  std::string message = what + "." + key + " must be one of " + names + ", got '" + value + "'";
  message += graph::did_you_mean(value, choices);
  fail(map[key], message);
}

std::vector<double> YamlCheck::numbers(const YAML::Node& node, std::size_t count,
                                       const std::string& what) const {
  if (!node.IsSequence()) fail(node, what + " must be a list of numbers");
  if (count > 0 && node.size() != count)
    fail(node, what + " must have " + std::to_string(count) + " numbers, got " +
                   std::to_string(node.size()));
  std::vector<double> values;
  for (std::size_t i = 0; i < node.size(); ++i)
    values.push_back(number(node[i], what + "[" + std::to_string(i) + "]", -1e6, 1e6));
  return values;
}

Eigen::Vector2d YamlCheck::vec2(const YAML::Node& node, const std::string& what) const {
  const auto v = numbers(node, 2, what);
  return {v[0], v[1]};
}

Eigen::Vector3d YamlCheck::vec3(const YAML::Node& node, const std::string& what) const {
  const auto v = numbers(node, 3, what);
  return {v[0], v[1], v[2]};
}

}  // namespace lintel::sim
