// AprilTag patches: the cell layout matches libapriltag's own tag images, a rendered tag
// (noise off) decodes back to its family code from the image, its ground-truth corners project
// onto the intensity steps of its border, depth sees the surface the tag is printed on, and
// groundtruth.json lists the tags.
#include <apriltag/apriltag.h>
#include <apriltag/common/image_u8.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagStandard41h12.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "nodes/io/dataset.hpp"
#include "sim/scenario.hpp"
#include "sim/sensors.hpp"
#include "sim/simulate.hpp"
#include "sim/tag_family.hpp"
#include "sim_test_utils.hpp"
#include "tests/helpers.hpp"

namespace lintel::sim {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

struct Family {
  apriltag_family_t* (*create)();
  void (*destroy)(apriltag_family_t*);
};
Family family_functions(const std::string& name) {
  if (name == "tag36h11") return {tag36h11_create, tag36h11_destroy};
  return {tagStandard41h12_create, tagStandard41h12_destroy};
}

// A camera at `eye` looking at `target`, rolled about its optical axis by roll_deg.
Isometry3d look_at(const Vector3d& eye, const Vector3d& target, double roll_deg) {
  const Vector3d z = (target - eye).normalized();
  const Vector3d x = Vector3d(0, 0, -1).cross(z).normalized();
  const Vector3d y = z.cross(x);
  Isometry3d T = Isometry3d::Identity();
  T.linear() << x, y, z;
  T.linear() =
      T.linear() *
      Eigen::AngleAxisd(roll_deg * 3.14159265358979 / 180, Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = eye;
  return T;
}

struct Image {
  ColorImage rgb;
  double at(const Vector2d& pixel) const {  // nearest pixel, mean of the channels
    const int u = static_cast<int>(std::lround(pixel.x())),
              v = static_cast<int>(std::lround(pixel.y()));
    if (u < 0 || v < 0 || u >= rgb.width || v >= rgb.height) return -1;
    const std::size_t i = (static_cast<std::size_t>(v) * static_cast<std::size_t>(rgb.width) +
                           static_cast<std::size_t>(u)) *
                          3;
    return (rgb.rgb[i] + rgb.rgb[i + 1] + rgb.rgb[i + 2]) / 3.0;
  }
  double at(int u, int v) const { return at(Vector2d(u, v)); }
};

// Decodes `tag` from the image using only libapriltag's family description: every data cell
// centre (tag frame of apriltag_pose.h) is projected with the true pose, thresholded halfway
// between the black border and the white ring, and compared with the code of the tag's id. Then
// checks that the border's outer edges (and so its corners) are within 1 px of an intensity step.
void expect_decodes(const Image& image, const Pinhole& camera, const Isometry3d& T_scene_camera,
                    const TagTruth& tag) {
  SCOPED_TRACE("tag " + std::to_string(tag.id) + " " + tag.family);
  const Family functions = family_functions(tag.family);
  apriltag_family_t* f = functions.create();
  const Isometry3d T_camera_tag = T_scene_camera.inverse() * tag.pose;
  const double wab = f->width_at_border;
  const auto pixel_of_cell = [&](double cx, double cy) {  // cell coordinates relative to the quad
    const Vector3d p_tag(((cx + 0.5) / wab - 0.5) * tag.size, ((cy + 0.5) / wab - 0.5) * tag.size,
                         0);
    Vector2d pixel;
    EXPECT_TRUE(project(camera, T_camera_tag * p_tag, pixel));
    return pixel;
  };
  // The quad's edge separates a black ring from a white one: for normal families the black
  // border (quad cell 0) from the white ring outside it (cell -1), for reversed-border ones
  // (tagStandard41h12) the white ring just inside the quad (cell 0) from a black ring outside.
  double black = 0, white = 0;
  const int n = static_cast<int>(wab);
  const int black_cell = f->reversed_border ? -1 : 0, white_cell = f->reversed_border ? 0 : -1;
  for (int i = 0; i < n; ++i) {
    black += image.at(pixel_of_cell(i, black_cell)) + image.at(pixel_of_cell(black_cell, i));
    white += image.at(pixel_of_cell(i, white_cell)) + image.at(pixel_of_cell(white_cell, i));
  }
  black /= 2 * n;
  white /= 2 * n;
  ASSERT_GT(white - black, 50) << "no contrast between border and ring";
  const double threshold = 0.5 * (black + white);
  const std::uint64_t code = f->codes[tag.id];
  int wrong = 0;
  for (std::uint32_t i = 0; i < f->nbits; ++i) {
    const double value = image.at(pixel_of_cell(static_cast<std::int32_t>(f->bit_x[i]),
                                                static_cast<std::int32_t>(f->bit_y[i])));
    ASSERT_GE(value, 0) << "bit " << i << " outside the image";
    const bool bit = (code >> (f->nbits - i - 1)) & 1U;
    if ((value > threshold) != bit) ++wrong;
  }
  EXPECT_EQ(wrong, 0) << "of " << f->nbits << " bits";

  // Edges of the quad: at fractions along each edge, the nearest step across the edge (row scan
  // for edges steeper than 45 deg in the image, column scan otherwise) is within 1 px.
  std::array<Vector2d, 4> corner_px;
  for (int c = 0; c < 4; ++c)
    ASSERT_TRUE(project(camera, T_scene_camera.inverse() * tag.corners[static_cast<std::size_t>(c)],
                        corner_px[static_cast<std::size_t>(c)]));
  const auto dark = [&](int u, int v) { return image.at(u, v) < threshold; };
  int edges_checked = 0;
  for (int c = 0; c < 4; ++c) {
    const Vector2d a = corner_px[static_cast<std::size_t>(c)],
                   b = corner_px[static_cast<std::size_t>((c + 1) % 4)];
    const bool steep = std::fabs((b - a).y()) > std::fabs((b - a).x());
    // Near the corners but >= 2.5 px from them (a row through a corner may miss the tag).
    const double f0 = std::max(0.03, 2.5 / (b - a).norm());
    for (const double frac : {f0, 0.25, 0.5, 0.75, 1 - f0}) {
      const Vector2d p = a + frac * (b - a);
      double best = 1e9;
      if (steep) {
        const int v = static_cast<int>(std::lround(p.y()));
        const int u0 = static_cast<int>(std::lround(p.x()));
        for (int u = u0 - 4; u <= u0 + 4; ++u)
          if (dark(u - 1, v) != dark(u, v)) best = std::min(best, std::fabs((u - 0.5) - p.x()));
      } else {
        const int u = static_cast<int>(std::lround(p.x()));
        const int v0 = static_cast<int>(std::lround(p.y()));
        for (int v = v0 - 4; v <= v0 + 4; ++v)
          if (dark(u, v - 1) != dark(u, v)) best = std::min(best, std::fabs((v - 0.5) - p.y()));
      }
      EXPECT_LE(best, 1.0) << "edge " << c << " at " << frac << ": " << p.transpose();
      ++edges_checked;
    }
  }
  EXPECT_EQ(edges_checked, 20);
  // Corners: 1.5 px diagonally inwards is in the ring inside the quad's edge, 1.5 px outwards
  // in the ring outside it (black inside / white outside, or the reverse).
  const Vector2d centre = 0.25 * (corner_px[0] + corner_px[1] + corner_px[2] + corner_px[3]);
  for (const Vector2d& c : corner_px) {
    const Vector2d in = (centre - c).normalized() * 1.5;
    EXPECT_EQ(image.at(c + in) < threshold, !f->reversed_border)
        << "inside corner " << c.transpose();
    EXPECT_EQ(image.at(c - in) < threshold, static_cast<bool>(f->reversed_border))
        << "outside corner " << c.transpose();
  }
  functions.destroy(f);
}

TEST(SimTags, CellsMatchLibapriltagTagImages) {
  for (const std::string name : {"tag36h11", "tagStandard41h12"}) {
    const Family functions = family_functions(name);
    apriltag_family_t* f = functions.create();
    const TagFamily& family = tag_family(name);
    EXPECT_EQ(family.codes.size(), f->ncodes);
    for (const int id : {0, 1, 17, 586}) {
      image_u8_t* im = apriltag_to_image(f, id);
      const std::vector<bool> cells = family.cells(id);
      int differ = 0;
      for (int y = 0; y < im->height; ++y)
        for (int x = 0; x < im->width; ++x)
          differ += (im->buf[y * im->stride + x] > 127) !=
                    cells[static_cast<std::size_t>(y * family.total_width + x)];
      EXPECT_EQ(im->width, family.total_width);
      EXPECT_EQ(differ, 0) << name << " id " << id;
      // image_u8_destroy() lives in Debian's libapriltag-utils; it is free(buf) + free(im).
      std::free(im->buf);
      std::free(im);
    }
    functions.destroy(f);
  }
}

const std::string kSensors = "  color: {noise: false}\n";

TEST(SimTags, TagOnAWallDecodesFromAnObliqueView) {
  // Wall front face at x = 1.2 facing the origin; the tag 0.2 m left of the wall's middle.
  const std::string tags =
      "  tags:\n"
      "    - {id: 7, size: 0.16, wall: target, at: [30.2, 1.1]}\n"
      "    - {id: 300, size: 0.12, wall: target, at: [29.75, 1.0], rotate_deg: 30}\n";
  testing::Built built = testing::build(testing::frontal_wall_yaml(1.2, kSensors, tags));
  const Scene& scene = *built.scene;
  ASSERT_EQ(scene.tags.size(), 2u);
  const TagTruth& tag = scene.tags[0];
  EXPECT_EQ(tag.id, 7);
  // Corners: bottom-left, bottom-right, top-right, top-left seen from the front (from -x, so
  // "right" is -y), the border square 0.16 m on the wall face.
  EXPECT_TRUE(tag.corners[0].isApprox(Vector3d(1.2, 0.28, 1.02), 1e-9))
      << tag.corners[0].transpose();
  EXPECT_TRUE(tag.corners[2].isApprox(Vector3d(1.2, 0.12, 1.18), 1e-9))
      << tag.corners[2].transpose();
  EXPECT_TRUE(tag.pose.translation().isApprox(Vector3d(1.2, 0.2, 1.1), 1e-9));
  EXPECT_TRUE((tag.pose.linear().col(2)).isApprox(Vector3d(1, 0, 0)));  // z into the wall

  Pinhole camera;
  for (const auto& [eye, roll] :
       {std::pair{Vector3d(0, -0.4, 1.3), 12.0}, std::pair{Vector3d(0.3, 0.6, 0.9), -25.0}}) {
    const Isometry3d T = look_at(eye, Vector3d(1.2, 0.0, 1.05), roll);
    const World world(scene, 0);
    CameraSpec spec = built.scenario.color.value();
    spec.camera = camera;
    Image image{render_color(world, spec, {T}, 1, 0, 0)};
    for (const TagTruth& t : scene.tags) expect_decodes(image, camera, T, t);
  }

  // Depth sees the wall, not a relief: the tag's centre is at the wall's depth.
  DepthSpec depth;
  depth.noise = false;
  const Isometry3d T = look_at(Vector3d(0, 0.2, 1.1), Vector3d(1.2, 0.2, 1.1), 0);
  const DepthImage image = render_depth(World(scene, 0), depth, T, 1, 0);
  EXPECT_NEAR(image.z[240 * 640 + 320], 1.2, 1e-6);
}

TEST(SimTags, Standard41h12TagOnTheBackOfAnAjarDoor) {
  const std::string yaml =
      "name: t\n"
      "scene:\n"
      "  floor: true\n"
      "  walls:\n"
      "    - id: w\n"
      "      start: [3, 2]\n"
      "      end: [3, -2]\n"  // u = -y, so the front face looks along +x: the tags are on the back
      "      openings:\n"
      "        - id: doorway\n"
      "          offset: 1.5\n"
      "          width: 0.9\n"
      "          door: {id: d, angle_deg: 20, swing: pull, hinge: right}\n"
      "  tags:\n"
      "    - {id: 1234, family: tagStandard41h12, size: 0.15, door: d, face: back, at: [0.45, "
      "1.4], rotate_deg: 90}\n"
      "    - {id: 3, size: 0.1, wall: w, face: back, at: [0.8, 1.2]}\n"
      "sensors:\n" +
      kSensors;
  testing::Built built = testing::build(yaml);
  ASSERT_EQ(built.scene->tags.size(), 2u);
  const Pinhole camera;
  const Isometry3d T = look_at(Vector3d(1.6, 0.3, 1.3), Vector3d(2.9, 0.4, 1.3), 5);
  CameraSpec spec = built.scenario.color.value();
  Image image{render_color(World(*built.scene, 0), spec, {T}, 1, 0, 0)};
  for (const TagTruth& t : built.scene->tags) expect_decodes(image, camera, T, t);
}

TEST(SimTags, BoardIdsRunFromTheBottomLeftAndGroundTruthListsThem) {
  lintel::testing::TempDir dir;
  const auto file =
      dir.write("board.yaml",
                "name: board\n"
                "scene:\n"
                "  tag_boards:\n"
                "    - {name: grid, rows: 2, cols: 3, size: 0.05, spacing: 0.015, first_id: 10,\n"
                "       center: [1, 0, 0.8], rpy_deg: [90, 0, -90]}\n"
                "sensors:\n"
                "  color: {noise: false, mount: {xyz: [0, 0, 0.8], rpy_deg: [-90, 0, -90]}}\n");
  SimOptions options;
  options.frames = 1;
  simulate(file.string(), (dir.path() / "out").string(), options);
  std::ifstream in(dir.path() / "out/groundtruth.json");
  const nlohmann::json gt = nlohmann::json::parse(in);
  ASSERT_EQ(gt["tags"].size(), 6u);
  const auto& first = gt["tags"][0];
  EXPECT_EQ(first["id"], 10);
  EXPECT_EQ(first["family"], "tag36h11");
  EXPECT_EQ(first["board"], "grid");
  EXPECT_DOUBLE_EQ(first["size"].get<double>(), 0.05);
  // The board faces the camera (-x); seen from it, tag 10 is bottom-left: left = +y, bottom = -z.
  const auto& c0 = first["corners"][0];
  EXPECT_NEAR(c0[1].get<double>(), 0.09, 1e-9);
  EXPECT_NEAR(c0[2].get<double>(), 0.8 - 0.0575, 1e-9);
  EXPECT_EQ(gt["tags"][5]["id"], 15);
  EXPECT_LT(gt["tags"][5]["corners"][2][1].get<double>(), 0);  // top-right of the last tag: -y

  // Decode every tag of the board from the rendered image.
  const Scenario s = load_scenario(file.string());
  Scene scene;
  build_scene(s.scene, scene);
  const Isometry3d T = s.color->mount.T_base_sensor();
  Image image{render_color(World(scene, 0), *s.color, {T}, 1, 0, 0)};
  for (const TagTruth& t : scene.tags) expect_decodes(image, s.color->camera, T, t);
}

const std::string kScenarios = std::string(LINTEL_SOURCE_DIR) + "/sim/scenarios/";

// The eye-in-hand calibration scenario: every fully visible tag of the board decodes in the
// camera's view at the arm poses (noise off), views are 0.35-0.5 m away, and the dataset has
// robot_poses.csv with T_base_ee such that T_base_ee * T_ee_camera is the true camera pose.
TEST(SimTags, EyeInHandCalibrationBoardDecodesAtEveryArmPose) {
  const Scenario s = load_scenario(kScenarios + "calibration_tag_board_eye_in_hand.yaml");
  ASSERT_TRUE(s.arm && s.color);
  ASSERT_EQ(s.arm->poses.size(), 20u);
  EXPECT_EQ(s.frames, 20);
  Scene scene;
  build_scene(s.scene, scene);
  ASSERT_EQ(scene.tags.size(), 35u);
  CameraSpec spec = *s.color;
  spec.noise = false;
  const Vector3d board_centre(0.6, 0, 0.755);
  for (int k = 0; k < s.frames; k += 3) {
    SCOPED_TRACE("frame " + std::to_string(k));
    const Isometry3d T = s.arm->at(k, s.frames) * s.color->mount.T_base_sensor();  // base = world
    const double distance = (T.translation() - board_centre).norm();
    EXPECT_GE(distance, 0.34);
    EXPECT_LE(distance, 0.51);
    Image image{render_color(World(scene, 0), spec, {T}, 1, 0, 0)};
    int decoded = 0;
    for (const TagTruth& t : scene.tags) {
      bool inside = true;
      for (const Vector3d& c : t.corners) {
        Vector2d pixel;
        inside = inside && project(spec.camera, T.inverse() * c, pixel) && pixel.x() > 8 &&
                 pixel.y() > 8 && pixel.x() < spec.camera.width - 8 &&
                 pixel.y() < spec.camera.height - 8;
      }
      if (!inside) continue;
      expect_decodes(image, spec.camera, T, t);
      ++decoded;
    }
    EXPECT_GE(decoded, 20);
  }

  lintel::testing::TempDir dir;
  SimOptions options;
  options.frames = 2;  // keyframes spread over the frames: frame 1 is the last arm pose
  simulate(kScenarios + "calibration_tag_board_eye_in_hand.yaml", (dir.path() / "out").string(),
           options);
  EXPECT_EQ(io::read_dataset(dir.path() / "out").frames.size(),
            2u);  // the strict reader accepts it
  std::ifstream csv(dir.path() / "out/robot_poses.csv");
  std::string header, row;
  std::getline(csv, header);
  EXPECT_EQ(header, "frame,x,y,z,qx,qy,qz,qw");
  std::getline(csv, row);
  std::getline(csv, row);
  std::vector<double> v;
  std::stringstream fields(row);
  for (std::string field; std::getline(fields, field, ',');) v.push_back(std::stod(field));
  ASSERT_EQ(v.size(), 8u);
  Isometry3d T_base_ee = Isometry3d::Identity();
  T_base_ee.linear() = Eigen::Quaterniond(v[7], v[4], v[5], v[6]).toRotationMatrix();
  T_base_ee.translation() = Vector3d(v[1], v[2], v[3]);
  EXPECT_TRUE(T_base_ee.isApprox(s.arm->poses.back(), 1e-6));
  std::ifstream in(dir.path() / "out/groundtruth.json");
  const nlohmann::json gt = nlohmann::json::parse(in);
  const auto& camera = gt["frames"][1]["sensors"]["color"]["T_world_sensor"];
  const Vector3d expected = (T_base_ee * s.color->mount.T_base_sensor()).translation();
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(camera["xyz"][static_cast<std::size_t>(i)].get<double>(), expected[i], 1e-6);
  EXPECT_NEAR(gt["arm"]["sensors"]["color"]["T_ee_sensor"]["xyz"][1].get<double>(), -0.05, 1e-9);
  EXPECT_EQ(gt["tags"].size(), 35u);
}

// Interfering doors: both doors are in the depth camera's image at the first and last frame.
TEST(SimTags, InterferingDoorsStayInView) {
  const Scenario s = load_scenario(kScenarios + "thesis_interfering_doors.yaml");
  Scene scene;
  build_scene(s.scene, scene);
  ASSERT_EQ(scene.doors.size(), 2u);
  const double gap = (scene.doors[0].center - scene.doors[1].center).norm();
  EXPECT_GE(gap, 1.2);
  EXPECT_LE(gap, 1.5);
  for (const int k : {0, s.frames - 1}) {
    const Isometry3d T = base_pose(s.trajectory, k, s.frames) * s.depth->mount.T_base_sensor();
    for (const DoorTruth& d : scene.doors) {
      Vector2d pixel;
      ASSERT_TRUE(project(s.depth->camera, T.inverse() * d.center, pixel));
      EXPECT_GT(pixel.x(), 20) << d.id << " frame " << k;
      EXPECT_LT(pixel.x(), 620) << d.id << " frame " << k;
    }
  }
}

TEST(SimTags, BadTagsAreReported) {
  const auto error = [](const std::string& tags) {
    try {
      testing::build(testing::frontal_wall_yaml(2, kSensors, tags));
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("  tags:\n    - {id: 1, size: 0.1, wall: target, at: [30, 1], sise: 2}\n")
                .find("did you mean 'size'"),
            std::string::npos);
  EXPECT_NE(error("  tags:\n    - {id: 1, size: 0.1, at: [30, 1]}\n").find("exactly one of"),
            std::string::npos);
  EXPECT_NE(
      error("  tags:\n    - {id: 587, size: 0.1, wall: target, at: [30, 1]}\n").find("test.yaml:"),
      std::string::npos);  // tag36h11 has ids 0-586
  EXPECT_NE(error("  tags:\n    - {id: 1, size: 0.1, wall: target, at: [0.01, 1]}\n")
                .find("does not fit"),
            std::string::npos);
  EXPECT_NE(
      error(
          "  tag_boards:\n    - {rows: 2, cols: 2, size: 0.1, spacing: 0.01, center: [1, 0, 1]}\n")
          .find("spacing"),
      std::string::npos);
}

}  // namespace
}  // namespace lintel::sim
