// Sub-pixel refinement of AprilTag corners from the tag's outer border edges. libapriltag fits
// the quad's lines to thresholded pixels (and `refine_edges` snaps them to the strongest
// gradient along a few normals), which leaves corners a few tenths of a pixel off on sharp
// images. Here each of the four outer edges is re-measured: at one sample per pixel along the
// edge (its middle 80 %), the intensity profile across the edge is read (bilinear, 0.1 px
// steps) and the edge put where the profile crosses halfway between the black border and the
// white surround, in linear light (the 8-bit values are taken as sRGB-encoded unless
// `srgb` is false: halfway in encoded values is ~0.3 px off for an edge blurred over a pixel);
// a line is fitted to those points (total least squares, one pass dropping points > 0.3 px
// off), and adjacent lines are intersected. A tag whose edges cannot all be measured (low
// contrast, too close to the image border, too small) keeps libapriltag's corners.
#pragma once

#include <array>

#include <Eigen/Core>

#include "groundtruth/tag_detector.hpp"

namespace lintel::groundtruth {

// Refines `corners` (OpenCV pixel convention, detector order) in place; returns false and
// leaves them unchanged when an edge could not be measured. `border_cells`: the tag's
// width_at_border in cells (8 for tag36h11), which bounds how far across the edge to look.
bool refine_tag_corners(const GrayView& image, std::array<Eigen::Vector2d, 4>& corners,
                        int border_cells, bool srgb = true);

}  // namespace lintel::groundtruth
