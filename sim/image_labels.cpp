#include "sim/image_labels.hpp"

#include <algorithm>
#include <cstdio>
#include <map>

namespace lintel::sim {

std::string yolo_labels(const Scene& scene, const std::vector<int>& object_ids, int width,
                        int height, int min_door_pixels, int min_handle_pixels) {
  struct Extent {
    int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1, pixels = 0;
  };
  std::map<int, Extent> extents;
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const int id = object_ids[static_cast<std::size_t>(v) * static_cast<std::size_t>(width) +
                                static_cast<std::size_t>(u)];
      if (id < 0) continue;
      Extent& e = extents[id];
      e.x0 = std::min(e.x0, u);
      e.y0 = std::min(e.y0, v);
      e.x1 = std::max(e.x1, u);
      e.y1 = std::max(e.y1, v);
      ++e.pixels;
    }
  std::string text;
  auto add = [&](int class_id, int object, int min_pixels) {
    const auto it = extents.find(object);
    if (object < 0 || it == extents.end() || it->second.pixels < min_pixels) return;
    const Extent& e = it->second;
    // Pixel (u, v) covers [u, u + 1): the box spans x0 .. x1 + 1.
    const double w = (e.x1 + 1 - e.x0) / static_cast<double>(width);
    const double h = (e.y1 + 1 - e.y0) / static_cast<double>(height);
    const double cx = (e.x0 + e.x1 + 1) / 2.0 / width, cy = (e.y0 + e.y1 + 1) / 2.0 / height;
    char line[96];
    std::snprintf(line, sizeof line, "%d %.6f %.6f %.6f %.6f\n", class_id, cx, cy, w, h);
    text += line;
  };
  for (const DoorTruth& door : scene.doors) add(0, door.object, min_door_pixels);
  for (const DoorTruth& door : scene.doors) add(1, door.handle_object, min_handle_pixels);
  return text;
}

}  // namespace lintel::sim
