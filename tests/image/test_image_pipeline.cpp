// pipelines/image_doors.yaml end to end through the lintel program: a folder of photos of
// different sizes and formats gives one results line per photo, `source` naming it and the
// door box in that photo's pixels.
#include <gtest/gtest.h>

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "synthetic_images.hpp"
#include "tests/helpers.hpp"

namespace lintel::image {
namespace {

TEST(ImageDoorsPipeline, OneResultsLinePerPhotoWithItsBox) {
  lintel::testing::TempDir dir;
  const auto input = dir.path() / "photos";
  std::filesystem::create_directories(input);
  const testing::DoorScene small = testing::door_scene(320, 240, 0.2, 5);
  const testing::DoorScene tall = testing::door_scene(600, 900, 0.5, 6);
  ASSERT_TRUE(cv::imwrite((input / "a_small.png").string(), small.bgr));
  ASSERT_TRUE(
      cv::imwrite((input / "b_tall.jpg").string(), tall.bgr, {cv::IMWRITE_JPEG_QUALITY, 95}));
  ASSERT_TRUE(cv::imwrite((input / "c_blank.png").string(), testing::blank_image(200, 150)));

  const auto results = dir.path() / "results.jsonl";
  std::string command = "cd ";
  command += LINTEL_SOURCE_DIR;
  command += " && ";
  command += LINTEL_BINARY;
  command += " run pipelines/image_doors.yaml --input ";
  command += input.string();
  command += " --output ";
  command += results.string();
  command += " > /dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const auto lines = lintel::testing::read_lines(results);
  ASSERT_EQ(lines.size(), 3u);
  const testing::DoorScene* scenes[] = {&small, &tall};
  const char* names[] = {"a_small.png", "b_tall.jpg"};
  for (int i = 0; i < 2; ++i) {
    const auto line = nlohmann::json::parse(lines[i]);
    EXPECT_EQ(line["source"], names[i]);
    ASSERT_FALSE(line["boxes"].empty()) << names[i];
    const auto& box = line["boxes"][0];
    EXPECT_EQ(box["class"], "door");
    const cv::Rect2d& door = scenes[i]->door;
    const double tol = std::max(6.0, 0.01 * scenes[i]->bgr.rows);
    EXPECT_NEAR(box["xyxy"][0].get<double>(), door.x, tol) << names[i];
    EXPECT_NEAR(box["xyxy"][1].get<double>(), door.y, tol) << names[i];
    EXPECT_NEAR(box["xyxy"][2].get<double>(), door.x + door.width, tol) << names[i];
    EXPECT_NEAR(box["xyxy"][3].get<double>(), door.y + door.height, tol) << names[i];
  }
  const auto blank = nlohmann::json::parse(lines[2]);
  EXPECT_EQ(blank["source"], "c_blank.png");
  EXPECT_TRUE(blank["boxes"].empty());
  EXPECT_FALSE(blank.contains("error"));
}

}  // namespace
}  // namespace lintel::image
