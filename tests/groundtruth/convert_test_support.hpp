// Test inputs for the converter tests: hand-written EXR files (as Record3D writes them) and the
// check whether this OpenCV has its EXR codec.
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

#include "groundtruth/convert.hpp"
#include "tests/helpers.hpp"

namespace lintel::testing {

// A scan-line, uncompressed OpenEXR 2.0 file with one FLOAT channel named `channel` (CV_32FC1
// `metres`).
void write_one_channel_exr(const std::filesystem::path& file, const cv::Mat& metres,
                           const std::string& channel);

// Whether this OpenCV has its EXR codec (Debian's has; OPENCV_IO_ENABLE_OPENEXR switches it on).
bool have_exr(const TempDir& dir);

// The inputs of convert_depth_folder; `color` empty: no colour images.
groundtruth::DepthFolderInput depth_input(const std::filesystem::path& depth,
                                          const std::filesystem::path& yaml,
                                          const std::filesystem::path& poses,
                                          const std::filesystem::path& color = {});

}  // namespace lintel::testing
