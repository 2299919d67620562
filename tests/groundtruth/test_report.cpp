// Report files: report.md, report.json and hand-written SVG plots.
#include <gtest/gtest.h>

#include "groundtruth/eval.hpp"
#include "groundtruth/svg_plot.hpp"
#include "tests/groundtruth/gt_test_support.hpp"
#include "tests/helpers.hpp"

namespace lintel::testing {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;

TEST(Report, WritesMarkdownJsonAndPlots) {
  TempDir dir;
  GtScene scene;
  scene.add_door("door0", Vector3d(3, 0.45, 1), Vector3d(0, 1, 0), 0.9, 2.0, "open",
                 {{"position", {3.8, 0.5, 1.0}}, {"axis", {1, 0, 0}}, {"type", "lever"}});
  scene.add_doorway("doorway0", Vector3d(3, 0, 0), Vector3d(1, 0, 0), 0.9, "door0");
  for (int f = 0; f < 6; ++f)
    scene.add_frame(f, Vector3d(0.2 * f, 0, 0), 0, {{"door0", 0.9}, {"doorway0", 1.0}});
  const auto gt = scene.write(dir.path() / "gt");
  std::vector<nlohmann::json> lines;
  for (int f = 0; f < 6; ++f) {
    auto line = result_line(f);
    line["frame_id"] = "world";
    line["doorways"].push_back(doorway(Vector3d(3, 0.02 * f, 0), Vector3d(1, 0, 0)));
    line["doors"].push_back(door(Vector3d(3, 0.45, 1), Vector3d(0, 1, 0), 0.9 + 0.01 * f, 2.0,
                                 handle(Vector3d(3.8, 0.5, 1.0 + 0.005 * f))));
    lines.push_back(line);
  }
  groundtruth::EvalOptions options;
  options.report_dir = (dir.path() / "report").string();
  const auto result =
      groundtruth::evaluate(gt.string(), write_results(dir.path(), lines).string(), options);
  for (const char* name :
       {"report.md", "report.json", "doorway_rates_vs_offset.svg", "doorway_rates_vs_distance.svg",
        "door_errors_vs_frame.svg", "door_errors_vs_distance.svg"})
    EXPECT_TRUE(fs::is_regular_file(dir.path() / "report" / name)) << name;
  EXPECT_EQ(nlohmann::json::parse(read_text(dir.path() / "report" / "report.json")), result.json);
  const std::string md = read_text(dir.path() / "report" / "report.md");
  EXPECT_EQ(md.rfind(result.markdown, 0), 0u);  // printed tables, then the plots
  EXPECT_NE(md.find("![Door and handle errors per frame](door_errors_vs_frame.svg)"),
            std::string::npos);
  const std::string svg = read_text(dir.path() / "report" / "door_errors_vs_frame.svg");
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("<polyline"), std::string::npos);
  EXPECT_NE(svg.find(">frame</text>"), std::string::npos);
  for (const auto& entry : fs::directory_iterator(dir.path() / "report"))
    EXPECT_NE(entry.path().extension(), ".partial");
  EXPECT_EQ(result.json["doorways"]["total"]["true_positives"], 6);
  EXPECT_EQ(result.json["doors"]["total"]["handle_within_tolerance"], 6);
}

TEST(Report, NiceTicks) {
  const auto unit = groundtruth::nice_ticks(0, 1, 5);
  ASSERT_EQ(unit.size(), 6u);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(unit[i], 0.2 * i, 1e-12);
  const auto ticks = groundtruth::nice_ticks(0, 73, 8);
  EXPECT_DOUBLE_EQ(ticks.front(), 0);
  EXPECT_DOUBLE_EQ(ticks[1], 10);
  const std::string svg =
      groundtruth::render_svg({"t <&>", "x", "y", {{"s", {0, 1}, {1, 2}, false}}});
  EXPECT_NE(svg.find("t &lt;&amp;&gt;"), std::string::npos);
  EXPECT_EQ(svg.find("<polyline"), std::string::npos);
}

}  // namespace
}  // namespace lintel::testing
