#include "tests/groundtruth/convert_test_support.hpp"

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

namespace lintel::testing {

namespace fs = std::filesystem;

// A scan-line, uncompressed OpenEXR 2.0 file with one FLOAT channel named `channel`, as
// Record3D's "EXR + JPG" export writes depth (channel R, metres), written byte by byte from the
// OpenEXR file layout: magic and version, the required header attributes, the line offset
// table, then per line its y, its byte count and its floats (little-endian).
void write_one_channel_exr(const fs::path& file, const cv::Mat& metres,
                           const std::string& channel) {
  std::string bytes;
  const auto put = [&](const void* data, std::size_t n) {
    bytes.append(static_cast<const char*>(data), n);
  };
  const auto put_i32 = [&](std::int32_t v) { put(&v, 4); };
  const auto put_f32 = [&](float v) { put(&v, 4); };
  const auto attribute = [&](const std::string& name, const std::string& type, std::int32_t size) {
    put(name.c_str(), name.size() + 1);
    put(type.c_str(), type.size() + 1);
    put_i32(size);
  };
  const std::int32_t w = metres.cols, h = metres.rows;
  put("\x76\x2f\x31\x01", 4);
  put_i32(2);
  attribute("channels", "chlist", static_cast<std::int32_t>(channel.size() + 1 + 16 + 1));
  put(channel.c_str(), channel.size() + 1);
  put_i32(2);  // FLOAT
  put_i32(0);  // pLinear + reserved
  put_i32(1);  // x sampling
  put_i32(1);  // y sampling
  bytes.push_back('\0');
  attribute("compression", "compression", 1);
  bytes.push_back('\0');  // NO_COMPRESSION
  for (const char* window : {"dataWindow", "displayWindow"}) {
    attribute(window, "box2i", 16);
    for (std::int32_t v : {0, 0, w - 1, h - 1}) put_i32(v);
  }
  attribute("lineOrder", "lineOrder", 1);
  bytes.push_back('\0');  // INCREASING_Y
  attribute("pixelAspectRatio", "float", 4);
  put_f32(1.0f);
  attribute("screenWindowCenter", "v2f", 8);
  put_f32(0.0f);
  put_f32(0.0f);
  attribute("screenWindowWidth", "float", 4);
  put_f32(1.0f);
  bytes.push_back('\0');  // end of header
  const std::uint64_t table_end = bytes.size() + 8 * static_cast<std::size_t>(h);
  for (std::int32_t y = 0; y < h; ++y) {
    const std::uint64_t offset = table_end + static_cast<std::uint64_t>(y) * (8 + 4 * w);
    put(&offset, 8);
  }
  for (std::int32_t y = 0; y < h; ++y) {
    put_i32(y);
    put_i32(4 * w);
    for (std::int32_t x = 0; x < w; ++x) put_f32(metres.at<float>(y, x));
  }
  std::ofstream(file, std::ios::binary) << bytes;
}

// Whether this OpenCV has its EXR codec (Debian's has; OPENCV_IO_ENABLE_OPENEXR switches it on).
bool have_exr(const TempDir& dir) {
  ::setenv("OPENCV_IO_ENABLE_OPENEXR", "1", 1);
  const std::string probe = (dir.path() / "probe.exr").string();
  try {
    return cv::imwrite(probe, cv::Mat(1, 1, CV_32FC1, cv::Scalar(1.0f))) &&
           !cv::imread(probe, cv::IMREAD_UNCHANGED).empty();
  } catch (const cv::Exception&) {
    return false;
  }
}

groundtruth::DepthFolderInput depth_input(const fs::path& depth, const fs::path& yaml,
                                          const fs::path& poses, const fs::path& color) {
  groundtruth::DepthFolderInput input;
  input.depth_dir = depth.string();
  input.intrinsics_yaml = yaml.string();
  input.poses_csv = poses.string();
  input.color_dir = color.string();
  return input;
}

}  // namespace lintel::testing
