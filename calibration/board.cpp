// Board layout YAML -> corner positions (see board.hpp for the frame and corner order).
#include "calibration/board.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <set>
#include <sstream>

#include "calibration/types.hpp"

namespace lintel::calibration {

std::optional<std::array<Eigen::Vector3d, 4>> BoardLayout::tag_corners(int id) const {
  if (!contains(id)) return std::nullopt;
  const int index = id - first_id;
  const int row = index / cols, col = index % cols;
  const double pitch = tag_size + spacing;
  const double x0 = col * pitch, y0 = row * pitch;
  return std::array<Eigen::Vector3d, 4>{
      Eigen::Vector3d(x0, y0, 0), Eigen::Vector3d(x0 + tag_size, y0, 0),
      Eigen::Vector3d(x0 + tag_size, y0 + tag_size, 0), Eigen::Vector3d(x0, y0 + tag_size, 0)};
}

Eigen::Vector3d BoardLayout::center() const {
  const double pitch = tag_size + spacing;
  return {(cols * pitch - spacing) / 2, (rows * pitch - spacing) / 2, 0};
}

BoardLayout parse_board_yaml(const std::string& text, const std::string& where) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw CalibrationError(where + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap())
    throw CalibrationError(where + ": a board layout is a mapping (family, rows, ...)");
  const std::set<std::string> known = {"family", "rows", "cols", "tag_size", "spacing", "first_id"};
  for (const auto& entry : root) {
    const auto key = entry.first.as<std::string>();
    if (!known.count(key))
      throw CalibrationError(where + ": unknown key '" + key +
                             "' (known: family, rows, cols, tag_size, spacing, first_id)");
  }
  BoardLayout board;
  try {
    if (root["family"]) board.family = root["family"].as<std::string>();
    for (const char* key : {"rows", "cols", "tag_size"})
      if (!root[key]) throw CalibrationError(where + ": missing key '" + key + "'");
    board.rows = root["rows"].as<int>();
    board.cols = root["cols"].as<int>();
    board.tag_size = root["tag_size"].as<double>();
    board.spacing = root["spacing"] ? root["spacing"].as<double>() : 0.3 * board.tag_size;
    if (root["first_id"]) board.first_id = root["first_id"].as<int>();
  } catch (const YAML::Exception& e) {
    throw CalibrationError(where + ": " + e.what());
  }
  if (board.rows < 1 || board.cols < 1)
    throw CalibrationError(where + ": rows and cols must be at least 1");
  if (board.tag_size <= 0 || board.spacing < 0)
    throw CalibrationError(where + ": tag_size must be positive and spacing not negative (metres)");
  if (board.tag_size > 1.0 || board.spacing > 1.0)
    throw CalibrationError(where + ": tag_size " + std::to_string(board.tag_size) +
                           " m looks like millimetres; give sizes in metres (e.g. 0.04)");
  if (board.first_id < 0) throw CalibrationError(where + ": first_id must not be negative");
  return board;
}

BoardLayout load_board_yaml(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw CalibrationError("cannot read board layout " + path);
  std::stringstream text;
  text << in.rdbuf();
  return parse_board_yaml(text.str(), path);
}

}  // namespace lintel::calibration
