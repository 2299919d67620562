// The shipped handle network (models/handle_net.onnx, docs/handle_model_card.md) through
// pipelines/handle_cnn_rgbd.yaml and the lintel program, on the two bundled simulated RGB-D
// scenes of the held-out test split (tests/detect/handle_scenes/: a lever seen by a Kinect-class
// camera, a knob by phone LiDAR; 10 frames each, simulator seed 1): its handles must stay those
// recorded in tests/detect/shipped_handle_net_expected.json (written by
// tests/detect/record_shipped_handle_net.sh when the model is retrained). Tolerances: the
// simulator is deterministic for a seed; OpenCV DNN differs between machines only by float
// summation order (1e-5 between PyTorch and OpenCV, learn/export_handle.py's check), which moves a
// score by far less than 0.01 and a sub-pixel peak by far less than a pixel (1.3 mm at 0.5 m for
// fx 340), plus one 1 mm depth step of the window's quantile: positions within 5 mm, axes within
// 3 degrees. Frames whose recorded handle scores within 0.02 of the pipeline's min_score (0.5)
// may come or go and are not required.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "nodes/detect/heatmap_decode.hpp"
#include "nodes/detect/onnx_model.hpp"
#include "tests/helpers.hpp"

namespace lintel::detect {
namespace {

namespace fs = std::filesystem;

constexpr double kMinScore = 0.5;  // pipelines/handle_cnn_rgbd.yaml vars.min_score

Eigen::Vector3d vec3(const nlohmann::json& v) {
  return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

// Its real output layout: [1, 5, 112, 112] for a 448 x 448 RGB-D input, which the decoder
// reads as NCHW (channel 0 probability, 1-4 quaternion).
TEST(ShippedHandleNet, OutputIsFiveChannelsAtStrideFourNchw) {
  const fs::path model = fs::path(LINTEL_SOURCE_DIR) / "models/handle_net.onnx";
  ASSERT_TRUE(fs::is_regular_file(model)) << "the shipped model is missing";
  Preprocess pre;
  pre.width = pre.height = 448;
  pre.depth_channels = 1;
  const OnnxModel net(model, pre);
  ASSERT_EQ(net.output_shapes().size(), 1u);
  EXPECT_EQ(net.output_shapes().front(), (std::vector<int>{1, 5, 112, 112}));
  EXPECT_EQ(detect_heatmap_layout(net.output_shapes().front()), HeatmapLayout::Nchw);
}

TEST(ShippedHandleNet, HandlesOnTwoHeldOutScenesStayAsRecorded) {
  const fs::path source = LINTEL_SOURCE_DIR;
  ASSERT_TRUE(fs::is_regular_file(source / "models/handle_net.onnx"))
      << "the shipped model is missing";
  std::ifstream in(source / "tests/detect/shipped_handle_net_expected.json");
  ASSERT_TRUE(in) << "tests/detect/shipped_handle_net_expected.json is missing";
  const auto expected = nlohmann::json::parse(in);
  lintel::testing::TempDir dir;
  int compared = 0;
  for (const auto& [scene, frames] : expected.at("scenes").items()) {
    const fs::path data = dir.path() / scene, results = dir.path() / (scene + ".jsonl");
    std::ostringstream command;
    command << LINTEL_BINARY << " sim "
            << (source / "tests/detect/handle_scenes" / (scene + ".yaml")) << " --out " << data
            << " --seed 1 -q > " << (dir.path() / "log.txt") << " 2>&1 && cd " << dir.path()
            << " && " << LINTEL_BINARY << " run " << (source / "pipelines/handle_cnn_rgbd.yaml")
            << " --threads 1 --input " << data << " --output " << results << " -q >> log.txt 2>&1";
    ASSERT_EQ(std::system(command.str().c_str()), 0)
        << lintel::testing::read_text(dir.path() / "log.txt");
    const auto lines = lintel::testing::read_lines(results);
    ASSERT_EQ(lines.size(), frames.size()) << scene;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const auto got = nlohmann::json::parse(lines[i]).at("handles");
      const auto& want = frames[i].at("handles");
      const auto firm = [](const nlohmann::json& list) {
        return !list.empty() && list[0].at("score").get<double>() >= kMinScore + 0.02;
      };
      const std::string where = scene + " frame " + std::to_string(i);
      if (firm(want) || firm(got)) {
        ASSERT_EQ(got.size(), want.size()) << where;
      }
      if (got.empty() || want.empty()) continue;
      EXPECT_NEAR(got[0]["score"].get<double>(), want[0]["score"].get<double>(), 0.01) << where;
      EXPECT_LT((vec3(got[0]["position"]) - vec3(want[0]["position"])).norm(), 0.005) << where;
      const double cos_axis =
          vec3(got[0]["axis"]).normalized().dot(vec3(want[0]["axis"]).normalized());
      EXPECT_GT(cos_axis, std::cos(3.0 * M_PI / 180)) << where;
      ++compared;
    }
  }
  EXPECT_GE(compared, 8);  // the recording has 11 handles over the 20 frames
}

}  // namespace
}  // namespace lintel::detect
