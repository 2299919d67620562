// End to end on the simulator: `lintel sim` writes the thesis's scenario 1 (an approach to a
// closed, inset door with casing, time-of-flight depth, sim/scenarios/
// thesis_approach_incomplete_door.yaml) with 12 frames; io.rgbd_source reads it, the test feeds
// each frame's YOLO labels (door = 0, handle = 1; the target's box is the one containing the
// true centre's projection) to fusion.measure_door, and the world-frame door is compared with
// groundtruth.json. The target is width and height within 5 cm for closed doors; the
// leaf-edge search gets ~1 cm (docs/fusion.md, "Accuracy"), so 3 cm per complete frame is asserted.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "graph/testing.hpp"
#include "nodes/common/image_types.hpp"
#include "nodes/common/results.hpp"
#include "nodes/common/types.hpp"
#include "tests/nodes/node_test_utils.hpp"

namespace lintel {
namespace {

using testing::node_registry;
using testing::TempDir;

Eigen::Vector3d vec3(const nlohmann::json& j) {
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

Boxes read_labels(const std::filesystem::path& file, int width, int height) {
  Boxes boxes;
  std::ifstream in(file);
  int cls = 0;
  double cx = 0, cy = 0, w = 0, h = 0;
  while (in >> cls >> cx >> cy >> w >> h) {
    Box b;
    b.class_name = cls == 0 ? "door" : "handle";
    b.x0 = (cx - w / 2) * width, b.x1 = (cx + w / 2) * width;
    b.y0 = (cy - h / 2) * height, b.y1 = (cy + h / 2) * height;
    b.score = 1.0;
    boxes.push_back(b);
  }
  return boxes;
}

TEST(FusionSim, ApproachScenarioMeasurement) {
  TempDir dir;
  const auto data = dir.path() / "approach";
  std::string command = "cd ";
  command += LINTEL_SOURCE_DIR;
  command += " && ";
  command += LINTEL_BINARY;
  // LINTEL_FUSION_SIM_FRAMES=60 runs the whole scenario (docs/fusion.md, "Accuracy").
  const char* frames_env = std::getenv("LINTEL_FUSION_SIM_FRAMES");
  const int scenario_frames = frames_env != nullptr ? std::max(2, std::atoi(frames_env)) : 12;
  command += " sim sim/scenarios/thesis_approach_incomplete_door.yaml --quiet --frames ";
  command += std::to_string(scenario_frames);
  command += " --out ";
  command += data.string();
  command += " > /dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;

  std::ifstream gt_file(data / "groundtruth.json");
  const nlohmann::json gt = nlohmann::json::parse(gt_file);
  const nlohmann::json* door = nullptr;
  for (const auto& d : gt["doors"])
    if (d["id"] == "door_target") door = &d;
  ASSERT_NE(door, nullptr);
  const Eigen::Vector3d centre = vec3((*door)["center"]), normal = vec3((*door)["normal"]);
  const double width = (*door)["width"], height = (*door)["height"];

  graph::SourceHarness source(node_registry(), "io.rgbd_source",
                              "{path: " + testing::quoted(data) + "}");
  graph::NodeHarness measure(node_registry(), "fusion.measure_door", "{}");
  int complete = 0, frames = 0;
  double sum_width = 0, sum_height = 0, sum_centre = 0;
  while (source.next()) {
    const auto camera = source.output<Camera>("camera");
    const auto pose = source.output<Pose>("T_world_base");
    const Eigen::Isometry3d T_world_camera = pose->T * camera->T_base_camera;
    const std::string stem = std::filesystem::path(source.frame().source).stem().string();
    Boxes all = read_labels(data / "labels" / (stem + ".txt"), camera->width, camera->height);
    // Only the target's door box (the interfering doors are the tracker's problem).
    const auto pixel = project(*camera, T_world_camera.inverse() * centre);
    ASSERT_TRUE(pixel.has_value());
    Boxes boxes;
    for (const Box& b : all)
      if (b.class_name == "handle" || (pixel->x() >= b.x0 && pixel->x() <= b.x1))
        boxes.push_back(b);
    measure.feed("depth", source.output<Depth>("depth"));
    measure.feed("camera", camera);
    measure.feed("boxes", std::make_shared<const Boxes>(boxes));
    measure.feed("T_world_base", pose);
    measure.run();
    const auto doors = measure.output<Doors>("doors");
    ASSERT_EQ(doors->size(), 1u) << "frame " << frames;
    const Door& d = doors->front();
    ++frames;
    // From the true corners: whether the leaf's sides (and its top and bottom) are in view.
    bool sides_in_view = true, in_view = true;
    for (const auto& c : (*door)["corners"]) {
      const auto p = project(*camera, T_world_camera.inverse() * vec3(c));
      sides_in_view = sides_in_view && p && p->x() > 3 && p->x() < camera->width - 3;
      in_view = in_view && p && p->x() > 3 && p->y() > 3 && p->x() < camera->width - 3 &&
                p->y() < camera->height - 3;
    }
    std::cout << "frame " << frames - 1 << " width " << d.width - width << " height "
              << d.height - height << " centre " << (d.center - centre).norm()
              << (in_view ? "" : " (incomplete)") << "\n";
    EXPECT_GT(d.normal.dot(normal), std::cos(2.0 * M_PI / 180.0)) << "frame " << frames - 1;
    if (sides_in_view) {
      EXPECT_NEAR(d.width, width, 0.03) << "frame " << frames - 1;
    }
    if (!in_view) continue;
    ++complete;
    sum_width += std::abs(d.width - width), sum_height += std::abs(d.height - height);
    sum_centre += (d.center - centre).norm();
    EXPECT_NEAR(d.height, height, 0.03) << "frame " << frames - 1;
    EXPECT_LT((d.center - centre).norm(), 0.04) << "frame " << frames - 1;
  }
  EXPECT_EQ(frames, scenario_frames);
  if (complete > 0)
    std::cout << complete << " complete frames of " << frames << ": mean abs width error "
              << sum_width / complete << " m, height " << sum_height / complete << " m, centre "
              << sum_centre / complete << " m\n";
  EXPECT_GE(complete, 3);
}

}  // namespace
}  // namespace lintel
