// Parsers of per-frame box files (detect.box_file), as free functions so tests and fuzzers
// reach them without a graph. Two formats (docs/detect.md):
//   yolo   one box per line `class cx cy w h [score]`, centre and size normalised to 0..1 by the
//          image size, class = id into `class_names` (classes.txt); blank lines and lines
//          starting with '#' are skipped; score 1 when absent. What `lintel sim` writes to
//          labels/ and what YOLOv5/v8 `--save-txt --save-conf` write.
//   json   {"boxes": [{"class": "door", "xyxy": [x0, y0, x1, y1], "score": 0.9}, ...]}, or the
//          bare array, or a whole results line (docs/formats.md; only `boxes` is read).
//          `xyxy` in pixels; `class` a name (checked against class_names when given) or an id;
//          score optional (1).
// Boxes that stick out of the image are clipped to it; a box with no part inside the image,
// an inverted or empty box, a non-finite number, an unknown class or a malformed line is an
// error (BoxFileError, "origin:line: what"), never a silently dropped box.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "nodes/common/results.hpp"

namespace lintel {

struct BoxFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// `format`: "yolo" or "json". `class_names`: id -> name (YOLO needs it to name classes; empty =
// ids become names "0", "1", ...). `origin` names the file in messages.
Boxes parse_box_text(std::string_view text, std::string_view format, int image_width,
                     int image_height, const std::vector<std::string>& class_names,
                     const std::string& origin);

}  // namespace lintel
