// Files of a lintel dataset folder (docs/formats.md, version 1): binary PCD clouds (through
// PCL), 16-bit depth PNGs in millimetres and RGB PNGs (through OpenCV), sensor.yaml text.
// PCL and OpenCV stay inside dataset_writer.cpp.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "sim/sensors.hpp"

namespace lintel::sim {

// Depth in mm as stored in the PNG (0 = no return); the cloud uses the same rounded values so
// depth image and cloud agree exactly.
std::uint16_t depth_to_mm(float z);

// Organised XYZ cloud (width x height, NaN without return) in the optical frame.
void write_depth_cloud(const std::filesystem::path& file, const DepthImage& depth,
                       const Pinhole& camera);
void write_laser_cloud(const std::filesystem::path& file, const std::vector<LaserPoint>& points);
void write_depth_png(const std::filesystem::path& file, const DepthImage& depth);
void write_color_png(const std::filesystem::path& file, const ColorImage& image);
// A colour-mapped depth picture (for documentation): turbo colour map from 0 (blue) to max_m
// (red), black where there is no return.
void write_depth_preview_png(const std::filesystem::path& file, const DepthImage& depth,
                             double max_m);

// One sensor entry of sensor.yaml.
struct SensorEntry {
  std::string name, frame;
  Mount mount;
  const Pinhole* camera = nullptr;  // intrinsics, when the sensor has them
  bool depth_scale = false;         // depth: depth_scale 0.001
  double baseline_m = 0;            // left/right: stereo baseline (0 = none)
  bool on_arm = false;              // mount: arm (T_base_sensor is T_ee_sensor)
};
std::string sensor_yaml(const std::string& description, const std::vector<SensorEntry>& sensors);

}  // namespace lintel::sim
