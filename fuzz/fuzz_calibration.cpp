// libFuzzer target: the hand-eye calibration input readers. The first input byte selects
// the reader (value % 3), the rest is the file content:
//   0  robot poses CSV   calibration::load_robot_poses (robot_poses.csv)
//   1  robot poses YAML  calibration::load_robot_poses (robot_poses.yaml)
//   2  board layout      calibration::parse_board_yaml
// Bad content must be rejected with CalibrationError (any std::exception is accepted); a
// crash, sanitizer report or hang is a finding. For a board that loads, the corner geometry
// of a few tag ids is computed too (it must not overflow on huge rows/cols/first_id).
#include <cstdint>
#include <string>

#include "calibration/board.hpp"
#include "calibration/robot_poses.hpp"
#include "fuzz/fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const auto text = lintel::fuzz::as_text(data + 1, size - 1);
  try {
    switch (data[0] % 3) {
      case 0:
        (void)lintel::calibration::load_robot_poses(
            lintel::fuzz::write_file("robot_poses.csv", text).string());
        break;
      case 1:
        (void)lintel::calibration::load_robot_poses(
            lintel::fuzz::write_file("robot_poses.yaml", text).string());
        break;
      default: {
        const auto board = lintel::calibration::parse_board_yaml(std::string(text), "board.yaml");
        for (int id : {board.first_id, board.first_id + 1, 0, -1})
          if (board.contains(id)) (void)board.tag_corners(id);
        (void)board.center();
        break;
      }
    }
  } catch (const std::exception&) {
  }
  return 0;
}
