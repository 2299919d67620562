// Strict reading of scenario YAML: every error names file:line:column, unknown keys are errors
// with "did you mean", numbers are range-checked with their unit in the message.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <string>
#include <vector>

namespace lintel::sim {

class YamlCheck {
 public:
  explicit YamlCheck(std::string file) : file_(std::move(file)) {}

  std::string where(const YAML::Node& node) const;
  [[noreturn]] void fail(const YAML::Node& node, const std::string& message) const;

  void expect_map(const YAML::Node& node, const std::string& what) const;
  void expect_list(const YAML::Node& node, const std::string& what) const;
  // Unknown keys are errors: a misspelt `thicknes` must not silently keep the default.
  void only_keys(const YAML::Node& map, const std::vector<std::string>& allowed,
                 const std::string& what) const;

  double number(const YAML::Node& node, const std::string& what, double lo, double hi) const;
  // map[key] as a number in [lo, hi], or `fallback` when absent.
  double get(const YAML::Node& map, const std::string& key, double fallback, double lo, double hi,
             const std::string& what) const;
  double need(const YAML::Node& map, const std::string& key, double lo, double hi,
              const std::string& what) const;
  int get_int(const YAML::Node& map, const std::string& key, int fallback, int lo, int hi,
              const std::string& what) const;
  bool get_bool(const YAML::Node& map, const std::string& key, bool fallback,
                const std::string& what) const;
  std::string get_text(const YAML::Node& map, const std::string& key, const std::string& fallback,
                       const std::string& what) const;
  std::string get_choice(const YAML::Node& map, const std::string& key, const std::string& fallback,
                         const std::vector<std::string>& choices, const std::string& what) const;
  std::vector<double> numbers(const YAML::Node& node, std::size_t count,
                              const std::string& what) const;
  Eigen::Vector2d vec2(const YAML::Node& node, const std::string& what) const;
  Eigen::Vector3d vec3(const YAML::Node& node, const std::string& what) const;

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

}  // namespace lintel::sim
