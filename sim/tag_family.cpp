#include "sim/tag_family.hpp"

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagStandard41h12.h>

#include <mutex>
#include <stdexcept>

namespace lintel::sim {
namespace {

TagFamily copy_family(apriltag_family_t* (*create)(), void (*destroy)(apriltag_family_t*),
                      const std::string& name) {
  apriltag_family_t* f = create();
  TagFamily family;
  family.name = name;
  family.width_at_border = f->width_at_border;
  family.total_width = f->total_width;
  family.reversed_border = f->reversed_border;
  family.nbits = static_cast<int>(f->nbits);
  family.codes.assign(f->codes, f->codes + f->ncodes);
  for (std::uint32_t i = 0; i < f->nbits; ++i) {
    // Stored unsigned, but families with data outside the border (tagStandard41h12) use
    // negative positions: reinterpret as two's complement like libapriltag's own arithmetic.
    family.bit_x.push_back(static_cast<std::int32_t>(f->bit_x[i]));
    family.bit_y.push_back(static_cast<std::int32_t>(f->bit_y[i]));
  }
  destroy(f);
  return family;
}

}  // namespace

std::vector<bool> TagFamily::cells(int id) const {
  if (id < 0 || static_cast<std::size_t>(id) >= codes.size())
    throw std::out_of_range("tag id " + std::to_string(id) + " is not in " + name + " (0-" +
                            std::to_string(codes.size() - 1) + ")");
  const int n = total_width;
  std::vector<bool> white(static_cast<std::size_t>(n * n), false);
  const auto set = [&](int row, int column) {
    white[static_cast<std::size_t>(row * n + column)] = true;
  };
  // The one-cell white ring (apriltag_to_image): outside the black border for normal families,
  // just inside the quad for reversed-border ones.
  const int ring_width = width_at_border + (reversed_border ? 0 : 2);
  const int ring_start = (n - ring_width) / 2;
  for (int i = 0; i < ring_width - 1; ++i) {
    set(ring_start, ring_start + i);
    set(ring_start + i, n - 1 - ring_start);
    set(n - ring_start - 1, ring_start + i + 1);
    set(ring_start + 1 + i, ring_start);
  }
  const int border_start = (n - width_at_border) / 2;
  const std::uint64_t code = codes[static_cast<std::size_t>(id)];
  for (int i = 0; i < nbits; ++i)
    if ((code >> (nbits - i - 1)) & 1U)
      set(bit_y[static_cast<std::size_t>(i)] + border_start,
          bit_x[static_cast<std::size_t>(i)] + border_start);
  return white;
}

std::vector<std::string> tag_family_names() {
  return {"tag36h11", "tagStandard41h12"};
}

const TagFamily& tag_family(const std::string& name) {
  static std::once_flag once;
  static TagFamily t36h11, t41h12;
  std::call_once(once, [] {
    t36h11 = copy_family(tag36h11_create, tag36h11_destroy, "tag36h11");
    t41h12 = copy_family(tagStandard41h12_create, tagStandard41h12_destroy, "tagStandard41h12");
  });
  if (name == "tag36h11") return t36h11;
  if (name == "tagStandard41h12") return t41h12;
  throw std::invalid_argument("unknown tag family '" + name +
                              "' (known: tag36h11, tagStandard41h12)");
}

}  // namespace lintel::sim
