// Readers on bad input, and regression tests for the inputs the fuzzers found (fuzz/,
// docs/robustness.md "Findings"). Each finding's test feeds the exact failing bytes (or
// their essence) and checks for the clean error the reader now gives.
#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "graph/testing.hpp"
#include "nodes/common/types.hpp"
#include "nodes/io/dataset.hpp"
#include "nodes/io/pcd_load.hpp"
#include "nodes/register_all.hpp"
#include "tests/helpers.hpp"

namespace lintel::testing {
namespace {

const graph::Registry& registry() {
  static const graph::Registry reg = [] {
    graph::Registry r;
    register_all(r);
    return r;
  }();
  return reg;
}

// io.dataset_source `repeat` (the soak test's way to 100,000 frames): frame numbers continue
// past the last one, sources are marked with the pass, and size() counts every pass.
TEST(DatasetSourceRepeat, PlaysTheDatasetAgainWithContinuingFrameNumbers) {
  graph::SourceHarness source(registry(), "io.dataset_source",
                              std::string("{path: ") + LINTEL_SOURCE_DIR +
                                  "/examples/doorway_scan, repeat: 3}");
  ASSERT_EQ(source.size(), std::optional<std::size_t>(9));
  std::vector<std::int64_t> frames;
  std::vector<std::string> sources;
  while (source.next()) {
    frames.push_back(source.frame().frame);
    sources.push_back(source.frame().source);
    EXPECT_GT(source.output<CloudXYZ>("cloud")->size(), 1000u);
  }
  EXPECT_EQ(frames, (std::vector<std::int64_t>{0, 1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(sources[0], "cloud/000000.pcd");
  EXPECT_EQ(sources[4], "cloud/000001.pcd#1");
  EXPECT_EQ(sources[8], "cloud/000002.pcd#2");
}

TEST(DatasetReader, ZeroFocalLengthNamesFileLineAndKey) {
  TempDir dir;
  const auto file = dir.write("sensor.yaml", R"(format: lintel-dataset
version: 1
sensors:
  color:
    frame: camera
    T_base_sensor: {xyz: [0, 0, 1], rpy_deg: [0, 0, 0]}
    intrinsics: {fx: 0, fy: 500, cx: 320, cy: 240, width: 640, height: 480}
)");
  try {
    io::read_sensor_yaml(file);
    FAIL() << "fx 0 accepted";
  } catch (const io::DatasetError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("sensor.yaml:7"), std::string::npos) << what;
    EXPECT_NE(what.find("fx must be > 0"), std::string::npos) << what;
  }
}

// Fuzz finding 1 (fuzz_pcd, crash-9023825e): a PCD with POINTS 0 made PCL's
// fromPCLPointCloud2 bind a reference to the null data of the empty point vector (UBSan:
// "reference binding to null pointer of type 'pcl::PointXYZ'"). It now loads as an empty cloud.
TEST(FuzzFindings, EmptyPcdLoadsAsAnEmptyCloud) {
  TempDir dir;
  const auto file = dir.write("empty.pcd",
                              "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                              "WIDTH 0\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 0\nDATA ascii\n");
  const graph::Packet packet = io::load_pcd(file, io::PointType::XYZ);
  const auto cloud = graph::packet_as<CloudXYZ>(packet, "cloud");
  EXPECT_EQ(cloud->size(), 0u);
  EXPECT_THROW(io::load_pcd(file, io::PointType::XYZI), graph::NodeError);  // no intensity
}

}  // namespace
}  // namespace lintel::testing
