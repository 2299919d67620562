// `lintel convert tum`: the TUM RGB-D layout, association by time stamp, pose interpolation,
// unassociated and dropped frames, malformed lists.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "groundtruth/convert.hpp"
#include "nodes/io/dataset.hpp"
#include "tests/helpers.hpp"

namespace lintel::testing {
namespace {

namespace fs = std::filesystem;

constexpr double kStart = 1305031100.0;  // TUM stamps are seconds since the Unix epoch

std::string stamp(double offset) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6f", kStart + offset);
  return text;
}

// The ground truth of the fixture: the colour camera moves along world x at 1 m/s and turns
// about world z at 1 rad/s, starting from a level camera looking along x.
Eigen::Isometry3d true_pose(double offset) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(offset, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(offset, 0, 1.4);
  return T;
}

// One groundtruth.txt line: `timestamp tx ty tz qx qy qz qw` of true_pose(offset).
std::string groundtruth_line(double offset) {
  const Eigen::Isometry3d T = true_pose(offset);
  const Eigen::Quaterniond q(T.linear());
  char line[256];
  std::snprintf(line, sizeof line, "%s %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", stamp(offset).c_str(),
                T.translation().x(), T.translation().y(), T.translation().z(), q.x(), q.y(), q.z(),
                q.w());
  return line;
}

// depth  0.000 0.033 0.066(no valid depth) 0.105(no pose) 0.200(no colour)
// colour 0.010 0.040 0.070 0.110 0.300(no depth); ground truth every 10 ms over [-0.01, 0.07].
struct TumFolder {
  TempDir dir;
  fs::path root = dir.path() / "rgbd_dataset_freiburg1_test";
  fs::path yaml;
  TumFolder() {
    fs::create_directories(root / "rgb");
    fs::create_directories(root / "depth");
    std::string rgb = "# color images\n# file: 'test.bag'\n# timestamp filename\n";
    for (double t : {0.010, 0.040, 0.070, 0.110, 0.300}) {
      const std::string name = "rgb/" + stamp(t) + ".png";
      cv::imwrite((root / name).string(), cv::Mat(3, 4, CV_8UC3, cv::Scalar(0, 0, 200)));
      rgb += stamp(t) + " " + name + "\n";
    }
    std::string depth = "# depth maps\n# timestamp filename\n";
    for (double t : {0.000, 0.033, 0.066, 0.105, 0.200}) {
      const std::string name = "depth/" + stamp(t) + ".png";
      const int value = t == 0.066 ? 0 : 5000 + static_cast<int>(std::lround(t * 1000));
      cv::imwrite((root / name).string(), cv::Mat(3, 4, CV_16UC1, cv::Scalar(value)));
      depth += stamp(t) + " " + name + "\n";
    }
    std::string groundtruth = "# ground truth trajectory\n# timestamp tx ty tz qx qy qz qw\n";
    for (int i = -1; i <= 7; ++i) groundtruth += groundtruth_line(0.01 * i);
    dir.write(root.filename().string() + "/rgb.txt", rgb);
    dir.write(root.filename().string() + "/depth.txt", depth);
    dir.write(root.filename().string() + "/groundtruth.txt", groundtruth);
    yaml = dir.write("freiburg.yaml", "fx: 525\nfy: 525\ncx: 319.5\ncy: 239.5\n");
  }
};

TEST(ConvertTum, AssociatesByTimeStampAndInterpolatesTheGroundTruth) {
  TumFolder tum;
  const fs::path out = tum.dir.path() / "dataset";
  const auto report =
      groundtruth::convert_tum(tum.root.string(), tum.yaml.string(), 0.02, out.string());
  EXPECT_EQ(report.written, 2);
  ASSERT_EQ(report.dropped.size(), 1u);
  EXPECT_NE(report.dropped[0].find(stamp(0.066) + ".png"), std::string::npos);
  ASSERT_EQ(report.unassociated.size(), 3u);
  std::string unassociated;
  for (const auto& line : report.unassociated) unassociated += line + "\n";
  EXPECT_NE(unassociated.find(stamp(0.105) + ".png (depth.txt:6, t " + stamp(0.105).substr(0, 14)),
            std::string::npos)
      << unassociated;
  EXPECT_NE(unassociated.find("no ground-truth pose within 0.02 s"), std::string::npos);
  EXPECT_NE(unassociated.find(stamp(0.2) + ".png"), std::string::npos);
  EXPECT_NE(unassociated.find("no colour image within 0.02 s"), std::string::npos);
  EXPECT_NE(unassociated.find(stamp(0.3) + ".png"), std::string::npos);
  EXPECT_NE(unassociated.find("no depth image within 0.02 s"), std::string::npos);

  const io::Dataset dataset = io::read_dataset(out);
  ASSERT_EQ(dataset.frames.size(), 2u);
  EXPECT_EQ(dataset.frames[0].frame, 0);
  EXPECT_EQ(dataset.frames[1].frame, 1);
  EXPECT_DOUBLE_EQ(dataset.frames[1].t, kStart + 0.033);  // the depth stamp, kept
  EXPECT_EQ(dataset.frames[1].file("color"), "color/000001.png");
  const io::SensorInfo* depth = dataset.find_sensor("depth");
  const io::SensorInfo* color = dataset.find_sensor("color");
  ASSERT_NE(depth, nullptr);
  ASSERT_NE(color, nullptr);
  EXPECT_DOUBLE_EQ(*depth->depth_scale, 1.0 / 5000);
  EXPECT_DOUBLE_EQ(color->intrinsics->fx, 525);
  EXPECT_EQ(color->intrinsics->width, 4);
  const cv::Mat copied = cv::imread((out / "depth" / "000001.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(copied.at<std::uint16_t>(0, 0), 5033);  // copied as is: 1.0066 m at 1/5000 m

  // The camera motion between the frames is the ground truth's between the depth stamps,
  // interpolated inside a 10 ms sample step. Error budget: the stamps near 1.3e9 s carry
  // ~2.4e-7 s of rounding, a 2.4e-5 fraction of the step, i.e. 2.4e-7 m and 2.4e-7 rad here;
  // the file's 9 decimals add 1e-9. 1e-6 covers both.
  const auto camera = [&](const io::DatasetFrame& frame) {
    return *frame.T_world_base * depth->T_base_sensor;
  };
  const Eigen::Isometry3d moved = camera(dataset.frames[0]).inverse() * camera(dataset.frames[1]);
  const Eigen::Isometry3d expected = true_pose(0.0).inverse() * true_pose(0.033);
  EXPECT_LT((moved.translation() - expected.translation()).norm(), 1e-6);
  EXPECT_LT(Eigen::AngleAxisd(moved.linear().transpose() * expected.linear()).angle(), 1e-6);
}

TEST(ConvertTum, ATighterToleranceAssociatesLess) {
  TumFolder tum;
  const auto report = groundtruth::convert_tum(tum.root.string(), tum.yaml.string(), 0.008,
                                               (tum.dir.path() / "dataset").string());
  EXPECT_EQ(report.written, 1);  // 0.033-0.040 only; 0.000-0.010 is 10 ms apart
}

// A sparse trajectory (samples 100 ms apart): a depth stamp with only one sample within the
// tolerance takes that sample's pose.
TEST(ConvertTum, SparseGroundTruthGivesTheSampleWithinTheTolerance) {
  TumFolder tum;
  std::string groundtruth;
  for (double t : {0.0, 0.1}) groundtruth += groundtruth_line(t);
  tum.dir.write(tum.root.filename().string() + "/groundtruth.txt", groundtruth);
  const fs::path out = tum.dir.path() / "dataset";
  const auto report =
      groundtruth::convert_tum(tum.root.string(), tum.yaml.string(), 0.035, out.string());
  EXPECT_EQ(report.written, 3);  // 0.000 (exact), 0.033 (0.000 is 33 ms away), 0.105 (0.1)
  const io::Dataset dataset = io::read_dataset(out);
  ASSERT_EQ(dataset.frames.size(), 3u);
  EXPECT_TRUE(dataset.frames[1].T_world_base->isApprox(*dataset.frames[0].T_world_base, 1e-12));
  EXPECT_FALSE(dataset.frames[2].T_world_base->isApprox(*dataset.frames[0].T_world_base, 1e-3));
}

TEST(ConvertTum, MalformedListsNameFileAndLine) {
  TumFolder tum;
  const auto message = [&](const std::string& file, const std::string& text) {
    tum.dir.write(tum.root.filename().string() + "/" + file, text);
    try {
      groundtruth::convert_tum(tum.root.string(), tum.yaml.string(), 0.02,
                               (tum.dir.path() / "out").string());
    } catch (const groundtruth::ConvertError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(message("groundtruth.txt", "1 0 0 0 0 0 0 2\n")
                .find("groundtruth.txt:1: quaternion qx qy qz qw is not unit length"),
            std::string::npos);
  EXPECT_NE(message("groundtruth.txt", "# c\n1 0 0 0 0 0 1\n")
                .find("groundtruth.txt:2: expected 'timestamp tx ty tz qx qy qz qw', found 7"),
            std::string::npos);
  EXPECT_NE(message("depth.txt", "# c\n1.0 depth/a.png\n2.0 depth/b.png extra\n")
                .find("depth.txt:3: expected 'timestamp filename', found 3 fields"),
            std::string::npos);
  EXPECT_NE(message("depth.txt", "x1.5 depth/a.png\n").find("depth.txt:1: 'x1.5' is not a number"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(tum.dir.path() / "out"));
  EXPECT_FALSE(fs::exists(tum.dir.path() / "out.partial"));
}

TEST(ConvertTum, EveryFrameWithoutDepthIsAnError) {
  TumFolder tum;
  for (double t : {0.000, 0.033})
    cv::imwrite((tum.root / "depth" / (stamp(t) + ".png")).string(),
                cv::Mat(3, 4, CV_16UC1, cv::Scalar(0)));
  try {
    groundtruth::convert_tum(tum.root.string(), tum.yaml.string(), 0.02,
                             (tum.dir.path() / "out").string());
    FAIL() << "expected ConvertError";
  } catch (const groundtruth::ConvertError& e) {
    EXPECT_NE(std::string(e.what()).find("none of the 3 depth images holds a valid depth value"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(tum.dir.path() / "out"));
}

}  // namespace
}  // namespace lintel::testing
