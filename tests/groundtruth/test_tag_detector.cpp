// The AprilTag wrapper on real and reference images:
// - ../shared/data/apriltag-photos: 3 real photos with the AprilTag 3 test suite's corner lists
//   (libapriltag's raw convention) -> every listed tag found, corners within 1 px;
// - Debian's visp-images-data: a real 640x480 photo of 12 tag36h11 tags with reference corners
//   and poses, and rendered images per family with exact poses (scripts/test.sh installs it).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <sstream>

#include "groundtruth/tag_detector.hpp"

namespace lintel::groundtruth {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector2d;
using Eigen::Vector3d;

const fs::path kPhotos = fs::path(LINTEL_SOURCE_DIR) / "../shared/data/apriltag-photos";
const fs::path kVisp = "/usr/share/visp-images-data/ViSP-images/AprilTag";

GrayView view(const cv::Mat& gray) {
  return {gray.data, gray.cols, gray.rows, static_cast<int>(gray.step)};
}

struct RefTag {
  int id = 0;
  std::array<Vector2d, 4> corners;
};

// Lines "0, (277.9247 327.4884), (250.3570 329.7265), ..." of the AprilTag test suite.
std::vector<RefTag> read_photo_corners(const fs::path& file) {
  std::ifstream in(file);
  std::vector<RefTag> tags;
  std::string line;
  const std::regex number(R"([-+]?[0-9]*\.?[0-9]+)");
  while (std::getline(in, line)) {
    std::vector<double> v;
    for (auto it = std::sregex_iterator(line.begin(), line.end(), number);
         it != std::sregex_iterator(); ++it)
      v.push_back(std::stod(it->str()));
    if (v.size() != 9) continue;
    RefTag t;
    t.id = static_cast<int>(v[0]);
    for (std::size_t k = 0; k < 4; ++k) t.corners[k] = Vector2d(v[1 + 2 * k], v[2 + 2 * k]);
    tags.push_back(t);
  }
  return tags;
}

double max_corner_error(const std::array<Vector2d, 4>& a, const std::array<Vector2d, 4>& b) {
  double e = 0;
  for (std::size_t k = 0; k < 4; ++k) e = std::max(e, (a[k] - b[k]).norm());
  return e;
}

// The detection (same id) closest to the reference, and its largest corner error.
double best_match(const std::vector<TagDetection>& found, const RefTag& ref, bool raw) {
  double best = 1e9;
  for (const auto& d : found)
    if (d.id == ref.id)
      best = std::min(best, max_corner_error(raw ? d.raw_corners() : d.corners, ref.corners));
  return best;
}

TEST(TagDetector, RealPhotosMatchTheAprilTagTestSuiteCornersWithin1Px) {
  ASSERT_TRUE(fs::exists(kPhotos)) << kPhotos << " is missing (../shared/data)";
  int images = 0;
  for (const auto& entry : fs::directory_iterator(kPhotos)) {
    if (entry.path().extension() != ".jpg") continue;
    SCOPED_TRACE(entry.path().filename().string());
    const cv::Mat gray = cv::imread(entry.path().string(), cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(gray.empty());
    const auto refs = read_photo_corners(fs::path(entry.path()).replace_extension(".txt"));
    ASSERT_GE(refs.size(), 3u);
    TagDetectorParams params;  // the AprilTag test suite's settings
    params.decimation = 1;
    params.refine_edges = false;
    params.max_hamming = 2;
    const auto found = TagDetector(params).detect(view(gray));
    EXPECT_EQ(found.size(), refs.size());
    double worst = 0;
    for (const auto& ref : refs) worst = std::max(worst, best_match(found, ref, true));
    EXPECT_LT(worst, 1.0) << "worst corner error " << worst << " px";
    std::cout << "[ photo ] " << entry.path().filename().string() << ": " << refs.size()
              << " tags, worst corner " << worst << " px\n";
    ++images;
  }
  EXPECT_EQ(images, 3);
}

TEST(TagDetector, RejectsUnknownFamilyAndBadParams) {
  TagDetectorParams p;
  p.family = "tag36h12";
  EXPECT_THROW(TagDetector{p}, TagError);
  p = {};
  p.decimation = 0.5;
  EXPECT_THROW(TagDetector{p}, TagError);
}

bool visp_present() {
  return fs::exists(kVisp / "AprilTag.pgm");
}
#define REQUIRE_VISP()                                                                     \
  if (!visp_present())                                                                     \
  GTEST_SKIP()                                                                             \
      << "Debian package visp-images-data is not installed (scripts/test.sh installs it: " \
         "apt-get install visp-images-data)"

// "36h11_id:_8" headers followed by lines of numbers.
std::map<int, std::vector<double>> read_visp_blocks(const fs::path& file) {
  std::ifstream in(file);
  std::map<int, std::vector<double>> blocks;
  std::string token;
  int id = -1;
  while (in >> token) {
    if (const auto pos = token.find("id:_"); pos != std::string::npos) {
      id = std::stoi(token.substr(pos + 4));
    } else if (id >= 0) {
      blocks[id].push_back(std::stod(token));
    }
  }
  return blocks;
}

TEST(TagDetector, ViSPRealPhotoCornersAndPoses) {
  REQUIRE_VISP();
  const cv::Mat gray = cv::imread((kVisp / "AprilTag.pgm").string(), cv::IMREAD_GRAYSCALE);
  ASSERT_EQ(gray.cols, 640);
  const auto found = TagDetector().detect(view(gray));
  EXPECT_EQ(found.size(), 12u);
  const auto corners = read_visp_blocks(kVisp / "ground_truth_detection.txt");
  const auto poses = read_visp_blocks(kVisp / "ground_truth_pose.txt");
  ASSERT_EQ(corners.size(), 12u);
  const TagCamera camera{615.1674805, 615.1675415, 312.1889954, 243.4373779, {}};
  double worst_corner = 0, worst_t = 0, worst_normal = 0;
  for (const auto& [id, values] : corners) {
    SCOPED_TRACE("tag " + std::to_string(id));
    ASSERT_EQ(values.size(), 8u);
    RefTag ref;
    ref.id = id;
    for (std::size_t k = 0; k < 4; ++k)
      ref.corners[k] = Vector2d(values[2 * k + 1], values[2 * k]);  // (v, u)
    const double error = best_match(found, ref, true);
    EXPECT_LT(error, 1.0);
    worst_corner = std::max(worst_corner, error);
    const auto& p = poses.at(id);
    ASSERT_EQ(p.size(), 6u);
    for (const auto& d : found) {
      if (d.id != id) continue;
      const auto pose = estimate_pose(d, 0.053, camera);
      ASSERT_TRUE(pose.has_value());
      const Vector3d t_ref(p[0], p[1], p[2]);
      EXPECT_LT((pose->T_camera_tag.translation() - t_ref).norm(), 0.005)
          << pose->T_camera_tag.translation().transpose();
      const Vector3d axis(p[3], p[4], p[5]);
      const Eigen::Matrix3d R_ref =
          Eigen::AngleAxisd(axis.norm(), axis.normalized()).toRotationMatrix();
      // The tag's normal (z) is what a door plane uses; compare it frame-convention-free.
      const double normal_deg =
          std::acos(std::min(1.0, std::abs(R_ref.col(2).dot(pose->T_camera_tag.linear().col(2))))) *
          180 / M_PI;
      EXPECT_LT(normal_deg, 3.0);
      worst_t = std::max(worst_t, (pose->T_camera_tag.translation() - t_ref).norm());
      worst_normal = std::max(worst_normal, normal_deg);
      EXPECT_NEAR(pose->T_camera_tag.linear().determinant(), 1.0, 1e-6);
    }
  }
  std::cout << "[ visp ] AprilTag.pgm: worst corner " << worst_corner << " px, worst translation "
            << worst_t * 1000 << " mm, worst normal " << worst_normal << " deg\n";
}

}  // namespace
}  // namespace lintel::groundtruth

namespace lintel::groundtruth {
namespace {

Eigen::Isometry3d read_cmo(const fs::path& file) {
  std::ifstream in(file);
  Eigen::Matrix4d m;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) in >> m(i, j);
  Eigen::Isometry3d T;
  T.matrix() = m;
  return T;
}

// ViSP's rendered benchmark: one image per family with 5 tags (ids 0-4), exact corners and poses
// (camera 700/700/320/240). The tag size is not in the files, so it is the one size that maps
// our unit-size translations onto ViSP's; rotations must agree up to ViSP's tag-frame convention
// (checked on the tag normal), the direction to each tag within 0.005 rad.
TEST(TagDetector, ViSPRenderedBenchmarkPerFamily) {
  REQUIRE_VISP();
  const std::vector<std::pair<std::string, std::string>> families = {
      {"tag36_11", "tag36h11"},       {"tag41_12", "tagStandard41h12"},
      {"tag25_09", "tag25h9"},        {"tag16_05", "tag16h5"},
      {"tag21_07", "tagCircle21h7"},  {"tag52_13", "tagStandard52h13"},
      {"tag49_12", "tagCircle49h12"}, {"tag48_12", "tagCustom48h12"}};
  const TagCamera camera{700, 700, 320, 240, {}};
  for (const std::string size_dir : {"640x480", "1920x1080"}) {
    const fs::path dir = kVisp / "benchmark" / size_dir;
    for (const auto& [stem, family] : families) {
      SCOPED_TRACE(size_dir + " " + family);
      const fs::path image = dir / (stem + "_" + size_dir + ".png");
      if (!fs::exists(image)) continue;
      const cv::Mat gray = cv::imread(image.string(), cv::IMREAD_GRAYSCALE);
      TagDetectorParams params;
      params.family = family;
      params.decimation = 1;
      const auto found = TagDetector(params).detect(view(gray));
      EXPECT_EQ(found.size(), 5u);
      if (size_dir != "640x480") continue;  // corners and poses are given for 640x480
      std::ifstream in(dir / ("corners_" + stem + ".txt"));
      std::vector<double> scales;
      double worst_corner = 0;
      for (int n = 0; n < 5; ++n) {
        RefTag ref;
        in >> ref.id;
        for (auto& c : ref.corners) in >> c.x() >> c.y();
        const double error = best_match(found, ref, true);
        EXPECT_LT(error, 1.0) << "tag " << ref.id;
        worst_corner = std::max(worst_corner, error);
        const Eigen::Isometry3d cMo = read_cmo(dir / ("cMo_" + std::to_string(ref.id) + ".txt"));
        for (const auto& d : found) {
          if (d.id != ref.id) continue;
          const auto pose = estimate_pose(d, 1.0, camera);
          ASSERT_TRUE(pose.has_value());
          scales.push_back(cMo.translation().norm() / pose->T_camera_tag.translation().norm());
          const double cos_normal =
              std::abs(cMo.linear().col(2).dot(pose->T_camera_tag.linear().col(2)));
          EXPECT_LT(std::acos(std::min(1.0, cos_normal)) * 180 / M_PI, 1.5) << "tag " << ref.id;
          const Vector3d direction = pose->T_camera_tag.translation().normalized();
          EXPECT_LT((direction - cMo.translation().normalized()).norm(), 0.005) << "tag " << ref.id;
        }
      }
      ASSERT_FALSE(scales.empty());
      // Two sizes are rendered (ids 0-2 twice the size of ids 3-4); single-tag depth at these
      // distances agrees within 2%.
      for (std::size_t i = 0; i < scales.size(); ++i)
        EXPECT_NEAR(scales[i] / scales.front(), i < 3 ? 1.0 : 0.5, i < 3 ? 0.02 : 0.01)
            << "tag " << i;
      std::cout << "[ visp ] " << family << " 640x480: worst corner " << worst_corner << " px\n";
    }
  }
}

}  // namespace
}  // namespace lintel::groundtruth
