// libFuzzer target: the per-frame box-file reader of detect.box_file (parse_box_text in
// nodes/detect/box_file.hpp). Input byte 0 selects the format (bit 0: yolo / json) and the
// class list (bit 1: the DoorDetect names / none), byte 1 the image size (640x480, 1x1 or
// 1920x1080); the rest is the file text. Bad content must throw BoxFileError (any
// std::exception is accepted); every box that comes back must be finite, inside the image and
// not inverted (the reader promises to clip). A crash, sanitizer report or broken box is a
// finding.
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "fuzz/fuzz_util.hpp"
#include "nodes/detect/box_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  static const std::vector<std::string> kNames = {"door", "handle", "cabinet door",
                                                  "refrigerator door"};
  static const std::vector<std::string> kNone;
  static const int kSizes[3][2] = {{640, 480}, {1, 1}, {1920, 1080}};
  const auto format = (data[0] & 1) ? "json" : "yolo";
  const auto& names = (data[0] & 2) ? kNone : kNames;
  const int* wh = kSizes[data[1] % 3];
  const auto text = lintel::fuzz::as_text(data + 2, size - 2);
  try {
    const lintel::Boxes boxes =
        lintel::parse_box_text(text, format, wh[0], wh[1], names, "labels/000000.txt");
    for (const auto& box : boxes) {
      const bool finite = std::isfinite(box.x0) && std::isfinite(box.y0) && std::isfinite(box.x1) &&
                          std::isfinite(box.y1) && std::isfinite(box.score);
      const bool inside = box.x0 >= 0 && box.y0 >= 0 && box.x1 <= wh[0] && box.y1 <= wh[1] &&
                          box.x0 <= box.x1 && box.y0 <= box.y1;
      if (!finite || !inside) std::abort();
    }
  } catch (const std::exception&) {
  }
  return 0;
}
