// AprilTag families for textured patches: the code table and bit layout of a family, read once
// from libapriltag's family structs (codes, nbits, bit_x, bit_y, width_at_border, total_width,
// reversed_border), and the black/white cell image of one tag laid out exactly as
// libapriltag's apriltag_to_image() draws it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace lintel::sim {

struct TagFamily {
  std::string name;
  int width_at_border = 8;  // cells across the detector's quad (AprilTag's "tag size")
  int total_width = 10;     // cells across the whole tag image, white ring included
  bool reversed_border = false;
  int nbits = 36;
  std::vector<std::uint64_t> codes;
  std::vector<int> bit_x, bit_y;  // bit i (most significant first), relative to the quad's corner

  // Cells of tag `id`: total_width x total_width, row 0 at the top, column 0 at the left (as the
  // tag is seen from its printed side); true = white. Throws std::out_of_range for a bad id.
  std::vector<bool> cells(int id) const;
  // Cells between the total_width square's edge and the quad's edge on each side.
  int ring() const { return (total_width - width_at_border) / 2; }
};

// Supported names: tag36h11, tagStandard41h12. Throws std::invalid_argument otherwise.
const TagFamily& tag_family(const std::string& name);
std::vector<std::string> tag_family_names();

}  // namespace lintel::sim
