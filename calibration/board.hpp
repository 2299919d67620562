// AprilTag board layout (a grid of tags on one sheet) and its 3D corner positions.
// Board frame (as in the simulator and Kalibr's aprilgrid): origin at the bottom-left outer
// corner of the border of tag (row 0, col 0), x to the right, y up, z out of the printed face.
// Tag (r, c) has id first_id + r*cols + c; row 0 is the bottom row. Corners of one tag come in
// libapriltag's order p[0..3]: bottom-left, bottom-right, top-right, top-left (seen upright).
// YAML:
//   family: tag36h11   rows: 5   cols: 7   tag_size: 0.04   spacing: 0.012   first_id: 0
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>

namespace lintel::calibration {

struct BoardLayout {
  std::string family = "tag36h11";
  int rows = 0, cols = 0;
  double tag_size = 0;  // outer edge of the black border, m
  double spacing = 0;   // gap between neighbouring border squares, m
  int first_id = 0;

  bool contains(int id) const { return id >= first_id && id < first_id + rows * cols; }
  // The four corners of tag `id` in the board frame, or nothing when the id is not on the board.
  std::optional<std::array<Eigen::Vector3d, 4>> tag_corners(int id) const;
  Eigen::Vector3d center() const;
};

// Reads a layout file; throws CalibrationError naming the file and key on any problem
// (unknown keys, sizes that look like millimetres, non-positive counts).
BoardLayout load_board_yaml(const std::string& path);
BoardLayout parse_board_yaml(const std::string& text, const std::string& where);

}  // namespace lintel::calibration
