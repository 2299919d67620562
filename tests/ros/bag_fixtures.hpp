// Test fixtures for the ROS 1 adapter (library lintel_ros_test_fixtures, C++17): a tiny dataset
// folder written by hand, its bag (ros/bag_writer.hpp), and broken variants of that bag for the
// reader's error paths. Each bag function writes into `folder` and returns the bag's path.
//
// The tiny dataset (write_tiny_dataset): 3 frames at t = 0, 0.1, 0.2 s with odometry, sensors
//   cloud  frame "laser", organised 4 x 3 XYZI PCD (binary), point (1, 2) is NaN (no return)
//   depth  frame "camera_depth_optical", 8 x 6 uint16 PNG, depth_scale as given, one 0 pixel
//   color  frame "camera_color_optical", 8 x 6 BGR PNG, 5 distortion coefficients
//   left   frame "left_optical", 8 x 6 grey PNG; right "right_optical", baseline_m 0.12
#pragma once

#include <filesystem>
#include <string>

namespace lintel::ros1::testing {

// A fresh folder under the system temp dir, removed with everything in it when the object goes.
class TempFolder {
 public:
  TempFolder();
  ~TempFolder();
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline constexpr int kTinyFrames = 3;
inline constexpr int kTinyWidth = 8, kTinyHeight = 6;  // every image
inline constexpr int kTinyCloudWidth = 4, kTinyCloudHeight = 3;

// Writes the tiny dataset into `folder` (created) and returns it.
std::filesystem::path write_tiny_dataset(const std::filesystem::path& folder,
                                         double depth_scale = 0.001);

// The tiny dataset's bag as write_dataset_bag writes it (dataset in folder/dataset).
std::filesystem::path good_bag(const std::filesystem::path& folder);

// Broken variants, each the good bag (and its dataset) written into `folder` and copied with one
// thing wrong; the reader (ros/frames.hpp, BagFrames) must say what, never hand out wrong frames:
// (a) no CameraInfo on any topic;
std::filesystem::path bag_without_camera_info(const std::filesystem::path& folder);
// (b) the depth images' encoding is "yuv422" (same bytes per pixel as 16UC1, so the messages
//     are well formed, only the encoding is not a depth one);
std::filesystem::path bag_with_unknown_depth_encoding(const std::filesystem::path& folder);
// (c) no /tf_static: no sensor frame is connected to base_link;
std::filesystem::path bag_without_tf_static(const std::filesystem::path& folder);
// (d) on `topic` (default: the cloud topic), the header stamp of the third message goes back to
//     50 ms before the first one's (the bag's record times stay in order, as when a driver's
//     clock jumps back);
std::filesystem::path bag_with_stamp_going_back(const std::filesystem::path& folder,
                                                const std::string& topic = "");
// (e) the good bag cut to 60 % of its size (no index, last chunk cut);
std::filesystem::path truncated_bag(const std::filesystem::path& folder);
// (f) the clouds' x, y and z fields removed from PointCloud2.fields (intensity kept, data and
//     point_step unchanged).
std::filesystem::path bag_cloud_without_xyz(const std::filesystem::path& folder);

}  // namespace lintel::ros1::testing
