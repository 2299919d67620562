// Checked access to JSON values for the two readers (groundtruth.json and results JSONL):
// every failure throws EvalError "<where>: <path>: what is wrong", where `where` is the file
// (and line) and `path` the JSON path such as doors[2].center.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>

#include "groundtruth/eval.hpp"

namespace lintel::groundtruth {

class JsonFields {
 public:
  explicit JsonFields(std::string where) : where_(std::move(where)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& message) const {
    throw EvalError(where_ + ": " + (path.empty() ? "" : path + ": ") + message);
  }

  const nlohmann::json& require(const nlohmann::json& object, const std::string& key,
                                const std::string& path) const {
    if (!object.is_object()) fail(path, "must be an object");
    const auto it = object.find(key);
    if (it == object.end()) fail(path, "is missing '" + key + "'");
    return *it;
  }
  // nullptr when the key is absent (or null when null_is_absent).
  const nlohmann::json* optional(const nlohmann::json& object, const std::string& key) const {
    const auto it = object.find(key);
    if (it == object.end()) return nullptr;
    return &*it;
  }

  double number(const nlohmann::json& value, const std::string& path) const {
    if (!value.is_number()) fail(path, "must be a number, not " + std::string(value.type_name()));
    const double v = value.get<double>();
    if (!std::isfinite(v)) fail(path, "must be finite");
    return v;
  }
  std::int64_t integer(const nlohmann::json& value, const std::string& path) const {
    if (!value.is_number_integer()) fail(path, "must be an integer");
    return value.get<std::int64_t>();
  }
  std::string text(const nlohmann::json& value, const std::string& path) const {
    if (!value.is_string()) fail(path, "must be a string, not " + std::string(value.type_name()));
    return value.get<std::string>();
  }
  Eigen::Vector3d vec3(const nlohmann::json& value, const std::string& path) const {
    if (!value.is_array() || value.size() != 3) fail(path, "must be an array of 3 numbers");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = number(value[i], path + "[" + std::to_string(i) + "]");
    return v;
  }
  Eigen::Vector3d unit3(const nlohmann::json& value, const std::string& path) const {
    const Eigen::Vector3d v = vec3(value, path);
    if (v.norm() < 1e-9) fail(path, "must be a direction (non-zero vector)");
    return v.normalized();
  }
  const nlohmann::json& array(const nlohmann::json& value, const std::string& path) const {
    if (!value.is_array()) fail(path, "must be an array, not " + std::string(value.type_name()));
    return value;
  }

 private:
  std::string where_;
};

// "file:line:column" of a byte offset (nlohmann parse errors report bytes).
inline std::string line_column(const std::string& text, std::size_t byte) {
  int line = 1, column = 1;
  for (std::size_t i = 0; i < text.size() && i < byte; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return std::to_string(line) + ":" + std::to_string(column);
}

// The JSON in `file`; EvalError "<file>: cannot open <what>" or "<file>:line:column: not valid
// JSON: ...".
inline nlohmann::json read_json_file(const std::filesystem::path& file, const std::string& what) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw EvalError(file.string() + ": cannot open " + what);
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw EvalError(file.string() + ":" + line_column(text, e.byte == 0 ? 0 : e.byte - 1) +
                    ": not valid JSON: " + e.what());
  }
}

}  // namespace lintel::groundtruth
