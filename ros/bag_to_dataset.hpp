// `lintel convert bag RECORDING.bag --out DATASET` (docs/ros.md, "Bags as dataset folders"): the
// frames a ros.* source reads from a bag, written as a lintel dataset folder (docs/formats.md)
// so that `lintel eval`, `lintel batch` and every tool that reads datasets work on recordings.
// C++20; no ROS header.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "ros/frames.hpp"

namespace lintel::ros1 {

struct BagConvertOptions {
  std::string family = "auto";  // auto | cloud | rgbd | image | stereo
  Topics topics;                // empty topics: the one of the right type
};

struct BagConvertReport {
  std::string family;                // the family written
  std::size_t written = 0;           // frames written
  std::vector<std::string> dropped;  // frames that failed, with the reason
  StreamStats stats;
};

// Reads the bag's frames of one family (auto: RGB-D when the bag has colour and depth images,
// else stereo, clouds, images) and writes them, with their sensor poses (tf at the first frame)
// and odometry, into `out` (through `out.partial`, renamed when complete and checked with the
// dataset reader). Clouds are binary PCDs with the fields the bag has (XYZ, XYZI or XYZRGB),
// depth 16-bit PNG millimetres (32FC1 metres rounded to the millimetre), images PNG. Throws
// RosError when the bag cannot be read or no frame could be written.
BagConvertReport convert_bag(const std::string& bag, const std::filesystem::path& out,
                             const BagConvertOptions& options);

}  // namespace lintel::ros1
