// libFuzzer target: the dataset folder readers. The first input byte selects the file kind
// (value % 3), the rest is its content:
//   0  sensor.yaml       io::read_sensor_yaml
//   1  frames.csv        io::read_frames_csv
//   2  groundtruth.json  groundtruth::read_groundtruth
// The readers are strict and must reject bad content with DatasetError / EvalError (any
// std::exception is accepted); a crash, sanitizer report or hang is a finding.
#include <cstdint>

#include "fuzz/fuzz_util.hpp"
#include "groundtruth/truth.hpp"
#include "nodes/io/dataset.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const auto text = lintel::fuzz::as_text(data + 1, size - 1);
  try {
    switch (data[0] % 3) {
      case 0:
        (void)lintel::io::read_sensor_yaml(lintel::fuzz::write_file("sensor.yaml", text));
        break;
      case 1: {
        bool odometry = false;
        const auto path = lintel::fuzz::write_file("frames.csv", text);
        (void)lintel::io::read_frames_csv(path, path.parent_path(), &odometry);
        break;
      }
      default:
        (void)lintel::groundtruth::read_groundtruth(
            lintel::fuzz::write_file("groundtruth.json", text));
        break;
    }
  } catch (const std::exception&) {
  }
  return 0;
}
