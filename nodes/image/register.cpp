// Registers the image family. Each spec function lives beside its node.
#include "nodes/register_all.hpp"

namespace lintel {
namespace image {
graph::NodeSpec resize_spec();        // resize.cpp
graph::NodeSpec equalize_spec();      // equalize.cpp
graph::NodeSpec bilateral_spec();     // bilateral.cpp
graph::NodeSpec canny_spec();         // canny.cpp
graph::NodeSpec hough_lines_spec();   // hough_lines.cpp
graph::NodeSpec door_pairs_spec();    // door_pairs.cpp
graph::NodeSpec handle_grow_spec();   // handle_grow.cpp
graph::NodeSpec merge_boxes_spec();   // merge_boxes.cpp
graph::NodeSpec map_to_input_spec();  // map_to_input.cpp
}  // namespace image

void register_image(graph::Registry& registry) {
  registry.add(image::resize_spec());
  registry.add(image::equalize_spec());
  registry.add(image::bilateral_spec());
  registry.add(image::canny_spec());
  registry.add(image::hough_lines_spec());
  registry.add(image::door_pairs_spec());
  registry.add(image::handle_grow_spec());
  registry.add(image::merge_boxes_spec());
  registry.add(image::map_to_input_spec());
}

}  // namespace lintel
