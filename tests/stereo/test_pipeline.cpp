// pipelines/atlas_stereo.yaml end to end through the lintel program: simulate a stereo
// approach from 2 m to 1.2 m (the middle of the poster's 0.3-2 m range), run the pipeline,
// score with lintel eval: the door is found with width error <= 5 cm and no false doors.
#include <gtest/gtest.h>

#include <cstdlib>
#include <nlohmann/json.hpp>

#include "tests/helpers.hpp"

namespace lintel::stereo {
namespace {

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

TEST(AtlasStereoPipeline, FindsTheDoorAtOneToTwoMetresWithinFiveCentimetresOfWidth) {
  lintel::testing::TempDir dir;
  // stereo_close_range's door and rig, the approach cut to 2.0 -> 1.2 m in 8 frames.
  const auto scenario = dir.write("stereo_mid.yaml", R"(name: stereo_mid
frames: 8
rate_hz: 10
scene:
  walls:
    - id: wall
      start: [2.5, -4.0]
      end: [2.5, 4.0]
      height: 2.6
      openings:
        - id: doorway0
          offset: 3.55
          width: 0.9
          casing: {width: 0.07, depth: 0.015}
          door: {id: door0, hinge: left, inset: 0.02, handle: {type: lever, height: 1.0}}
sensors:
  stereo:
    mount: {xyz: [0.0, 0.06, 1.0], rpy_deg: [-90, 0, -90]}
    intrinsics: {width: 640, height: 480, fx: 400, fy: 400, cx: 319.5, cy: 239.5}
    baseline: 0.12
trajectory: {type: approach, from: [0.5, 0.0], to: [1.3, 0.0]}
)");
  const auto dataset = dir.path() / "scene";
  ASSERT_EQ(run("sim " + scenario.string() + " --out " + dataset.string() + " --seed 2 --quiet"),
            0);
  const auto results = dir.path() / "scene.jsonl";
  // A 3-of-8 vote so that most of the 8 frames can report (the pipeline's default is 5 of 10).
  ASSERT_EQ(run("run pipelines/atlas_stereo.yaml --input " + dataset.string() + " --output " +
                results.string() + " --var min_votes=3 --quiet"),
            0);
  const auto report = dir.path() / "report";
  ASSERT_EQ(run("eval --gt " + dataset.string() + " --pred " + results.string() +
                " --metrics doors --report " + report.string()),
            0);
  const auto json = nlohmann::json::parse(lintel::testing::read_text(report / "report.json"));
  const auto& doors = json["doors"];
  EXPECT_EQ(doors["total"]["scans"], 8);
  EXPECT_GE(doors["total"]["door_found"].get<int>(), 5);  // frames 0-1 cannot have 3 votes yet
  EXPECT_EQ(doors["false_doors"], 0);
  int checked = 0;
  for (const auto& obs : doors["observations"]) {
    if (!obs["found"].get<bool>()) continue;
    EXPECT_LE(std::abs(obs["width_error_m"].get<double>()), 0.05) << "frame " << obs["frame"];
    EXPECT_LE(obs["normal_error_deg"].get<double>(), 5.0) << "frame " << obs["frame"];
    EXPECT_GE(obs["distance_m"].get<double>(), 1.0);
    EXPECT_LE(obs["distance_m"].get<double>(), 2.1);
    ++checked;
  }
  EXPECT_GE(checked, 5);
}

}  // namespace
}  // namespace lintel::stereo
