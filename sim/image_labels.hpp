// 2D box labels of a simulated camera frame, in the YOLO format `lintel eval` reads
// (groundtruth/box_truth.hpp): class 0 door = the bounding box of the pixels where a door leaf
// is the first surface seen, class 1 handle = the same for its handle (DoorDetect's class ids).
// A box is written when its object covers at least `min_pixels` pixels, so a sliver of a leaf
// at the image border is not a door to find.
#pragma once

#include <string>
#include <vector>

#include "sim/scene.hpp"

namespace lintel::sim {

inline constexpr const char* kLabelClasses = "door\nhandle\n";

// `object_ids`: render_object_ids() of the frame (width x height, row-major).
std::string yolo_labels(const Scene& scene, const std::vector<int>& object_ids, int width,
                        int height, int min_door_pixels = 400, int min_handle_pixels = 12);

}  // namespace lintel::sim
