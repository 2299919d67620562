// Bad input through the lintel program (docs/robustness.md, "Bad input"): every case must end
// with a clear message naming what and where, a non-zero exit code where something failed, no
// crash (the exit status is checked to be a normal exit, not a signal), and no results file
// that looks complete when the run was not.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tests/helpers.hpp"

namespace lintel::testing {
namespace {

namespace fs = std::filesystem;

struct CliResult {
  bool exited = false;  // false: killed by a signal (a crash)
  int code = -1;
  std::string err;
};

CliResult lintel(const TempDir& dir, const std::string& args) {
  const fs::path err = dir.path() / "stderr.txt";
  const std::string command = std::string("cd ") + LINTEL_SOURCE_DIR + " && " + LINTEL_BINARY +
                              " " + args + " >/dev/null 2>" + err.string();
  const int status = std::system(command.c_str());
  CliResult result;
  // std::system runs a shell: a child killed by a signal shows up as exit code 128 + signal.
  result.exited = WIFEXITED(status) && WEXITSTATUS(status) < 128;
  result.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.err = read_text(err);
  return result;
}

std::string pcd_xyzi(const std::vector<std::array<float, 4>>& points) {
  std::string text = "VERSION .7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\n";
  text += "COUNT 1 1 1 1\nWIDTH " + std::to_string(points.size()) + "\nHEIGHT 1\n";
  text += "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(points.size()) + "\nDATA ascii\n";
  for (const auto& p : points) {
    for (int k = 0; k < 4; ++k) {
      text += std::isnan(p[k]) ? std::string("nan") : std::to_string(p[k]);
      text += k < 3 ? " " : "\n";
    }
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

// A wall of points 2 m ahead (x = 2), 1 cm apart: something real for the pipelines to chew.
std::vector<std::array<float, 4>> wall() {
  std::vector<std::array<float, 4>> points;
  for (int iy = -50; iy <= 50; ++iy)
    for (int iz = 5; iz <= 200; iz += 2)
      points.push_back(
          {2.0f, 0.02f * static_cast<float>(iy), 0.01f * static_cast<float>(iz), 1.0f});
  return points;
}

const float kNaN = std::numeric_limits<float>::quiet_NaN();

struct CloudCase {
  std::string name;
  std::vector<std::array<float, 4>> points;
};

std::vector<CloudCase> bad_clouds() {
  std::vector<CloudCase> cases;
  cases.push_back({"empty", {}});
  cases.push_back({"all_nan", std::vector<std::array<float, 4>>(500, {kNaN, kNaN, kNaN, kNaN})});
  auto huge = wall();
  for (std::size_t i = 0; i < huge.size(); i += 3) huge[i] = {1e30f, -1e30f, 1e30f, 1.0f};
  cases.push_back({"huge_coordinates", huge});
  cases.push_back({"all_huge", std::vector<std::array<float, 4>>(200, {1e30f, 1e30f, -1e30f, 1})});
  cases.push_back({"single_point", {{2.0f, 0.0f, 1.0f, 1.0f}}});
  return cases;
}

// The main cloud pipelines on empty, all-NaN, huge-coordinate and single-point clouds: each
// run must finish (exit 0) with one results line for the frame, or fail that frame with a
// message naming the node and the frame (exit 1). Never a crash or a hang.
TEST(BadClouds, MainPipelinesSurviveDegenerateClouds) {
  for (const std::string pipeline :
       {"pipelines/cloud_preprocess.yaml", "pipelines/wheelchair_kinect.yaml",
        "pipelines/pr2_tilting_laser.yaml"}) {
    for (const auto& c : bad_clouds()) {
      TempDir dir;
      const fs::path cloud = dir.write(c.name + ".pcd", pcd_xyzi(c.points));
      const fs::path out = dir.path() / "results.jsonl";
      const auto r = lintel(dir, "run " + pipeline + " -q --input " + cloud.string() +
                                     " --output " + out.string() + " --sensor-pose 0,0,0,0,0,0");
      SCOPED_TRACE(pipeline + " on " + c.name + ": " + r.err);
      ASSERT_TRUE(r.exited);
      ASSERT_TRUE(r.code == 0 || r.code == 1);
      ASSERT_TRUE(fs::exists(out));  // on_error: skip, so the run completes
      const auto lines = read_jsonl(out);
      ASSERT_EQ(lines.size(), 1u);
      EXPECT_EQ(lines[0]["frame"], 0);
      if (r.code == 0) {
        EXPECT_FALSE(lines[0].contains("error"));
      } else {
        ASSERT_TRUE(lines[0].contains("error"));
        EXPECT_NE(r.err.find("lintel: frame 0"), std::string::npos);
        EXPECT_NE(r.err.find("node '"), std::string::npos);
      }
    }
  }
}

TEST(BadFiles, TruncatedPcdFailsItsFrameNamingTheFile) {
  TempDir dir;
  const std::string full = pcd_xyzi(wall());
  dir.write("scans/000000.pcd", full);
  dir.write("scans/000001.pcd", full.substr(0, full.size() / 2));
  dir.write("scans/000002.pcd", full);
  const fs::path out = dir.path() / "results.jsonl";
  const auto r = lintel(dir, "run pipelines/cloud_preprocess.yaml -q --input " +
                                 (dir.path() / "scans").string() + " --output " + out.string());
  ASSERT_TRUE(r.exited);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("000001.pcd"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("lintel: frame 1"), std::string::npos) << r.err;
  const auto lines = read_jsonl(out);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_FALSE(lines[0].contains("error"));
  ASSERT_TRUE(lines[1].contains("error"));
  EXPECT_NE(lines[1]["error"].get<std::string>().find("000001.pcd"), std::string::npos);
  EXPECT_FALSE(lines[2].contains("error"));
}

TEST(BadFiles, AbortedRunLeavesOnlyPartialResultsEvenOverAnOldCompleteFile) {
  TempDir dir;
  const std::string full = pcd_xyzi(wall());
  dir.write("scans/000000.pcd", full);
  dir.write("scans/000001.pcd", full.substr(0, 200));
  const fs::path out = dir.path() / "results.jsonl";
  // A complete results file from an earlier run of the same command.
  dir.write("results.jsonl", "{\"frame\": 0}\n");
  const auto r = lintel(dir, "run pipelines/cloud_preprocess.yaml -q --on-error abort --input " +
                                 (dir.path() / "scans").string() + " --output " + out.string());
  ASSERT_TRUE(r.exited);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("000001.pcd"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("incomplete results left in " + out.string() + ".partial"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out)) << "a results file that looks complete was left behind";
  EXPECT_TRUE(fs::exists(out.string() + ".partial"));
}

TEST(BadFiles, NotAPcdAndMissingFileAreFrameErrors) {
  TempDir dir;
  dir.write("scans/000000.pcd", "this is a text file\nwith two lines\n");
  const fs::path out = dir.path() / "results.jsonl";
  const auto r = lintel(dir, "run pipelines/cloud_preprocess.yaml -q --input " +
                                 (dir.path() / "scans").string() + " --output " + out.string());
  ASSERT_TRUE(r.exited);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("000000.pcd:1: not a PCD file"), std::string::npos) << r.err;
  const auto missing =
      lintel(dir, "run pipelines/cloud_preprocess.yaml -q --input " +
                      (dir.path() / "nothing.pcd").string() + " --output " + out.string());
  ASSERT_TRUE(missing.exited);
  EXPECT_EQ(missing.code, 2) << missing.err;  // configuration: the input does not exist
  EXPECT_NE(missing.err.find("nothing.pcd"), std::string::npos) << missing.err;
}

// A colour dataset of `frames` PNG frames (640x480 intrinsics) written with OpenCV.
void write_color_dataset(const TempDir& dir, const std::string& name, int frames,
                         const std::string& intrinsics, cv::Size image_size = {640, 480}) {
  std::string sensor = "format: lintel-dataset\nversion: 1\nsensors:\n  color:\n";
  sensor += "    frame: camera_color_optical\n";
  sensor += "    T_base_sensor: {xyz: [0, 0, 1], rpy_deg: [-90, 0, -90]}\n";
  sensor += "    intrinsics: " + intrinsics + "\n";
  dir.write(name + "/sensor.yaml", sensor);
  std::string csv = "frame,t,cloud,depth,color,left,right\n";
  fs::create_directories(dir.path() / name / "color");
  for (int i = 0; i < frames; ++i) {
    const std::string file = "color/00000" + std::to_string(i) + ".png";
    csv += std::to_string(i) + "," + std::to_string(0.1 * i) + ",,," + file + ",,\n";
    cv::Mat image(image_size, CV_8UC3, cv::Scalar(90, 120, 150));
    cv::rectangle(image, {200, 60}, {330, 470}, cv::Scalar(30, 40, 50), cv::FILLED);
    cv::imwrite((dir.path() / name / file).string(), image);
  }
  dir.write(name + "/frames.csv", csv);
}

const std::string kIntrinsics = "{fx: 525, fy: 525, cx: 319.5, cy: 239.5, width: 640, height: 480}";

TEST(BadFiles, TruncatedPngFailsItsFrameNamingTheFile) {
  TempDir dir;
  write_color_dataset(dir, "ds", 2, kIntrinsics);
  const fs::path png = dir.path() / "ds/color/000001.png";
  const std::string bytes = read_text(png);
  std::ofstream(png, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 3);
  const fs::path out = dir.path() / "results.jsonl";
  const auto r = lintel(dir, "run pipelines/image_doors.yaml -q --input " +
                                 (dir.path() / "ds").string() + " --output " + out.string());
  ASSERT_TRUE(r.exited);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("lintel: frame 1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("000001.png"), std::string::npos) << r.err;
  const auto lines = read_jsonl(out);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_FALSE(lines[0].contains("error"));
  EXPECT_TRUE(lines[1].contains("error"));
}

TEST(BadFiles, ImageSizeDifferentFromIntrinsicsFailsNamingBothSizes) {
  TempDir dir;
  write_color_dataset(dir, "ds", 1, kIntrinsics, {320, 240});
  const fs::path out = dir.path() / "results.jsonl";
  const auto r = lintel(dir, "run pipelines/image_doors.yaml -q --input " +
                                 (dir.path() / "ds").string() + " --output " + out.string());
  ASSERT_TRUE(r.exited);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("000000.png: image is 320x240 but sensor.yaml's intrinsics say 640x480"),
            std::string::npos)
      << r.err;
}

TEST(BadFiles, ZeroFocalLengthIsAConfigErrorWithFileAndLine) {
  TempDir dir;
  write_color_dataset(dir, "ds", 1,
                      "{fx: 0, fy: 525, cx: 319.5, cy: 239.5, width: 640, height: 480}");
  const fs::path out = dir.path() / "results.jsonl";
  const auto r = lintel(dir, "run pipelines/image_doors.yaml -q --input " +
                                 (dir.path() / "ds").string() + " --output " + out.string());
  ASSERT_TRUE(r.exited);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("sensor.yaml:7"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("fx must be > 0"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

// Cloud dataset with the given frames.csv rows (`frame,t,cloud`).
void write_cloud_dataset(const TempDir& dir, const std::vector<std::string>& rows) {
  dir.write("ds/sensor.yaml",
            "format: lintel-dataset\nversion: 1\nsensors:\n  cloud:\n    frame: laser\n"
            "    T_base_sensor: {xyz: [0, 0, 0], rpy_deg: [0, 0, 0]}\n");
  std::string csv = "frame,t,cloud,depth,color,left,right\n";
  for (const auto& row : rows) csv += row + ",,,,\n";
  dir.write("ds/frames.csv", csv);
  dir.write("ds/cloud/a.pcd", pcd_xyzi(wall()));
}

TEST(BadDatasets, DuplicateFrameIsAConfigErrorNamingBothLines) {
  TempDir dir;
  write_cloud_dataset(dir, {"0,0,cloud/a.pcd", "1,0.1,cloud/a.pcd", "1,0.2,cloud/a.pcd"});
  const auto r =
      lintel(dir, "run pipelines/cloud_preprocess.yaml -q --input " + (dir.path() / "ds").string() +
                      " --output " + (dir.path() / "r.jsonl").string());
  ASSERT_TRUE(r.exited);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("frames.csv:4: frame 1 appears twice (first on line 3"), std::string::npos)
      << r.err;
}

TEST(BadDatasets, GapsInFrameNumbersAreKept) {
  TempDir dir;
  write_cloud_dataset(dir, {"0,0,cloud/a.pcd", "5,0.5,cloud/a.pcd", "9,0.9,cloud/a.pcd"});
  const fs::path out = dir.path() / "r.jsonl";
  const auto r = lintel(dir, "run pipelines/cloud_preprocess.yaml -q --input " +
                                 (dir.path() / "ds").string() + " --output " + out.string());
  ASSERT_TRUE(r.exited);
  EXPECT_EQ(r.code, 0) << r.err;
  const auto lines = read_jsonl(out);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0]["frame"], 0);
  EXPECT_EQ(lines[1]["frame"], 5);
  EXPECT_EQ(lines[2]["frame"], 9);
}

TEST(BadDatasets, MissingFileIsAConfigErrorNamingTheRow) {
  TempDir dir;
  write_cloud_dataset(dir, {"0,0,cloud/a.pcd", "1,0.1,cloud/a.pcd", "2,0.2,cloud/gone.pcd"});
  const fs::path out = dir.path() / "r.jsonl";
  const auto r = lintel(dir, "run pipelines/cloud_preprocess.yaml -q --input " +
                                 (dir.path() / "ds").string() + " --output " + out.string());
  ASSERT_TRUE(r.exited);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("frames.csv:4: cloud file 'cloud/gone.pcd' does not exist"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Faults, ThrowingNodeNamesNodeAndFrame) {
  TempDir dir;
  const fs::path pipeline = dir.write("throw.yaml", R"(version: 1
source: {id: c, type: probe.counter, params: {count: 6}}
nodes:
  - {id: boom, type: probe.throw_after, params: {after: 4}, inputs: {value: c.value}}
)");
  const auto r = lintel(dir, "run " + pipeline.string() + " -q");
  ASSERT_TRUE(r.exited);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("lintel: frame 4 (counter/4): node 'boom': probe failure on frame 4"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("6 frames, 2 failed"), std::string::npos) << r.err;
}

TEST(Faults, HangingNodeIsStoppedByTheWatchdog) {
  TempDir dir;
  // probe.slow sleeping 10 s per frame stands in for a node that never returns.
  const fs::path pipeline = dir.write("hang.yaml", R"(version: 1
node_timeout_s: 0.3
source: {id: c, type: probe.counter, params: {count: 4}}
nodes:
  - {id: stuck, type: probe.slow, params: {delay_us: 10000000}, inputs: {value: c.value}}
)");
  const auto begin = std::chrono::steady_clock::now();
  const auto r = lintel(dir, "run " + pipeline.string() + " -q");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  ASSERT_TRUE(r.exited);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("lintel: frame 0 (counter/0): node 'stuck' (probe.slow): exceeded the "
                       "node timeout of 0.3 s (node_timeout_s), and has not returned"),
            std::string::npos)
      << r.err;
  // Not a speed check: the process must end well before the 10 s node would have returned.
  EXPECT_LT(seconds, 9.0);
  // --node-timeout overrides the pipeline's node_timeout_s.
  const auto off = lintel(dir, "run " + pipeline.string() + " -q --node-timeout 0.2");
  EXPECT_NE(off.err.find("node timeout of 0.2 s"), std::string::npos) << off.err;
}

TEST(Faults, SlowNodeThatReturnsLateIsReportedAndTheRunSummaryNamesTheTimeout) {
  TempDir dir;
  const fs::path pipeline = dir.write("late.yaml", R"(version: 1
source: {id: c, type: probe.counter, params: {count: 3}}
nodes:
  - {id: late, type: probe.slow, params: {delay_us: 800000}, inputs: {value: c.value}}
)");
  const auto r = lintel(dir, "run " + pipeline.string() + " -q --node-timeout 0.2");
  ASSERT_TRUE(r.exited);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("node 'late': exceeded the node timeout of 0.2 s"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("aborted (node timeout)"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace lintel::testing
