// Ray-cast sensor models. Each render function takes the World at the frame's instant and the
// sensor pose in the scene frame, and draws all noise from streams seeded by (seed, frame), so
// output is deterministic and independent of thread scheduling (rows run in tbb::parallel_for).
//
// Sources of the numbers (docs/sim.md has the full list):
//   depth, Kinect v1 class: axial sigma(z) = 1.2 mm + 1.9 mm (z - 0.4 m)^2 and the grazing-angle
//     term 0.1 mm / sqrt(z) * theta^2 / (pi/2 - theta)^2 for theta > 60 deg; lateral sigma
//     0.8 px (Nguyen, Izadi, Lovell, "Modeling Kinect Sensor Noise for Improved 3D Reconstruction
//     and Tracking", 3DIMPVT 2012, eqs. 1-2); disparity d = b f / z with b = 7.5 cm quantised to
//     1/8 px (Khoshelham & Elberink, Sensors 2012); range 0.5-8 m.
//   depth, time of flight (Intel RealSense L515 class): sigma 2.5 mm flat, 0.25-9 m, no
//     quantisation (L515 datasheet: depth accuracy ~ +-5 mm to 9 m; we use 1 sigma = 2.5 mm).
//   depth, phone LiDAR (iPhone / iPad Pro class, ARKit scene depth): 256x192, 0.05-5 m, sigma(z)
//     = 4 mm + 6 mm z (about 1 cm at 1 m: Luetzenburg, Kroon, Bjork, Sci. Rep. 2021; Vogt, Rips,
//     Emmelmann, Technologies 2021), half of it spatially correlated (the map is densified from
//     a 24x24 dot grid, so neighbouring pixels share their error), and edges smeared: a pixel
//     beside a depth step takes its neighbourhood's mean depth with probability edge_mix
//     (flying pixels, the densification's tell-tale).
//   laser, Hokuyo UTM-30LX class: 270 deg, 0.25 deg steps (1081 beams), 0.1-30 m, range noise
//     sigma 1 cm (datasheet: +-3 cm below 10 m), intensity = reflectivity cos(incidence) scaled to
//     0-4000 like the UTM-30's raw values; a tilt unit sweeps the scan plane.
//   RGB: pinhole with OpenCV radial-tangential distortion, Lambertian shading from a directional
//     plus ambient light, Blinn-Phong highlight on specular materials, procedural wood grain /
//     value noise, Gaussian pixel noise, optional motion blur over the exposure.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/scene.hpp"

namespace lintel::sim {

struct Pinhole {
  int width = 640, height = 480;
  double fx = 525, fy = 525, cx = 319.5, cy = 239.5;
  std::vector<double> distortion;  // OpenCV k1 k2 p1 p2 [k3]; empty = none
};

struct Mount {
  std::vector<double> xyz{0, 0, 1}, rpy_deg{-90, 0, -90};  // T_base_sensor as in sensor.yaml
  Eigen::Isometry3d T_base_sensor() const;
};

struct DepthSpec {
  std::string model = "kinect";  // kinect | tof | lidar
  Mount mount;
  Pinhole camera;
  bool noise = true;  // false: exact ray-cast depth (no noise, no quantisation)
  double min_range = 0.5, max_range = 8.0;                    // m, along the optical axis
  double axial_a = 0.0012, axial_b = 0.0019, axial_z0 = 0.4;  // Nguyen 2012 eq. 1, m
  double lateral_px = 0.8;                                    // Nguyen 2012, theta < 60 deg
  double tof_sigma = 0.0025;                                  // m
  double baseline = 0.075;                                    // Kinect projector-camera baseline, m
  double disparity_step_px = 0.125;                           // Kinect: 1/8 px sub-pixel disparity
  double lidar_a = 0.004, lidar_b = 0.006;  // lidar sigma(z) = a + b z, m and m per m
  double lidar_correlated = 0.5;            // fraction of that variance shared on the dot grid
  int lidar_grid = 24;                      // dots across the image (24x24 on iPhone / iPad)
  double edge_step = 0.05;                  // m: a 3x3 neighbourhood spanning more is an edge
  double edge_mix = 0.5;                    // probability an edge pixel is smeared
  double grazing_deg = 80;                  // no return beyond this incidence angle
  double specular_dropout = 0.7;            // probability of no return on specular surfaces
};

struct LaserSpec {
  Mount mount{{0, 0, 1.0}, {0, 0, 0}};
  bool noise = true;
  double fov_deg = 270, step_deg = 0.25;
  double tilt_min_deg = -30, tilt_max_deg = 30, tilt_step_deg = 1.0;  // pitch of the scan plane
  double range_sigma = 0.01, min_range = 0.1, max_range = 30;         // m
  double intensity_scale = 4000;
  double intensity_noise = 0.02;  // relative sigma
};

struct CameraSpec {
  Mount mount;
  Pinhole camera;
  bool noise = true;
  double noise_sigma = 0.01;  // pixel noise, fraction of full scale
  int blur_samples = 1;       // > 1: motion blur, poses spread over the exposure
  double exposure_s = 0.03;
  double baseline = 0.12;  // stereo only: right camera this far along the left's +x
};

// Depth along the optical axis in metres per pixel, row-major; 0 = no return.
struct DepthImage {
  int width = 0, height = 0;
  std::vector<float> z;
};

struct LaserPoint {
  float x, y, z, intensity;  // sensor frame (x forward, y left, z up)
};

// 8-bit RGB, row-major, 3 bytes per pixel.
struct ColorImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
};

DepthImage render_depth(const World& world, const DepthSpec& spec,
                        const Eigen::Isometry3d& T_scene_sensor, std::uint64_t seed, int frame);

// hits_per_object (optional): returns per Scene::object_names entry, resized to fit.
std::vector<LaserPoint> render_laser(const World& world, const LaserSpec& spec,
                                     const Eigen::Isometry3d& T_scene_sensor, std::uint64_t seed,
                                     int frame, std::vector<int>* hits_per_object = nullptr);

// `poses` are the camera poses over the exposure (one pose: no blur); the image is their mean.
ColorImage render_color(const World& world, const CameraSpec& spec,
                        const std::vector<Eigen::Isometry3d>& poses, std::uint64_t seed, int frame,
                        std::uint64_t stream);

// Object (Scene::object_names index, -1 = none) of the first surface each pixel's ray meets,
// glass included as the colour image shows it; row-major. For image labels (2D boxes).
std::vector<int> render_object_ids(const World& world, const Pinhole& camera,
                                   const Eigen::Isometry3d& T_scene_camera);

// Unit ray directions in the camera optical frame for every pixel, undistorting with the
// OpenCV model (fixed-point iteration), row-major.
std::vector<Eigen::Vector3d> pixel_rays(const Pinhole& camera);

// Projects a point in the optical frame to pixel coordinates (with distortion); false behind.
bool project(const Pinhole& camera, const Eigen::Vector3d& p, Eigen::Vector2d& pixel);

}  // namespace lintel::sim
