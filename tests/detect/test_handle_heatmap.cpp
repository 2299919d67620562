// detect.handle_heatmap on ONNX models built by the test whose output is a known heat map: a
// Gaussian centre peak at a known sub-pixel position and known quaternion channels, on a
// synthetic depth image. The 3D position is checked against eq. 1 of the handle paper.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "graph/testing.hpp"
#include "nodes/common/image_types.hpp"
#include "nodes/common/results.hpp"
#include "nodes/detect/heatmap_decode.hpp"
#include "nodes/io/jsonl_writer.hpp"
#include "onnx_fixtures.hpp"
#include "tests/nodes/node_test_utils.hpp"

namespace lintel::detect {
namespace {

using nlohmann::json;

constexpr int kImageW = 448, kImageH = 336;  // stretched to the 224 x 224 input
constexpr int kMap = 112;                    // heat map 112 x 112: 2 input pixels per cell

Camera camera() {
  Camera c;
  c.fx = 400;
  c.fy = 410;
  c.cx = 224;
  c.cy = 168;
  c.width = kImageW;
  c.height = kImageH;
  c.known = true;
  // Optical frame (z forward, x right, y down) into the base frame (x forward, y left, z up),
  // 1.1 m up.
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  c.T_base_camera.linear() = R;
  c.T_base_camera.translation() = Eigen::Vector3d(0.2, 0, 1.1);
  return c;
}

// Heat-map pixel -> image pixel: map -> input (x 2), stretched input -> image (448/224, 336/224).
Eigen::Vector2d image_pixel(double x, double y) {
  const double net_x = (x + 0.5) * 2 - 0.5, net_y = (y + 0.5) * 2 - 0.5;
  return {(net_x + 0.5) * kImageW / 224.0 - 0.5, (net_y + 0.5) * kImageH / 224.0 - 0.5};
}

std::string heatmap_spec(const std::string& layout, const json& peaks) {
  return json{{"rows", kMap}, {"cols", kMap}, {"layout", layout}, {"peaks", peaks}}.dump();
}

// Depth: a wall at 1.5 m, with dropouts and a few far pixels (the leaf behind the handle's edge)
// near `at`, which the median must ignore.
std::shared_ptr<const Depth> depth_image(const Eigen::Vector2d& at, double z = 1.5) {
  cv::Mat depth(kImageH, kImageW, CV_32FC1, cv::Scalar(z));
  const int u = static_cast<int>(std::lround(at.x())), v = static_cast<int>(std::lround(at.y()));
  depth.at<float>(v, u) = std::numeric_limits<float>::quiet_NaN();
  depth.at<float>(v - 1, u + 2) = 0;
  depth.at<float>(v + 2, u - 1) = 3.0f;
  depth.at<float>(v + 3, u + 3) = 3.0f;
  return std::make_shared<const Depth>(Depth{depth});
}

struct Outputs {
  Handles handles;
  Boxes boxes;
};

Outputs run(const std::filesystem::path& model, const std::string& more,
            std::shared_ptr<const Depth> depth, const Camera& cam = camera()) {
  graph::NodeHarness node(
      lintel::testing::node_registry(), "detect.handle_heatmap",
      testing::cat("{model: ", lintel::testing::quoted(model), ", input_size: [224, 224]",
                   more.empty() ? "" : ", ", more, "}"));
  node.feed("image", std::make_shared<const Image>(
                         Image{cv::Mat(kImageH, kImageW, CV_8UC3, cv::Scalar::all(128))}));
  node.feed("depth", std::move(depth));
  node.feed("camera", std::make_shared<const Camera>(cam));
  node.run();
  return {*node.output<Handles>("handles"), *node.output<Boxes>("boxes")};
}

TEST(HandleHeatmap, PeakDepthAndIntrinsicsGiveThePositionOfEq1) {
  LINTEL_REQUIRE_ONNX_WRITER();
  lintel::testing::TempDir dir;
  const auto model = dir.path() / "heat.onnx";
  // 30 degrees about the camera's y axis, as x y z w.
  const Eigen::Quaterniond q_camera(Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitY()));
  const json peaks =
      json::array({{{"x", 40.3},
                    {"y", 60.7},
                    {"sigma", 2.0},
                    {"amplitude", 0.9},
                    {"quaternion", {q_camera.x(), q_camera.y(), q_camera.z(), q_camera.w()}}}});
  ASSERT_EQ(testing::make_model("heatmap", model, 224, 224, heatmap_spec("nchw", peaks)), "");
  const Eigen::Vector2d pixel = image_pixel(40.3, 60.7);
  const Outputs out = run(model, "depth_from: median", depth_image(pixel));
  ASSERT_EQ(out.handles.size(), 1u);
  const Handle& handle = out.handles[0];
  const Camera cam = camera();
  const Eigen::Vector3d expected =
      cam.T_base_camera * Eigen::Vector3d((pixel.x() - cam.cx) * 1.5 / cam.fx,
                                          (pixel.y() - cam.cy) * 1.5 / cam.fy, 1.5);
  // The log-parabola is exact for a Gaussian up to float rounding (<< 0.05 map pixel = 0.2 image
  // pixel = 0.75 mm at 1.5 m with fx = 400); the median ignores the dropouts and far pixels.
  EXPECT_LT((handle.position - expected).norm(), 0.75e-3)
      << handle.position.transpose() << " vs " << expected.transpose();
  EXPECT_NEAR(handle.score, 0.9 * std::exp(-(0.3 * 0.3 + 0.3 * 0.3) / 8.0), 1e-4);
  ASSERT_TRUE(handle.orientation.has_value());
  const Eigen::Quaterniond q_base(cam.T_base_camera.rotation() * q_camera.toRotationMatrix());
  EXPECT_LT(handle.orientation->angularDistance(q_base), 1e-5);
  EXPECT_LT((handle.axis - q_base * Eigen::Vector3d::UnitX()).norm(), 1e-5);
  // The lever's x axis in the camera is (cos 30, 0, -sin 30): more across the image than along
  // the ray, towards image right.
  EXPECT_EQ(handle.side, "right");
  // The box: cells >= half the peak, radius sigma sqrt(2 ln 2) = 2.35 cells, 4 image px per
  // cell in x (3 in y) -> about 5 cells, 20 px wide, around the peak.
  ASSERT_EQ(out.boxes.size(), 1u);
  const Box& box = out.boxes[0];
  EXPECT_EQ(box.class_name, "handle");
  EXPECT_LT(box.x0, pixel.x());
  EXPECT_GT(box.x1, pixel.x());
  EXPECT_LT(box.y0, pixel.y());
  EXPECT_GT(box.y1, pixel.y());
  EXPECT_NEAR(box.x1 - box.x0, 20, 4.1);
  EXPECT_NEAR(box.y1 - box.y0, 15, 3.1);
}

TEST(HandleHeatmap, NhwcLayoutTwoHandlesAndWxyzOrder) {
  LINTEL_REQUIRE_ONNX_WRITER();
  lintel::testing::TempDir dir;
  const auto model = dir.path() / "heat.onnx";
  // qa's lever points to image left (x -> (-cos 0.4, sin 0.4, 0)), qb's right.
  const Eigen::Quaterniond qa(Eigen::AngleAxisd(M_PI - 0.4, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond qb(Eigen::AngleAxisd(-0.7, Eigen::Vector3d::UnitX()));
  const json peaks = json::array({{{"x", 20.0},
                                   {"y", 30.0},
                                   {"sigma", 1.5},
                                   {"amplitude", 0.8},
                                   {"quaternion", {qa.w(), qa.x(), qa.y(), qa.z()}}},
                                  {{"x", 80.0},
                                   {"y", 70.0},
                                   {"sigma", 1.5},
                                   {"amplitude", 0.95},
                                   {"quaternion", {qb.w(), qb.x(), qb.y(), qb.z()}}}});
  ASSERT_EQ(testing::make_model("heatmap", model, 224, 224, heatmap_spec("nhwc", peaks)), "");
  const Outputs out = run(model, "max_handles: 3, quaternion_order: wxyz, depth_from: median",
                          depth_image(image_pixel(80, 70), 2.0));
  ASSERT_EQ(out.handles.size(), 2u);  // a third peak would be below min_score
  const Camera cam = camera();
  const Eigen::Vector2d pb = image_pixel(80, 70), pa = image_pixel(20, 30);
  // Best first.
  const Eigen::Vector3d expected_b = cam.T_base_camera * back_project(cam, pb, 2.0);
  EXPECT_LT((out.handles[0].position - expected_b).norm(), 1e-3);
  EXPECT_LT((out.handles[1].position - cam.T_base_camera * back_project(cam, pa, 2.0)).norm(),
            1e-3);
  const Eigen::Quaterniond base_b(cam.T_base_camera.rotation() * qb.toRotationMatrix());
  EXPECT_LT(out.handles[0].orientation->angularDistance(base_b), 1e-5);
  EXPECT_EQ(out.handles[0].side, "right");
  EXPECT_EQ(out.handles[1].side, "left");
  EXPECT_EQ(out.boxes.size(), 2u);
}

TEST(HandleHeatmap, NoDepthAtThePeakGivesABoxButNoHandle) {
  LINTEL_REQUIRE_ONNX_WRITER();
  lintel::testing::TempDir dir;
  const auto model = dir.path() / "heat.onnx";
  const json peaks = json::array({{{"x", 50.0},
                                   {"y", 50.0},
                                   {"sigma", 2.0},
                                   {"amplitude", 0.9},
                                   {"quaternion", {0, 0, 0, 1}}}});
  ASSERT_EQ(testing::make_model("heatmap", model, 224, 224, heatmap_spec("nchw", peaks)), "");
  cv::Mat holes(kImageH, kImageW, CV_32FC1, cv::Scalar(0));
  const Outputs out = run(model, "", std::make_shared<const Depth>(Depth{holes}));
  EXPECT_TRUE(out.handles.empty());
  EXPECT_EQ(out.boxes.size(), 1u);
  // Below min_score: nothing at all.
  const Outputs weak = run(model, "min_score: 0.95", depth_image(image_pixel(50, 50)));
  EXPECT_TRUE(weak.boxes.empty());
}

TEST(HandleHeatmap, BadInputsAreClearErrors) {
  LINTEL_REQUIRE_ONNX_WRITER();
  lintel::testing::TempDir dir;
  const auto model = dir.path() / "heat.onnx";
  const json peaks =
      json::array({{{"x", 50.0}, {"y", 50.0}, {"sigma", 2.0}, {"quaternion", {0, 0, 0, 1}}}});
  ASSERT_EQ(testing::make_model("heatmap", model, 224, 224, heatmap_spec("nchw", peaks)), "");
  Camera photo = camera();
  photo.known = false;
  EXPECT_THROW(run(model, "", depth_image(image_pixel(50, 50)), photo), graph::NodeError);
  const auto small =
      std::make_shared<const Depth>(Depth{cv::Mat(10, 10, CV_32FC1, cv::Scalar(1.0))});
  EXPECT_THROW(run(model, "", small), graph::NodeError);
  // A model with a 3-channel output is refused when the graph is built.
  const auto wrong = dir.path() / "wrong.onnx";
  ASSERT_EQ(
      testing::make_model("constant", wrong, 224, 224, R"({"shape": [1, 3, 8, 8], "fill": 0.5})"),
      "");
  try {
    graph::NodeHarness node(
        lintel::testing::node_registry(), "detect.handle_heatmap",
        testing::cat("{model: ", lintel::testing::quoted(wrong), ", input_size: [224, 224]}"));
    FAIL() << "a 3-channel output must be refused";
  } catch (const graph::NodeError& e) {
    EXPECT_NE(std::string(e.what()).find("[1, 3, 8, 8] is not a 5-channel map"), std::string::npos)
        << e.what();
  }
  const auto missing = dir.path() / "nope.onnx";
  EXPECT_THROW(graph::NodeHarness(lintel::testing::node_registry(), "detect.handle_heatmap",
                                  testing::cat("{model: ", lintel::testing::quoted(missing), "}")),
               graph::NodeError);
}

// input_channels rgbd: the depth reaches the network as a 4th plane, placed like the colour and
// normalised min(d, depth_max_m) / depth_max_m with holes 0. The probe model puts that plane out
// as channel 0, so the peak is the farthest surface and its score its normalised depth.
TEST(HandleHeatmap, RgbdFeedsNormalisedDepthAsTheFourthPlane) {
  LINTEL_REQUIRE_ONNX_WRITER();
  lintel::testing::TempDir dir;
  const auto model = dir.path() / "probe.onnx";
  ASSERT_EQ(testing::make_model("depth_probe", model, 224, 224, "{}"), "");
  // A wall at 1 m with a 16 x 12 px patch 6 m away (a doorway) at image (300..315, 100..111),
  // holes and a pixel beyond depth_max_m (clamped to 1.0 would win; it is a hole instead: NaN).
  cv::Mat z(kImageH, kImageW, CV_32FC1, cv::Scalar(1.0));
  z(cv::Rect(300, 100, 16, 12)).setTo(6.0);
  z(cv::Rect(10, 10, 40, 40)).setTo(0.0);
  z.at<float>(200, 200) = std::numeric_limits<float>::quiet_NaN();
  const auto depth = std::make_shared<const Depth>(Depth{z});
  const Outputs out = run(model, "input_channels: rgbd, depth_max_m: 8, min_score: 0.5", depth);
  ASSERT_EQ(out.boxes.size(), 1u);
  EXPECT_NEAR(out.boxes[0].score, 6.0 / 8.0, 1e-6);
  // The patch is 8 x 8 input pixels (stretch 224/448, 224/336): the box covers it.
  EXPECT_NEAR(out.boxes[0].x0, 300, 2.1);
  EXPECT_NEAR(out.boxes[0].x1, 316, 2.1);
  EXPECT_NEAR(out.boxes[0].y0, 100, 1.6);
  EXPECT_NEAR(out.boxes[0].y1, 112, 1.6);
  ASSERT_EQ(out.handles.size(), 1u);
  EXPECT_NEAR(out.handles[0].score, 0.75, 1e-6);
  // depth_max_m scales the plane: at 12 m the patch is 0.5, below min_score 0.6.
  EXPECT_TRUE(
      run(model, "input_channels: rgbd, depth_max_m: 12, min_score: 0.6", depth).boxes.empty());
  // Beyond depth_max_m the plane saturates at 1 (the patch at 6 m with a 4 m maximum).
  const Outputs clamped = run(model, "input_channels: rgbd, depth_max_m: 4", depth);
  ASSERT_EQ(clamped.boxes.size(), 1u);
  EXPECT_NEAR(clamped.boxes[0].score, 1.0, 1e-6);
  // Letterbox: the border is 0 and the depth lands where the colour does.
  const Outputs boxed =
      run(model, "input_channels: rgbd, depth_max_m: 8, resize: letterbox, min_score: 0.5", depth);
  ASSERT_EQ(boxed.boxes.size(), 1u);
  EXPECT_NEAR(boxed.boxes[0].x0, 300, 2.1);
  EXPECT_NEAR(boxed.boxes[0].y0, 100, 2.1);
  // The 4-plane model cannot run on RGB alone: refused when the graph is built.
  try {
    run(model, "", depth);
    FAIL() << "an RGB-D model must be refused with input_channels rgb";
  } catch (const graph::NodeError& e) {
    EXPECT_NE(std::string(e.what()).find("does not run on a 1x3x224x224 input"), std::string::npos)
        << e.what();
  }
  // And an RGB model on rgbd likewise.
  const auto rgb = dir.path() / "heat.onnx";
  const json peaks =
      json::array({{{"x", 50.0}, {"y", 50.0}, {"sigma", 2.0}, {"quaternion", {0, 0, 0, 1}}}});
  ASSERT_EQ(testing::make_model("heatmap", rgb, 224, 224, heatmap_spec("nchw", peaks)), "");
  try {
    run(rgb, "input_channels: rgbd", depth);
    FAIL() << "an RGB model must be refused with input_channels rgbd";
  } catch (const graph::NodeError& e) {
    EXPECT_NE(std::string(e.what()).find("does not run on a 1x4x224x224 input"), std::string::npos)
        << e.what();
  }
}

TEST(HeatmapDecode, LogParabolaIsExactForAGaussian) {
  const double sigma = 1.7, offset = 0.31;
  const auto g = [&](double x) {
    return std::exp(-(x - offset) * (x - offset) / (2 * sigma * sigma));
  };
  EXPECT_NEAR(subpixel_offset(g(-1), g(0), g(1)), offset, 1e-12);
  EXPECT_EQ(subpixel_offset(1, 1, 1), 0);
}

TEST(HeatmapDecode, MedianDepthIgnoresHolesAndNeedsEnoughPixels) {
  cv::Mat depth(5, 5, CV_32FC1, cv::Scalar(0));
  depth.at<float>(2, 2) = 1.0f;
  depth.at<float>(2, 3) = 1.2f;
  depth.at<float>(1, 2) = 5.0f;
  int used = 0;
  EXPECT_NEAR(*median_depth(depth, 2, 2, 1, 3, &used), 1.2, 1e-6);
  EXPECT_EQ(used, 3);
  EXPECT_FALSE(median_depth(depth, 2, 2, 1, 4).has_value());
}

TEST(ResultsLine, HandleOrientationIsWrittenAsXyzw) {
  Handle handle;
  handle.position = {1, 2, 3};
  handle.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  handle.side = "left";
  const Handles handles = {handle};
  const json line = json::parse(io::result_line({}, nullptr, nullptr, &handles, nullptr, nullptr));
  const json& q = line["handles"][0]["orientation"];
  ASSERT_EQ(q.size(), 4u);
  EXPECT_NEAR(q[2].get<double>(), std::sin(0.25), 1e-12);
  EXPECT_NEAR(q[3].get<double>(), std::cos(0.25), 1e-12);
  EXPECT_EQ(line["handles"][0]["side"], "left");
  Handles plain = {Handle{}};
  EXPECT_FALSE(
      json::parse(io::result_line({}, nullptr, nullptr, &plain, nullptr, nullptr))["handles"][0]
          .contains("orientation"));
  EXPECT_FALSE(
      json::parse(io::result_line({}, nullptr, nullptr, &plain, nullptr, nullptr))["handles"][0]
          .contains("side"));
}

// depth_from front (the default): a 2 cm lever bar 6 cm in front of the leaf (1.0 m), the peak
// 1.2 cm above the bar's axis, off the bar (at fy 410 the bar is 8.7 px tall, the peak 5.2 px
// up). The median at the peak reads the leaf; front takes the bar's surface (0.94 m) plus
// surface_offset_m (1 cm: the bar's axis), within the 1 mm quantisation of the window.
TEST(HandleHeatmap, FrontDepthIsTheHandleSurfaceNotTheLeafBehindIt) {
  LINTEL_REQUIRE_ONNX_WRITER();
  lintel::testing::TempDir dir;
  const auto model = dir.path() / "heat.onnx";
  const json peaks = json::array({{{"x", 56.0},
                                   {"y", 40.0},
                                   {"sigma", 2.0},
                                   {"amplitude", 0.9},
                                   {"quaternion", {0, 0, 0, 1}}}});
  ASSERT_EQ(testing::make_model("heatmap", model, 224, 224, heatmap_spec("nchw", peaks)), "");
  const Eigen::Vector2d pixel = image_pixel(56.0, 40.0);
  const double bar_z = 0.94, bar_half_px = 410 * 0.01 / bar_z;
  const double bar_v = pixel.y() + 410 * 0.012 / bar_z;  // the bar's axis, below the peak
  cv::Mat depth(kImageH, kImageW, CV_32FC1, cv::Scalar(1.0));
  for (int v = 0; v < kImageH; ++v)
    if (std::abs(v - bar_v) <= bar_half_px)
      depth.row(v).colRange(static_cast<int>(pixel.x()) - 30, static_cast<int>(pixel.x()) + 30) =
          cv::Scalar(bar_z);
  const auto image_depth = std::make_shared<const Depth>(Depth{depth});
  const Camera cam = camera();
  const auto z_of = [&](const Handle& h) { return (cam.T_base_camera.inverse() * h.position).z(); };
  const Outputs median = run(model, "depth_from: median", image_depth);
  ASSERT_EQ(median.handles.size(), 1u);
  EXPECT_NEAR(z_of(median.handles[0]), 1.0, 1e-6);
  const Outputs front = run(model, "", image_depth);
  ASSERT_EQ(front.handles.size(), 1u);
  EXPECT_NEAR(z_of(front.handles[0]), bar_z + 0.01, 1e-6);
}

}  // namespace
}  // namespace lintel::detect
