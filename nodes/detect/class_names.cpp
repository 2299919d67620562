#include "nodes/detect/class_names.hpp"

#include <algorithm>
#include <fstream>

#include "graph/node.hpp"

namespace lintel::detect {
namespace fs = std::filesystem;

namespace {

std::string trim(const std::string& text) {
  const auto begin = text.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return "";
  return text.substr(begin, text.find_last_not_of(" \t\r\n") - begin + 1);
}

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) {
    if (!text.empty()) text += ", ";
    text += name;
  }
  return text;
}

}  // namespace

std::vector<std::string> split_names(const std::string& text, const std::string& param) {
  std::vector<std::string> names;
  if (trim(text).empty()) return names;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string name =
        trim(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (name.empty())
      throw graph::NodeError("parameter '" + param + "' ('" + text +
                             "') has an empty name; write names separated by commas");
    names.push_back(name);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return names;
}

std::vector<std::string> read_class_file(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw graph::NodeError("class names file '" + file.string() + "' cannot be opened");
  std::vector<std::string> names;
  for (std::string line; std::getline(in, line);) names.push_back(trim(line));
  while (!names.empty() && names.back().empty()) names.pop_back();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i].empty())
      throw graph::NodeError(file.string() + ":" + std::to_string(i + 1) + ": empty class name");
  if (names.empty()) throw graph::NodeError(file.string() + ": names no classes");
  return names;
}

std::vector<std::string> class_names(const std::string& classes, const std::string& classes_file,
                                     const std::vector<std::string>& fallback) {
  if (!classes_file.empty()) return read_class_file(classes_file);
  if (!classes.empty()) return split_names(classes, "classes");
  return fallback;
}

std::vector<bool> class_filter(const std::string& filter, const std::vector<std::string>& names) {
  const std::vector<std::string> wanted = split_names(filter, "class_filter");
  if (wanted.empty()) return {};
  std::vector<bool> keep(names.size(), false);
  for (const std::string& name : wanted) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end())
      throw graph::NodeError("class_filter names '" + name + "', which is not a class (" +
                             joined(names) + ")");
    keep[static_cast<std::size_t>(it - names.begin())] = true;
  }
  return keep;
}

}  // namespace lintel::detect
