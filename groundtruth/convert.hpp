// `lintel convert`: real recordings -> dataset folders (docs/formats.md, "Dataset folder"),
// so they run through the same pipelines and `lintel eval` as simulated data.
// Both write into `<out_dir>.partial` and rename it to out_dir only when everything is written;
// out_dir must not exist yet. Errors throw ConvertError naming the file (and line).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace lintel::groundtruth {

class ConvertError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Image folder (+ optional YOLO labels beside the images, or the DoorDetect layout
// images/ + labels/ + classes.txt) -> dataset folder with a `color` sensor: intrinsics from
// intrinsics_yaml, or, when it is empty, width/height of the first image with fx = fy = width
// and the principal point in the middle. frames.csv lists color/NNNNNN.<ext> (copies of the
// images in name order); the labels are copied to labels/NNNNNN.txt (+ labels/classes.txt).
// Returns the number of frames.
int convert_image_folder(const std::string& images_dir, const std::string& out_dir,
                         const std::string& intrinsics_yaml);

struct DepthConversion {
  int written = 0;                   // frames in the dataset
  std::vector<std::string> dropped;  // depth images without one valid depth value, not written
};

// Depth images (16-bit PNG in depth_scale units, default mm; or 32-bit float EXR in metres,
// one channel, as OpenCV decodes it with 1, 3 or 4 channels) + intrinsics YAML + camera poses
// CSV (frame,t,x,y,z,qx,qy,qz,qw of T_world_camera) -> dataset folder with a `depth` sensor,
// depth/NNNNNN.png (uint16 mm for EXR input) and odometry columns re-based so that the first
// written frame's base is the world origin. A frame whose depth holds no valid value (all zero,
// NaN or beyond 65.535 m) is dropped and named in `dropped`; when every frame is, ConvertError.
DepthConversion convert_depth_folder(const std::string& depth_dir,
                                     const std::string& intrinsics_yaml,
                                     const std::string& poses_csv, const std::string& out_dir);

}  // namespace lintel::groundtruth
