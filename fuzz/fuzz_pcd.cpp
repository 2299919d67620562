// libFuzzer target: the PCD reader (nodes/io/pcd_load: header pre-check, then PCL's
// PCDReader, then the field check and conversion) on arbitrary bytes, for all three point
// types. lintel has no PLY reader (io.pcd_source and io.dataset_source read PCD only).
// A graph::NodeError (or another std::exception) is a proper rejection; a crash, sanitizer
// report or hang is a finding.
#include <cstdint>

#include "fuzz/fuzz_util.hpp"
#include "nodes/io/pcd_load.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = lintel::fuzz::write_file("cloud.pcd", lintel::fuzz::as_text(data, size));
  for (auto type :
       {lintel::io::PointType::XYZ, lintel::io::PointType::XYZI, lintel::io::PointType::XYZRGB}) {
    try {
      (void)lintel::io::load_pcd(path, type);
    } catch (const std::exception&) {
    }
  }
  return 0;
}
