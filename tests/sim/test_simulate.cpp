// simulate(): the dataset it writes loads with the strict reader (nodes/io/dataset.hpp), clouds
// and images have the documented layout, output is byte-identical per seed, ground-truth door
// corners project onto the rendered depth edges, and bad scenarios are reported with
// file:line:column.
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "nodes/io/dataset.hpp"
#include "sim/scenario.hpp"
#include "sim/sensors.hpp"
#include "sim/simulate.hpp"
#include "tests/helpers.hpp"

namespace lintel::sim {
namespace {

namespace fs = std::filesystem;
using lintel::testing::TempDir;

const std::string kDefault = std::string(LINTEL_SOURCE_DIR) + "/sim/scenarios/default.yaml";

std::string bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

Eigen::Isometry3d pose_of(const nlohmann::json& p) {
  const auto& q = p["quat_xyzw"];
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(q[3].get<double>(), q[0].get<double>(), q[1].get<double>(),
                                  q[2].get<double>())
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(p["xyz"][0].get<double>(), p["xyz"][1].get<double>(),
                                    p["xyz"][2].get<double>());
  return T;
}

TEST(SimDataset, DefaultScenarioLoadsWithTheDatasetReader) {
  TempDir dir;
  const fs::path out = dir.path() / "default";
  int last_done = 0;
  SimOptions options;
  options.frames = 3;
  options.on_progress = [&](int done, int total) {
    EXPECT_EQ(total, 3);
    last_done = done;
  };
  const SimSummary summary = simulate(kDefault, out.string(), options);
  EXPECT_EQ(last_done, 3);
  EXPECT_EQ(summary.frames, 3);
  EXPECT_EQ(summary.scenario, "default");
  EXPECT_FALSE(fs::exists(dir.path() / "default.partial"));

  const io::Dataset dataset = io::read_dataset(out);
  ASSERT_EQ(dataset.frames.size(), 3u);
  EXPECT_TRUE(dataset.has_odometry);
  ASSERT_NE(dataset.find_sensor("depth"), nullptr);
  ASSERT_NE(dataset.find_sensor("cloud"), nullptr);
  ASSERT_NE(dataset.find_sensor("color"), nullptr);
  EXPECT_EQ(*dataset.find_sensor("depth")->depth_scale, 0.001);
  EXPECT_EQ(dataset.find_sensor("depth")->intrinsics->fx, 525);
  EXPECT_TRUE(dataset.frames[0].T_world_base->isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_DOUBLE_EQ(dataset.frames[1].t, 0.1);

  pcl::PointCloud<pcl::PointXYZ> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile((out / dataset.frames[0].file("cloud")).string(), cloud), 0);
  EXPECT_EQ(cloud.width, 640u);
  EXPECT_EQ(cloud.height, 480u);
  const cv::Mat depth =
      cv::imread((out / dataset.frames[0].file("depth")).string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(depth.type(), CV_16UC1);
  // The cloud is the depth image back-projected: same z in millimetres.
  const auto& p = cloud.at(320, 240);
  ASSERT_TRUE(std::isfinite(p.z));
  EXPECT_NEAR(p.z * 1000, depth.at<std::uint16_t>(240, 320), 1e-3);
  const cv::Mat color =
      cv::imread((out / dataset.frames[0].file("color")).string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(color.type(), CV_8UC3);

  const nlohmann::json gt = nlohmann::json::parse(bytes(out / "groundtruth.json"));
  EXPECT_EQ(gt["format"], "lintel-groundtruth");
  ASSERT_EQ(gt["doors"].size(), 1u);
  EXPECT_EQ(gt["doors"][0]["state"], "closed");
  EXPECT_EQ(gt["doors"][0]["handle"]["type"], "lever");
  EXPECT_NEAR(gt["doors"][0]["handle"]["position"][2].get<double>(), 1.0, 1e-9);
  ASSERT_EQ(gt["doorways"].size(), 2u);
  // Doorway normals point away from the robot, through the opening (+x here).
  EXPECT_NEAR(gt["doorways"][0]["normal"][0].get<double>(), 1.0, 1e-6);
  ASSERT_EQ(gt["frames"].size(), 3u);
  EXPECT_GT(gt["frames"][0]["visible"]["door0"].get<double>(), 0.9);
  EXPECT_GT(gt["frames"][0]["visible"]["doorway0"].get<double>(), 0.9);
}

TEST(SimDataset, SameSeedSameBytesOtherSeedOtherNoise) {
  TempDir dir;
  SimOptions options;
  options.frames = 2;
  simulate(kDefault, (dir.path() / "a").string(), options);
  simulate(kDefault, (dir.path() / "b").string(), options);
  options.seed = 2;
  simulate(kDefault, (dir.path() / "c").string(), options);
  for (const char* file : {"sensor.yaml", "frames.csv", "groundtruth.json", "depth/000001.png",
                           "cloud/000001.pcd", "color/000001.png"})
    EXPECT_EQ(bytes(dir.path() / "a" / file), bytes(dir.path() / "b" / file)) << file;
  EXPECT_NE(bytes(dir.path() / "a/depth/000001.png"), bytes(dir.path() / "c/depth/000001.png"));
  EXPECT_NE(bytes(dir.path() / "a/frames.csv"), bytes(dir.path() / "c/frames.csv"));  // drift
}

// Laser frames record how many returns each door's handle got (the laser paper's handle
// target is stated for handles with >= 10 hits). laser_closed_door, frame 0: a 12 cm lever of
// 2 cm diameter 2 m straight ahead, beams 0.25 deg apart (8.7 mm at 2 m) on scan lines 0.5 deg
// apart (17 mm): ~14 beams on each of 1-2 lines across the bar, plus the rose and spindle.
TEST(SimDataset, LaserFramesCountTheReturnsOnEachHandle) {
  TempDir dir;
  SimOptions options;
  options.frames = 1;
  simulate(std::string(LINTEL_SOURCE_DIR) + "/sim/scenarios/laser_closed_door.yaml",
           (dir.path() / "laser").string(), options);
  std::ifstream in(dir.path() / "laser" / "groundtruth.json");
  const auto gt = nlohmann::json::parse(in);
  const int hits = gt["frames"][0]["handle_hits"]["door0"].get<int>();
  EXPECT_GE(hits, 10);
  EXPECT_LE(hits, 80);
}

TEST(SimDataset, RefusesToOverwriteAFolderThatIsNotADataset) {
  TempDir dir;
  dir.write("precious/notes.txt", "keep me");
  SimOptions options;
  options.frames = 1;
  try {
    simulate(kDefault, (dir.path() / "precious").string(), options);
    FAIL() << "expected SimError";
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("precious"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::exists(dir.path() / "precious/notes.txt"));
  // A previous dataset is replaced.
  simulate(kDefault, (dir.path() / "again").string(), options);
  options.frames = 2;
  simulate(kDefault, (dir.path() / "again").string(), options);
  EXPECT_EQ(io::read_dataset(dir.path() / "again").frames.size(), 2u);
}

TEST(SimDataset, ScenarioErrorsNameFileLineAndColumn) {
  TempDir dir;
  const fs::path file = dir.write("bad.yaml",
                                  "name: bad\n"               // 1
                                  "scene:\n"                  // 2
                                  "  walls:\n"                // 3
                                  "    - id: w\n"             // 4
                                  "      start: [0, 0]\n"     // 5
                                  "      end: [4, 0]\n"       // 6
                                  "      thicknes: 0.1\n"     // 7
                                  "sensors: {depth: {}}\n");  // 8
  try {
    simulate(file.string(), (dir.path() / "out").string(), {});
    FAIL() << "expected SimError";
  } catch (const SimError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("bad.yaml:7:7:"), std::string::npos) << message;
    EXPECT_NE(message.find("did you mean 'thickness'"), std::string::npos) << message;
  }
  const fs::path range =
      dir.write("range.yaml", "name: r\nscene: {}\nsensors:\n  depth: {max_range: -3}\n");
  try {
    simulate(range.string(), (dir.path() / "out").string(), {});
    FAIL() << "expected SimError";
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("range.yaml:4:"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir.path() / "out"));
}

// The closed door of a noise-free variant of the default scene: its ground-truth hinge and
// bottom edges, projected with the ground-truth sensor pose, lie on depth discontinuities
// (within 1 px). The variant has no leaf clearance (gap 0): with the default 5 mm gap the jump
// lies up to 0.6 px beyond the leaf edge at this range. The latch and top edges are not checked:
// seen from the robot, the casing standing 15 mm proud of the wall really hides ~0.8 px of them.
TEST(SimDataset, GroundTruthCornersProjectOntoDepthEdges) {
  TempDir dir;
  std::string yaml = bytes(kDefault);
  yaml.replace(yaml.find("model: kinect"), 13, "model: kinect\n    noise: false");
  yaml.replace(yaml.find("inset: 0.02"), 11, "inset: 0.02\n            gap: 0");
  const fs::path file = dir.write("exact.yaml", yaml);
  SimOptions options;
  options.frames = 1;
  simulate(file.string(), (dir.path() / "out").string(), options);
  const nlohmann::json gt = nlohmann::json::parse(bytes(dir.path() / "out/groundtruth.json"));
  const Eigen::Isometry3d T_sensor_world =
      pose_of(gt["frames"][0]["sensors"]["depth"]["T_world_sensor"]).inverse();
  const cv::Mat depth =
      cv::imread((dir.path() / "out/depth/000000.png").string(), cv::IMREAD_UNCHANGED);
  const auto at = [&](int row, int column) {
    return static_cast<int>(depth.at<std::uint16_t>(row, column));
  };
  const Pinhole camera;  // the default scenario's intrinsics
  const auto corner = [&](int i) {
    const auto& c = gt["doors"][0]["corners"][static_cast<std::size_t>(i)];
    return Eigen::Vector3d(c[0].get<double>(), c[1].get<double>(), c[2].get<double>());
  };
  int checked = 0;
  for (const auto& [first, second] : {std::pair{0, 3}, std::pair{0, 1}}) {  // hinge, bottom edge
    const bool vertical_edge = second == 3;
    for (const double f : {0.3, 0.5, 0.7}) {
      Eigen::Vector2d pixel;
      ASSERT_TRUE(project(
          camera, T_sensor_world * (corner(first) + f * (corner(second) - corner(first))), pixel));
      ASSERT_TRUE(pixel.x() > 3 && pixel.x() < 636 && pixel.y() > 3 && pixel.y() < 476)
          << pixel.transpose();
      // The nearest place across the edge where depth jumps by more than 1 cm.
      double best = 1e9;
      if (vertical_edge) {
        const int row = static_cast<int>(std::lround(pixel.y()));
        for (int u = 1; u < 640; ++u)
          if (std::abs(at(row, u) - at(row, u - 1)) > 10)
            best = std::min(best, std::fabs((u - 0.5) - pixel.x()));
      } else {
        const int column = static_cast<int>(std::lround(pixel.x()));
        for (int v = 1; v < 480; ++v)
          if (std::abs(at(v, column) - at(v - 1, column)) > 10)
            best = std::min(best, std::fabs((v - 0.5) - pixel.y()));
      }
      EXPECT_LE(best, 1.0) << (vertical_edge ? "hinge" : "bottom") << " edge at "
                           << pixel.transpose();
      ++checked;
    }
  }
  EXPECT_EQ(checked, 6);
}

// Every bundled scenario parses and builds, has the ground-truth objects it is about, and its
// main sensor sees some door or doorway in the first frame.
TEST(SimScenarios, EveryBundledScenarioBuilds) {
  int count = 0;
  for (const auto& entry :
       fs::directory_iterator(std::string(LINTEL_SOURCE_DIR) + "/sim/scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    SCOPED_TRACE(entry.path().string());
    const Scenario s = load_scenario(entry.path().string());
    Scene scene;
    ASSERT_NO_THROW(build_scene(s.scene, scene));
    EXPECT_EQ(entry.path().stem().string(), s.name);
    EXPECT_FALSE(scene.doorways.empty() && scene.doors.empty() && scene.tags.empty() &&
                 s.name != "laser_door_like_wall");
  }
  EXPECT_GE(count, 20);
}

// A double door with one leaf open and one shut: the passable doorway is the open leaf's half
// (wheelchair paper, "double door with one door shut"), not the whole opening.
TEST(SimScenarios, DoubleDoorWithOneLeafShutIsPassableThroughTheOpenHalf) {
  const Scenario s = load_scenario(std::string(LINTEL_SOURCE_DIR) +
                                   "/sim/scenarios/wheelchair_table1_double_doors.yaml");
  Scene scene;
  build_scene(s.scene, scene);
  ASSERT_EQ(scene.doorways.size(), 1u);
  const DoorwayTruth& doorway = scene.doorways[0];
  // Opening y in [-0.915, 0.915]; first leaf hinged left (+y seen from the front, -x side),
  // open at 90 deg; the second, shut, leaf fills y < 0.
  EXPECT_NEAR(doorway.width, 0.915, 1e-9);
  EXPECT_NEAR(doorway.center.y(), 0.4575, 1e-9);
  EXPECT_NEAR(doorway.center.z(), 0.0, 1e-9);
  EXPECT_EQ(doorway.door, "door0");
  EXPECT_NEAR(std::abs(doorway.corners[1].y() - doorway.corners[0].y()), 0.915, 1e-9);
}

TEST(SimScenarios, TableOneGridExpandsToFifteenFramesPerCell) {
  const Scenario s = load_scenario(std::string(LINTEL_SOURCE_DIR) +
                                   "/sim/scenarios/wheelchair_table1_single_door_white_wall.yaml");
  EXPECT_EQ(s.frames, 4 * 15);
  // Cell 0 is 75 deg off the normal at 3.2 m from the doorway centre.
  const Eigen::Isometry3d T = base_pose(s.trajectory, 0, s.frames);
  const Eigen::Vector2d target(-0.06, 0.0);
  EXPECT_NEAR((T.translation().head<2>() - target).norm(), 3.2, 1e-9);
  const Eigen::Vector2d from_door = T.translation().head<2>() - target;
  EXPECT_NEAR(std::acos(-from_door.x() / from_door.norm()) * 180 / 3.14159265358979, 75, 1e-6);
  EXPECT_TRUE(base_pose(s.trajectory, 14, s.frames).isApprox(T));
  EXPECT_FALSE(base_pose(s.trajectory, 15, s.frames).isApprox(T));
}

}  // namespace
}  // namespace lintel::sim

namespace lintel::sim {
namespace {

// Camera frames get YOLO labels from the rendered object ids: stereo_close_range, frame 0, the
// leaf 2.02 m ahead of the left camera. Its box must be the projection of the leaf's corners
// (fx 400: 1 px is 5 mm at 2 m; the casing hides up to 1 px of the leaf's edges), and the
// handle box must hold the projected grasp point.
TEST(SimDataset, CameraFramesAreLabelledWithDoorAndHandleBoxes) {
  TempDir dir;
  SimOptions options;
  options.frames = 1;
  const fs::path out = dir.path() / "stereo";
  simulate(std::string(LINTEL_SOURCE_DIR) + "/sim/scenarios/stereo_close_range.yaml", out.string(),
           options);
  EXPECT_EQ(bytes(out / "labels" / "classes.txt"), "door\nhandle\n");
  std::ifstream labels(out / "labels" / "000000.txt");
  int door_class = -1, handle_class = -1;
  double door[4], handle[4];
  labels >> door_class >> door[0] >> door[1] >> door[2] >> door[3];
  labels >> handle_class >> handle[0] >> handle[1] >> handle[2] >> handle[3];
  ASSERT_EQ(door_class, 0);
  ASSERT_EQ(handle_class, 1);

  std::ifstream in(out / "groundtruth.json");
  const auto gt = nlohmann::json::parse(in);
  const Eigen::Isometry3d T_world_left =
      pose_of(gt["frames"][0]["sensors"]["left"]["T_world_sensor"]);
  auto project = [&](const nlohmann::json& p) {
    const Eigen::Vector3d c =
        T_world_left.inverse() *
        Eigen::Vector3d(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    return Eigen::Vector2d(400 * c.x() / c.z() + 319.5 + 0.5, 400 * c.y() / c.z() + 239.5 + 0.5);
  };
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (const auto& corner : gt["doors"][0]["corners"]) {
    const Eigen::Vector2d p = project(corner);
    x0 = std::min(x0, p.x());
    x1 = std::max(x1, p.x());
    y0 = std::min(y0, p.y());
    y1 = std::max(y1, p.y());
  }
  EXPECT_NEAR((door[0] - door[2] / 2) * 640, x0, 2.0);
  EXPECT_NEAR((door[0] + door[2] / 2) * 640, x1, 2.0);
  EXPECT_NEAR((door[1] - door[3] / 2) * 480, y0, 2.0);
  EXPECT_NEAR(std::min(480.0, (door[1] + door[3] / 2) * 480), std::min(480.0, y1), 2.0);
  const Eigen::Vector2d grasp = project(gt["doors"][0]["handle"]["position"]);
  EXPECT_GT(grasp.x(), (handle[0] - handle[2] / 2) * 640);
  EXPECT_LT(grasp.x(), (handle[0] + handle[2] / 2) * 640);
  EXPECT_GT(grasp.y(), (handle[1] - handle[3] / 2) * 480);
  EXPECT_LT(grasp.y(), (handle[1] + handle[3] / 2) * 480);
}

// frames[].handles_in_view (what `lintel eval --metrics handles` scores against): the stereo
// pair of stereo_close_range sees the lever 2 m ahead in frame 0; a box put halfway along the
// left camera's ray to the grasp point hides it from that camera (the right camera, 12 cm
// aside, looks past a 6 cm box there).
TEST(SimDataset, HandlesInViewAreThoseTheCameraSeesUnoccluded) {
  TempDir dir;
  SimOptions options;
  options.frames = 1;
  const std::string scenario =
      std::string(LINTEL_SOURCE_DIR) + "/sim/scenarios/stereo_close_range.yaml";
  simulate(scenario, (dir.path() / "clear").string(), options);
  std::ifstream in(dir.path() / "clear" / "groundtruth.json");
  const auto gt = nlohmann::json::parse(in);
  const auto& in_view = gt["frames"][0]["handles_in_view"];
  EXPECT_EQ(in_view["left"], nlohmann::json::array({"door0"})) << in_view.dump();
  EXPECT_EQ(in_view["right"], nlohmann::json::array({"door0"})) << in_view.dump();

  // The world is the base frame of frame 0, which stands at [0.44, 0] in the scene, unturned.
  const auto& h = gt["doors"][0]["handle"]["position"];
  const Eigen::Vector3d grasp(h[0].get<double>(), h[1].get<double>(), h[2].get<double>());
  const Eigen::Vector3d left =
      pose_of(gt["frames"][0]["sensors"]["left"]["T_world_sensor"]).translation();
  const Eigen::Vector3d mid = 0.5 * (grasp + left) + Eigen::Vector3d(0.44, 0, 0);
  std::ifstream original(scenario);
  std::string text((std::istreambuf_iterator<char>(original)), std::istreambuf_iterator<char>());
  const std::string walls = "scene:\n";
  text.replace(text.find(walls), walls.size(),
               walls + "  boxes:\n    - {id: blocker, center: [" + std::to_string(mid.x()) + ", " +
                   std::to_string(mid.y()) + ", " + std::to_string(mid.z()) +
                   "], size: [0.06, 0.06, 0.06], material: clutter}\n");
  const fs::path blocked = dir.write("blocked.yaml", text);
  simulate(blocked.string(), (dir.path() / "blocked").string(), options);
  std::ifstream in2(dir.path() / "blocked" / "groundtruth.json");
  const auto gt2 = nlohmann::json::parse(in2);
  EXPECT_EQ(gt2["frames"][0]["handles_in_view"]["left"], nlohmann::json::array())
      << gt2["frames"][0].dump();
  EXPECT_EQ(gt2["frames"][0]["handles_in_view"]["right"], nlohmann::json::array({"door0"}));
}

}  // namespace
}  // namespace lintel::sim
