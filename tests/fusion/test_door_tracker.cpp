// fusion.door_tracker (nodes/fusion/door_tracker*.cpp; Kalman thesis chapter 2 and 3.5):
// - the node refuses a camera without intrinsics and depth of the wrong size, naming them;
// - on the fixtures' ray-cast door (tests/fusion/rgbd_fixtures.hpp) seen from an approaching
//   camera, the filter converges on the leaf's size and centre, a passer-by's box is refused,
//   and when the camera turns away the target re-projects nowhere (status lost, no box);
// - end to end on the simulator's thesis scenarios through the lintel program
//   (pipelines/anymal_rgbd_kalman.yaml): final width/height within 5 cm, handle within 2 cm per
//   axis of the door frame, and the target never jumps to another door.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "graph/testing.hpp"
#include "nodes/common/types.hpp"
#include "nodes/fusion/door_tracker_core.hpp"
#include "nodes/fusion/kalman.hpp"
#include "tests/fusion/rgbd_fixtures.hpp"
#include "tests/helpers.hpp"
#include "tests/nodes/node_test_utils.hpp"

namespace lintel::fusion {
namespace {

// The fixtures' wall frame (x right along the wall, y up, z out of the wall) as a base frame of
// lintel's convention (x forward into the wall, y left, z up).
Eigen::Isometry3d T_base_wall() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = Eigen::Vector3d(0, -1, 0);
  T.linear().col(1) = Eigen::Vector3d(0, 0, 1);
  T.linear().col(2) = Eigen::Vector3d(-1, 0, 0);
  return T;
}

struct Frame {
  Depth depth;
  Camera camera;
  Boxes boxes;
  lintel::testing::RenderedDoor truth;
};

Frame render(lintel::testing::DoorScene scene) {
  Frame f;
  f.truth = lintel::testing::render_door(scene);
  f.depth = f.truth.depth;
  f.camera = f.truth.camera;
  f.camera.T_base_camera = T_base_wall() * f.truth.T_wall_camera;
  Box door = f.truth.door_box;
  door.class_name = "door";
  door.score = 0.9;
  f.boxes.push_back(door);
  if (f.truth.handle_visible) {
    Box handle = f.truth.handle_box;
    handle.class_name = "handle";
    handle.score = 0.8;
    f.boxes.push_back(handle);
  }
  return f;
}

TEST(DoorTrackerNode, RefusesUnknownCamerasAndMisSizedDepth) {
  graph::NodeHarness node(lintel::testing::node_registry(), "fusion.door_tracker");
  lintel::testing::DoorScene scene;
  Frame f = render(scene);
  node.feed("boxes", std::make_shared<const Boxes>(f.boxes));
  node.feed("depth", std::make_shared<const Depth>(f.depth));
  Camera unknown = f.camera;
  unknown.known = false;
  node.feed("camera", std::make_shared<const Camera>(unknown));
  try {
    node.run();
    FAIL() << "an unknown camera must be refused";
  } catch (const graph::NodeError& e) {
    EXPECT_NE(std::string(e.what()).find("intrinsics"), std::string::npos) << e.what();
  }
  Depth small;
  small.metres = cv::Mat(10, 10, CV_32FC1, cv::Scalar(1.0f));
  node.feed("camera", std::make_shared<const Camera>(f.camera));
  node.feed("depth", std::make_shared<const Depth>(small));
  EXPECT_THROW(node.run(), graph::NodeError);
  // Right inputs: one target door with its track, and the selected box.
  node.feed("depth", std::make_shared<const Depth>(f.depth));
  node.run();
  const auto doors = node.output<Doors>("doors");
  ASSERT_EQ(doors->size(), 1u);
  ASSERT_TRUE((*doors)[0].track);
  EXPECT_EQ((*doors)[0].track->status, "init");
  EXPECT_EQ(node.output<Boxes>("boxes")->size(), f.truth.handle_visible ? 2u : 1u);
  EXPECT_THROW(graph::NodeHarness(lintel::testing::node_registry(), "fusion.door_tracker",
                                  "{initial_roi: [10, 10, 5, 20]}"),
               graph::NodeError);
}

TEST(DoorTracker, ConvergesOnTheFixtureDoorWhileApproaching) {
  DoorTracker tracker{TrackerParams{}};
  lintel::testing::DoorScene scene;
  int updated = 0;
  Door last;
  for (int k = 0; k < 12; ++k) {
    scene.distance = 3.2 - 0.12 * k;  // 3.2 m -> 1.9 m: the whole leaf stays in view
    scene.seed = static_cast<std::uint32_t>(k + 1);
    Frame f = render(scene);
    const TrackerFrame out =
        tracker.step(f.boxes, f.depth, f.camera, Eigen::Isometry3d::Identity());
    ASSERT_TRUE(out.door) << "frame " << k << ": " << out.note;
    ASSERT_TRUE(out.door->track);
    if (out.door->track->status == "updated") ++updated;
    EXPECT_TRUE(out.door->track->gated_blocks.empty()) << "frame " << k;
    last = *out.door;
  }
  EXPECT_GE(updated, 10);
  const Frame f = render(scene);
  // Truth in the base frame (= wall frame rotated): the camera is the base's camera.
  const Eigen::Vector3d centre = f.camera.T_base_camera * f.truth.center;
  // The measurement's edge search puts each leaf edge within a couple of centimetres; filtered
  // over 12 frames the size and centre stay within the thesis's 5 cm door target.
  EXPECT_NEAR(last.width, f.truth.width, 0.05);
  EXPECT_NEAR(last.height, f.truth.height, 0.05);
  EXPECT_LT((last.center - centre).norm(), 0.05);
  EXPECT_GT(last.normal.dot(f.camera.T_base_camera.linear() * f.truth.normal),
            std::cos(3.0 * M_PI / 180));
  EXPECT_EQ(last.state, "closed");
  ASSERT_TRUE(last.handle);
  EXPECT_LT((last.handle->position - f.camera.T_base_camera * f.truth.handle).norm(), 0.04);
  // The fixture's leaf is hinged on its left as seen from the front.
  EXPECT_EQ(last.track->hinge, "left");

  // A passer-by in front of the leaf: its box is the leaf's, the depth mostly the person's.
  lintel::testing::DoorScene occluded = scene;
  occluded.occluder = lintel::testing::DoorScene::Occluder{0.0, 0.6, 0.35, 1.8};
  Frame g = render(occluded);
  g.boxes = f.boxes;
  const Door before = last;
  const TrackerFrame out = tracker.step(g.boxes, g.depth, g.camera, Eigen::Isometry3d::Identity());
  ASSERT_TRUE(out.door);
  EXPECT_LT((out.door->center - before.center).norm(), 0.02) << out.note;
  EXPECT_NEAR(out.door->width, before.width, 0.02);

  // Turned half round: the door is behind the camera, no validation box, nothing measured.
  // Turned half round on the spot: about the vertical through the camera.
  const Eigen::Vector3d at = f.camera.T_base_camera.translation();
  const Eigen::Isometry3d turned = Eigen::Translation3d(at) *
                                   Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()) *
                                   Eigen::Translation3d(-at);
  const TrackerFrame away = tracker.step({}, f.depth, f.camera, turned);
  ASSERT_TRUE(away.door);
  EXPECT_EQ(away.door->track->status, "lost");
  for (const Box& b : away.boxes) EXPECT_NE(b.class_name, "validation");
}

// ---- end to end on the simulator -------------------------------------------------------------

int run(const std::string& arguments) {
  std::string command = "cd ";
  command += LINTEL_SOURCE_DIR;
  command += " && ";
  command += LINTEL_BINARY;
  command += " ";
  command += arguments;
  command += " > /dev/null 2>&1";
  return std::system(command.c_str());
}

Eigen::Vector3d vec3(const nlohmann::json& j) {
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

Eigen::Isometry3d pose(const nlohmann::json& j) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const auto& q = j["quat_xyzw"];
  T.linear() = Eigen::Quaterniond(q[3].get<double>(), q[0].get<double>(), q[1].get<double>(),
                                  q[2].get<double>())
                   .normalized()
                   .toRotationMatrix();
  T.translation() = vec3(j["xyz"]);
  return T;
}

struct Final {
  int frames = 0, frames_with_target = 0, measurements = 0;
  double width_error = 1e9, height_error = 1e9, centre_error = 1e9, normal_error_deg = 1e9;
  double horizontal_centre_error = 1e9;                           // the centre without its height
  Eigen::Vector3d handle_error = Eigen::Vector3d::Constant(1e9);  // door frame: normal, lateral, up
  bool handle = false;
  double worst_centre_jump = 0;  // largest distance of the output target from the true target
  int updated = 0;               // frames whose track status is init or updated
  double worst_handle_jump = 0;  // largest frame-to-frame move of the handle (world)
};

// Simulates `scenario`, runs the pipeline, and scores the target of every frame against
// groundtruth.json (results are in the base frame: moved into the world with the true pose).
Final track(const std::string& scenario, const std::string& extra = "",
            const std::string& sim_extra = "") {
  lintel::testing::TempDir dir;
  const auto data = dir.path() / "data";
  Final out;
  if (run("sim sim/scenarios/" + scenario + ".yaml --out " + data.string() + " --quiet " +
          sim_extra) != 0) {
    ADD_FAILURE() << "lintel sim " << scenario << " failed";
    return out;
  }
  const auto results = dir.path() / "results.jsonl";
  // No --var labels: the pipeline's default finds the boxes in the input dataset's labels/.
  if (run("run pipelines/anymal_rgbd_kalman.yaml --input " + data.string() + " --output " +
          results.string() + " --quiet " + extra) != 0) {
    ADD_FAILURE() << "lintel run on " << scenario << " failed";
    return out;
  }
  const auto gt = nlohmann::json::parse(lintel::testing::read_text(data / "groundtruth.json"));
  const nlohmann::json* target = nullptr;
  for (const auto& d : gt["doors"])
    if (d["id"] == "door_target") target = &d;
  if (target == nullptr) {
    ADD_FAILURE() << "no door_target in " << scenario;
    return out;
  }
  const Eigen::Vector3d centre = vec3((*target)["center"]), normal = vec3((*target)["normal"]);
  const Eigen::Matrix3d D = door_rotation(normal);
  std::map<std::int64_t, Eigen::Isometry3d> poses;
  for (const auto& f : gt["frames"])
    poses[f["frame"].get<std::int64_t>()] = pose(f["T_world_base"]);
  for (const std::string& line : lintel::testing::read_lines(results)) {
    if (line.empty()) continue;
    const auto j = nlohmann::json::parse(line);
    ++out.frames;
    if (!j.contains("doors") || j["doors"].empty()) continue;
    ++out.frames_with_target;
    const Eigen::Isometry3d& T = poses.at(j["frame"].get<std::int64_t>());
    const auto& door = j["doors"][0];
    const Eigen::Vector3d c = T * vec3(door["center"]);
    const Eigen::Vector3d n = T.linear() * vec3(door["normal"]);
    out.worst_centre_jump = std::max(out.worst_centre_jump, (c - centre).norm());
    out.width_error = door["width"].get<double>() - (*target)["width"].get<double>();
    out.height_error = door["height"].get<double>() - (*target)["height"].get<double>();
    out.centre_error = (c - centre).norm();
    out.horizontal_centre_error = (c - centre).head<2>().norm();
    out.normal_error_deg = std::acos(std::min(1.0, std::abs(n.dot(normal)))) * 180 / M_PI;
    out.measurements = door["track"]["measurements"].get<int>();
    const std::string status = door["track"]["status"].get<std::string>();
    out.updated += status == "init" || status == "updated" ? 1 : 0;
    const bool had_handle = out.handle;
    const Eigen::Vector3d previous_error = out.handle_error;
    out.handle = !door["handle"].is_null() && !(*target)["handle"].is_null();
    if (out.handle) {
      out.handle_error = D.transpose() * (T * vec3(door["handle"]["position"]) -
                                          vec3((*target)["handle"]["position"]));
      if (had_handle)
        out.worst_handle_jump =
            std::max(out.worst_handle_jump, (out.handle_error - previous_error).norm());
    }
  }
  std::cout << scenario << " " << extra << ": frames " << out.frames << ", with target "
            << out.frames_with_target << ", measurements " << out.measurements << ", width error "
            << out.width_error << ", height error " << out.height_error << ", centre error "
            << out.centre_error << ", normal error " << out.normal_error_deg
            << " deg, handle error (normal, lateral, up) " << out.handle_error.transpose()
            << ", worst distance " << out.worst_centre_jump << "\n";
  return out;
}

// Targets (issue 6, thesis 3.5.2-3.5.3): width/height <= 5 cm, handle <= 2 cm per axis after
// filtering. The target is "never another door" when the output stays within 0.3 m of the true
// centre in every frame: the nearest other door's centre is 1.4 m away (interfering doors).
// `top_seen` false: the scenario's camera never sees the leaf's top edge (passer-by and turn:
// the robot stands 2.5-3 m from the door with the camera 0.8 m up), so the height and the
// centre's height are never measured (suspended, docs/fusion.md) and are not checked.
// `handle_tolerance`: 2 cm (thesis), which the diagonal view also meets since the handle is
// taken from the front of its points (1.7 cm across; docs/fusion.md, "Accuracy").
void expect_targets(const Final& f, bool top_seen = true, double handle_tolerance = 0.02) {
  EXPECT_GT(f.frames_with_target, f.frames / 2);
  EXPECT_GE(f.measurements, 5);
  EXPECT_LE(std::abs(f.width_error), 0.05);
  if (top_seen) {
    EXPECT_LE(std::abs(f.height_error), 0.05);
    EXPECT_LE(f.centre_error, 0.05);
  }
  EXPECT_LE(f.horizontal_centre_error, 0.05);
  EXPECT_LE(f.normal_error_deg, 3.0);
  ASSERT_TRUE(f.handle);
  for (int i = 0; i < 3; ++i)
    EXPECT_LE(std::abs(f.handle_error(i)), handle_tolerance) << "door-frame axis " << i;
  EXPECT_LT(f.worst_centre_jump, top_seen ? 0.3 : 0.35);
}

TEST(DoorTrackerScenario, ApproachWithIncompleteDoor) {
  expect_targets(track("thesis_approach_incomplete_door"));
}
TEST(DoorTrackerScenario, PasserBy) {
  expect_targets(track("thesis_passer_by"), /*top_seen=*/false);
}
TEST(DoorTrackerScenario, DiagonalView) {
  expect_targets(track("thesis_diagonal_view"));
}
TEST(DoorTrackerScenario, TurnAwayAndBack) {
  expect_targets(track("thesis_turn_away_and_back"), /*top_seen=*/false);
}
// Close range, hand-held phone LiDAR (docs/fusion.md, "Close range"): the door is never whole
// in view, the camera passes from 1 m to 0.15 m (the first 60 of 120 frames: 1 m to 0.58 m,
// where the lever's box is still whole). With the pipeline's defaults the track must take a
// measurement in >= 90% of the frames, end with the handle within 2 cm of the grasp point on
// each axis (thesis 3.5.3) and never move it by more than 5 cm between frames: the door is
// static, the sensor's noise (about 1 cm at 1 m) averaged over the handle's points is a few
// millimetres, so a larger move is the filter following an unobserved dimension.
TEST(DoorTrackerScenario, HandHeldPassAtALeverHandle) {
  const Final f = track("handheld_lever_pass", "", "--frames 60");
  EXPECT_GE(f.updated, 0.9 * f.frames);
  ASSERT_TRUE(f.handle);
  for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(f.handle_error(i)), 0.02) << "axis " << i;
  EXPECT_LE(f.worst_handle_jump, 0.05);
  EXPECT_LE(f.normal_error_deg, 3.0);
}

TEST(DoorTrackerScenario, InterferingDoorsNeverTakeOver) {
  expect_targets(track("thesis_interfering_doors"));
}

}  // namespace
}  // namespace lintel::fusion
