// The lintel program end to end: exit codes, error messages, results files.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/helpers.hpp"

namespace lintel::testing {
namespace {

namespace fs = std::filesystem;

struct CliResult {
  int code = -1;
  std::string out;
  std::string err;
};

CliResult lintel(const TempDir& dir, const std::string& args) {
  const fs::path out = dir.path() / "stdout.txt";
  const fs::path err = dir.path() / "stderr.txt";
  const std::string command = std::string("cd ") + LINTEL_SOURCE_DIR + " && " + LINTEL_BINARY +
                              " " + args + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(command.c_str());
  CliResult result;
  result.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = read_text(out);
  result.err = read_text(err);
  return result;
}

// An ASCII PCD of `points` x y z intensity rows.
std::string pcd(const std::vector<std::array<float, 4>>& points) {
  std::string text =
      "VERSION .7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n";
  text += "WIDTH " + std::to_string(points.size()) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n";
  text += "POINTS " + std::to_string(points.size()) + "\nDATA ascii\n";
  for (const auto& p : points) {
    text += std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + " " +
            std::to_string(p[3]) + "\n";
  }
  return text;
}

std::vector<nlohmann::json> read_jsonl(const fs::path& path) {
  std::vector<nlohmann::json> lines;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

const std::string kTransformOnly = R"(version: 1
source: {id: input, type: io.pcd_source, params: {point_type: xyzi}}
nodes:
  - id: to_base
    type: cloud.transform
    inputs: {cloud: input.cloud, transform: input.T_base_sensor}
outputs:
  cloud: to_base.cloud
)";

TEST(Cli, ValidateReportsThreeMistakesWithLineNumbersAndExits2) {
  TempDir dir;
  const std::string file = dir.write("bad.yaml", R"(version: 1
source: {id: input, type: io.pcd_source}
nodes:
  - id: crop
    type: cloud.crop_bx
    params: {min: [0, 0, 0], max: [1, 1, 1]}
    inputs: {cloud: input.cloud}
  - id: voxel
    type: cloud.voxel_downsample
    params: {leaf: 0.05}
    inputs: {cloud: input.cloud}
  - id: move
    type: cloud.transform
    inputs: {cloud: voxel.cloud, transform: input.cloud}
)");
  const auto result = lintel(dir, "validate " + file);
  EXPECT_EQ(result.code, 2);
  EXPECT_NE(result.err.find("bad.yaml:5:11: error: unknown node type 'cloud.crop_bx' (did you mean "
                            "'cloud.crop_box'?)"),
            std::string::npos)
      << result.err;
  EXPECT_NE(result.err.find("bad.yaml:10:14: error: unknown parameter 'leaf' for node 'voxel'"),
            std::string::npos)
      << result.err;
  EXPECT_NE(result.err.find("bad.yaml:14:45: error: port type mismatch: input.cloud (CloudXYZ) "
                            "cannot feed move.transform (Pose)"),
            std::string::npos)
      << result.err;
}

TEST(Cli, ValidateAcceptsTheBundledPipelines) {
  TempDir dir;
  for (const char* pipeline : {"pipelines/cloud_preprocess.yaml"}) {
    const auto result = lintel(dir, std::string("validate ") + pipeline);
    EXPECT_EQ(result.code, 0) << pipeline << "\n" << result.err;
  }
  const auto result =
      lintel(dir, "validate pipelines/cloud_preprocess.yaml --robot example_tilting_laser");
  EXPECT_EQ(result.code, 0) << result.err;
}

TEST(Cli, RunOnTheBundledDatasetWritesOneLinePerFrame) {
  TempDir dir;
  const fs::path output = dir.path() / "out" / "results.jsonl";
  const auto result =
      lintel(dir, "run pipelines/cloud_preprocess.yaml --input examples/doorway_scan --output " +
                      output.string() + " --quiet");
  ASSERT_EQ(result.code, 0) << result.err;
  EXPECT_FALSE(fs::exists(output.string() + ".partial"));
  const auto lines = read_jsonl(output);
  ASSERT_EQ(lines.size(), 3u);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    EXPECT_EQ(lines[i]["frame"], i);
    EXPECT_TRUE(lines[i]["doors"].is_array());
    EXPECT_TRUE(lines[i]["doorways"].is_array());
    EXPECT_GT(lines[i]["cloud"]["points"].get<int>(), 100);
    // The crop box keeps z in [0.02, 2.5] m of the base frame.
    EXPECT_GE(lines[i]["cloud"]["min"][2].get<double>(), 0.02 - 1e-6);
    EXPECT_LE(lines[i]["cloud"]["max"][2].get<double>(), 2.5 + 1e-6);
  }
  EXPECT_NE(lines[0]["source"].get<std::string>().find("000000.pcd"), std::string::npos);
  EXPECT_NE(result.out.find("\"frame\":0"), std::string::npos) << result.out;
}

TEST(Cli, SameResultsWithOneAndTwoThreads) {
  TempDir dir;
  std::vector<std::string> texts;
  for (int threads : {1, 2}) {
    const fs::path output = dir.path() / ("threads" + std::to_string(threads) + ".jsonl");
    const auto result =
        lintel(dir, "run pipelines/cloud_preprocess.yaml --input examples/doorway_scan --output " +
                        output.string() + " --quiet --max-in-flight 3 --threads " +
                        std::to_string(threads));
    ASSERT_EQ(result.code, 0) << result.err;
    texts.push_back(read_text(output));
  }
  EXPECT_FALSE(texts[0].empty());
  EXPECT_EQ(texts[0], texts[1]);
}

TEST(Cli, RobotProfileAndSensorPoseMoveABarePcdIntoTheBaseFrame) {
  TempDir dir;
  const std::string cloud = dir.write("scan.pcd", pcd({{1, 0, 0, 10}, {2, 0, 0.5f, 20}}));
  const std::string pipeline = dir.write("transform.yaml", kTransformOnly);
  auto min_z = [&](const std::string& extra) {
    const fs::path output = dir.path() / "r.jsonl";
    const auto result = lintel(dir, "run " + pipeline + " --input " + cloud + " --output " +
                                        output.string() + " --quiet " + extra);
    EXPECT_EQ(result.code, 0) << result.err;
    return read_jsonl(output).at(0)["cloud"]["min"][2].get<double>();
  };
  const std::string robot =
      dir.write("robots/laser_bot.yaml",
                "robot: laser_bot\nsensors:\n  laser: {xyz: [0, 0, 1.2], rpy_deg: [0, 0, 0]}\n");
  EXPECT_NEAR(min_z(""), 0.0, 1e-6);  // bare PCD: already in the base frame
  EXPECT_NEAR(min_z("--robot " + robot), 1.2, 1e-6);
  EXPECT_NEAR(min_z("--robot laser_bot"), 1.2, 1e-6);  // found beside the pipeline
  EXPECT_NEAR(min_z("--robot laser_bot --sensor-pose 0,0,0.5,0,0,0"), 0.5, 1e-6);
}

TEST(Cli, OneCorruptFileFailsOnlyItsFrameAndExits1) {
  TempDir dir;
  dir.write("scans/a.pcd", pcd({{1, 0, 1, 1}}));
  dir.write("scans/b.pcd", "VERSION .7\nFIELDS x y z\nthis is not a pcd file\n");
  dir.write("scans/c.pcd", pcd({{2, 0, 1, 1}, {3, 0, 1, 1}}));
  const std::string pipeline = dir.write("transform.yaml", kTransformOnly);
  const fs::path output = dir.path() / "r.jsonl";
  const auto result =
      lintel(dir, "run " + pipeline + " --input " + (dir.path() / "scans").string() + " --output " +
                      output.string() + " --quiet");
  EXPECT_EQ(result.code, 1);
  EXPECT_NE(result.err.find("b.pcd"), std::string::npos) << result.err;
  const auto lines = read_jsonl(output);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0]["cloud"]["points"], 1);
  EXPECT_TRUE(lines[1].contains("error"));
  EXPECT_FALSE(lines[1].contains("doors"));
  EXPECT_EQ(lines[2]["cloud"]["points"], 2);
}

TEST(Cli, AbortLeavesOnlyAPartialFile) {
  TempDir dir;
  dir.write("scans/a.pcd", pcd({{1, 0, 1, 1}}));
  dir.write("scans/b.pcd", "garbage");
  const std::string pipeline = dir.write("transform.yaml", kTransformOnly);
  const fs::path output = dir.path() / "r.jsonl";
  const auto result =
      lintel(dir, "run " + pipeline + " --input " + (dir.path() / "scans").string() + " --output " +
                      output.string() + " --quiet --on-error abort");
  EXPECT_EQ(result.code, 1);
  EXPECT_FALSE(fs::exists(output));
  EXPECT_TRUE(fs::exists(output.string() + ".partial"));
  EXPECT_NE(result.err.find("aborted"), std::string::npos) << result.err;
}

TEST(Cli, ConfigurationMistakesExit2WithAClearMessage) {
  TempDir dir;
  const fs::path output = dir.path() / "r.jsonl";
  auto run = [&](const std::string& args) {
    return lintel(dir,
                  "run pipelines/cloud_preprocess.yaml --output " + output.string() + " " + args);
  };
  auto missing = run("--input /nonexistent/scan.pcd");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("/nonexistent/scan.pcd"), std::string::npos) << missing.err;

  auto bad_set = run("--input examples/doorway_scan --set voxel.leaf=0.1");
  EXPECT_EQ(bad_set.code, 2);
  EXPECT_NE(bad_set.err.find("--set voxel.leaf=0.1: error: unknown parameter 'leaf' for node "
                             "'voxel' (cloud.voxel_downsample) (did you mean 'leaf_m'?)"),
            std::string::npos)
      << bad_set.err;

  auto bad_range = run("--input examples/doorway_scan --set voxel.leaf_m=-1");
  EXPECT_EQ(bad_range.code, 2);
  EXPECT_NE(bad_range.err.find("out of range"), std::string::npos) << bad_range.err;

  auto bad_pose = run("--input examples/doorway_scan --sensor-pose 1,2,x");
  EXPECT_EQ(bad_pose.code, 2);
  EXPECT_NE(bad_pose.err.find("--sensor-pose: error: 'x' is not a number"), std::string::npos)
      << bad_pose.err;

  auto no_robot = run("--input examples/doorway_scan --robot no_such_robot");
  EXPECT_EQ(no_robot.code, 2);
  EXPECT_NE(no_robot.err.find("no robot profile 'no_such_robot.yaml'"), std::string::npos)
      << no_robot.err;

  auto no_output = lintel(dir, "run pipelines/cloud_preprocess.yaml --input examples/doorway_scan");
  EXPECT_EQ(no_output.code, 2);
  EXPECT_NE(no_output.err.find("--output FILE"), std::string::npos) << no_output.err;

  auto usage = lintel(dir, "run --bogus-flag");
  EXPECT_EQ(usage.code, 2);
  EXPECT_EQ(lintel(dir, "frobnicate").code, 2);
  EXPECT_FALSE(fs::exists(output));
}

TEST(Cli, SimulateRunAndEvaluateTheDefaultScenario) {
  TempDir dir;
  const fs::path dataset = dir.path() / "scene";
  const auto sim = lintel(dir, "sim sim/scenarios/default.yaml --out " + dataset.string() +
                                   " --frames 3 --seed 5 --quiet");
  ASSERT_EQ(sim.code, 0) << sim.err;
  EXPECT_TRUE(fs::exists(dataset / "groundtruth.json"));
  EXPECT_FALSE(fs::exists(dataset.string() + ".partial"));
  const fs::path results = dir.path() / "scene.jsonl";
  const auto run = lintel(dir, "run pipelines/cloud_preprocess.yaml --input " + dataset.string() +
                                   " --output " + results.string() + " --quiet");
  ASSERT_EQ(run.code, 0) << run.err;
  const auto lines = read_jsonl(results);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0]["source"], "cloud/000000.pcd");
  // The depth camera sees the corridor wall 4 m ahead, so cropped points exist.
  EXPECT_GT(lines[0]["cloud"]["points"].get<int>(), 1000);
  const auto eval = lintel(dir, "eval --gt " + dataset.string() + " --pred " + results.string() +
                                    " --report " + (dir.path() / "report").string());
  ASSERT_EQ(eval.code, 0) << eval.err;
  EXPECT_NE(eval.out.find("## Doorways (wheelchair paper, Table I)"), std::string::npos)
      << eval.out;
  EXPECT_TRUE(fs::exists(dir.path() / "report" / "report.md"));
  EXPECT_TRUE(fs::exists(dir.path() / "report" / "report.json"));
}

// The detector pipelines end to end on simulated scenes, against the issue's targets on a
// subset of the accuracy grids (docs/accuracy.md has the whole grids).
nlohmann::json sim_run_eval(const TempDir& dir, const std::string& scenario,
                            const std::string& pipeline, const std::string& metrics,
                            const std::string& frames) {
  const fs::path dataset = dir.path() / "scene";
  const auto sim = lintel(dir, "sim " + scenario + " --out " + dataset.string() + " --frames " +
                                   frames + " --seed 3 --quiet");
  EXPECT_EQ(sim.code, 0) << sim.err;
  const fs::path results = dir.path() / "scene.jsonl";
  const auto run = lintel(dir, "run " + pipeline + " --input " + dataset.string() + " --output " +
                                   results.string() + " --quiet");
  EXPECT_EQ(run.code, 0) << run.err;
  const fs::path report = dir.path() / "report";
  const auto eval = lintel(dir, "eval --gt " + dataset.string() + " --pred " + results.string() +
                                    " --metrics " + metrics + " --report " + report.string());
  EXPECT_EQ(eval.code, 0) << eval.err;
  return nlohmann::json::parse(read_text(report / "report.json"));
}

// Laser paper: door found in >= 95 % of scans, handle within the caging tolerance in >= 95 %
// of scans whose handle got >= 10 returns. The flush door in a casing (the paper's own failure
// case, Table I bottom row) from 0, +-30 deg at 2 m and 0 deg at 3 m: all four must pass.
TEST(Cli, LaserPipelineFindsTheFlushDoorAndItsHandle) {
  TempDir dir;
  const auto report = sim_run_eval(dir, "sim/scenarios/laser_flush_door_casing.yaml",
                                   "pipelines/pr2_tilting_laser.yaml", "doors", "4");
  const auto& total = report["doors"]["total"];
  EXPECT_EQ(total["scans"], 4);
  EXPECT_EQ(total["door_found"], 4);
  EXPECT_EQ(total["well_hit_handle_within_tolerance"], total["well_hit_handle"]);
  EXPECT_GE(total["well_hit_handle"].get<int>(), 3);
  EXPECT_EQ(report["doors"]["false_doors"], 0);
}

// Wheelchair paper: >= 80 % of the doorways at 75 deg offset (the first cell of the white-wall
// row is 75 deg at 3.2 m, 15 frames), no false positives.
TEST(Cli, WheelchairPipelineFindsTheDoorwayAtSeventyFiveDegrees) {
  TempDir dir;
  const auto report =
      sim_run_eval(dir, "sim/scenarios/wheelchair_table1_single_door_white_wall.yaml",
                   "pipelines/wheelchair_kinect.yaml", "doorways", "15");
  const auto& total = report["doorways"]["total"];
  EXPECT_EQ(total["observations"], 15);
  EXPECT_GE(total["true_positives"].get<int>(), 12);
  EXPECT_EQ(total["false_positives"], 0);
}

TEST(Cli, DataCommandsRejectBadInputWithExit2) {
  TempDir dir;
  const std::string scenario = dir.write("bad.yaml", "name: bad\nframez: 3\n");
  const auto sim = lintel(dir, "sim " + scenario + " --out " + (dir.path() / "x").string());
  EXPECT_EQ(sim.code, 2);
  EXPECT_NE(sim.err.find("bad.yaml:2:1"), std::string::npos) << sim.err;
  const auto eval = lintel(dir, "eval --gt examples/doorway_scan --pred /nonexistent.jsonl");
  EXPECT_EQ(eval.code, 2);
  EXPECT_NE(eval.err.find("/nonexistent.jsonl"), std::string::npos) << eval.err;
  const auto unpaired = lintel(dir,
                               "eval --gt examples/doorway_scan --gt examples/doorway_scan "
                               "--pred a.jsonl");
  EXPECT_EQ(unpaired.code, 2);
  EXPECT_NE(unpaired.err.find("2 --gt but 1 --pred"), std::string::npos) << unpaired.err;
  const auto convert =
      lintel(dir, "convert depth " + dir.path().string() + " --out " + (dir.path() / "y").string());
  EXPECT_EQ(convert.code, 2);
  EXPECT_NE(convert.err.find("--intrinsics"), std::string::npos) << convert.err;
}

TEST(Cli, GraphWritesDotWithPortTypes) {
  TempDir dir;
  const auto result = lintel(dir, "graph pipelines/cloud_preprocess.yaml");
  ASSERT_EQ(result.code, 0) << result.err;
  EXPECT_NE(result.out.find("digraph"), std::string::npos);
  EXPECT_NE(
      result.out.find("\"input\" -> \"to_base\" [label=\"T_base_sensor -> transform : Pose\"]"),
      std::string::npos)
      << result.out;
  EXPECT_NE(result.out.find("\"crop\" -> \"voxel\" [label=\"cloud -> cloud : CloudXYZ\"]"),
            std::string::npos)
      << result.out;
}

TEST(Cli, NodesListsEveryTypeAndVersionAndHelpWork) {
  TempDir dir;
  const auto list = lintel(dir, "nodes");
  EXPECT_EQ(list.code, 0);
  for (const char* type : {"io.pcd_source", "io.dataset_source", "io.jsonl_sink", "cloud.crop_box",
                           "cloud.voxel_downsample", "cloud.transform", "probe.throw_after"})
    EXPECT_NE(list.out.find(type), std::string::npos) << type;
  const auto version = lintel(dir, "--version");
  EXPECT_EQ(version.code, 0);
  EXPECT_NE(version.out.find("lintel 0."), std::string::npos);
  for (const char* command : {"run", "validate", "graph", "nodes", "sim", "eval", "convert"}) {
    const auto help = lintel(dir, std::string(command) + " --help");
    EXPECT_EQ(help.code, 0) << command;
    EXPECT_NE(help.out.find("Usage"), std::string::npos) << command;
  }
}

TEST(Cli, NodeReferenceInDocsIsCurrent) {
  TempDir dir;
  const auto result = lintel(dir, "nodes --markdown");
  ASSERT_EQ(result.code, 0);
  EXPECT_EQ(result.out, read_text(fs::path(LINTEL_SOURCE_DIR) / "docs" / "nodes.md"))
      << "docs/nodes.md is stale: run ./build/lintel nodes --markdown -o docs/nodes.md";
}

}  // namespace
}  // namespace lintel::testing
