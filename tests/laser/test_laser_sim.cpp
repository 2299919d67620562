// laser.doors on simulated tilting-laser sweeps (sim/), end to end from the scenario file:
// a door ajar in a casing (leaf recessed 3 cm, casing 1.5 cm proud) seen off-axis from a
// sparse sweep (laser_ajar_casing_sparse_low: 1 deg tilt steps from 1.0 m). Its second
// view, 15 deg off-axis at 3 m, found no door while each plane's cell grid was bounded by
// its P_Z inliers (the leaf's far edge has none there); the grid now covers the plane's
// full-resolution points (door_candidates.cpp).
// Tolerances: the accuracy suite's "door found" (docs/evaluation.md, laser paper section VI
// as scored by lintel eval): centre within 0.25 m, width within 0.15 m, normal within 30 deg.
#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "graph/testing.hpp"
#include "nodes/common/results.hpp"
#include "nodes/io/dataset.hpp"
#include "nodes/io/pcd_load.hpp"
#include "sim/simulate.hpp"
#include "tests/helpers.hpp"
#include "tests/nodes/node_test_utils.hpp"

namespace lintel {
namespace {

namespace fs = std::filesystem;

Eigen::Vector3d vector_from_json(const nlohmann::json& v) {
  return Eigen::Vector3d(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
}

Eigen::Isometry3d pose_from_json(const nlohmann::json& pose) {
  const auto& t = pose.at("xyz");
  const auto& q = pose.at("quat_xyzw");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(q[3].get<double>(), q[0].get<double>(), q[1].get<double>(),
                                  q[2].get<double>())
                   .normalized()
                   .toRotationMatrix();
  T.translation() = vector_from_json(t);
  return T;
}

// The pipeline's steps before laser.doors (pipelines/pr2_tilting_laser.yaml): the sweep in
// the base frame, cropped to the space in front of the robot above the floor.
CloudXYZI base_frame_crop(const CloudXYZI& sensor_cloud, const Eigen::Isometry3d& T_base_sensor) {
  CloudXYZI out;
  for (const auto& p : sensor_cloud) {
    if (!std::isfinite(p.x)) continue;
    const Eigen::Vector3d q = T_base_sensor * Eigen::Vector3d(p.x, p.y, p.z);
    if (q.x() < 0 || q.x() > 5 || std::abs(q.y()) > 3 || q.z() < 0.02 || q.z() > 2.6) continue;
    pcl::PointXYZI point = p;
    point.x = static_cast<float>(q.x());
    point.y = static_cast<float>(q.y());
    point.z = static_cast<float>(q.z());
    out.push_back(point);
  }
  return out;
}

TEST(LaserDoorsSim, FindsDoorAjarInCasingOffAxisFromSparseSweep) {
  const testing::TempDir dir;
  const fs::path dataset = dir.path() / "ajar_casing";
  sim::SimOptions options;
  options.frames = 2;  // the second view: 15 deg off-axis, 3 m
  sim::simulate(std::string(LINTEL_SOURCE_DIR) + "/sim/scenarios/laser_ajar_casing_sparse_low.yaml",
                dataset.string(), options);
  const Eigen::Isometry3d T_base_sensor =
      io::read_sensor_yaml(dataset / "sensor.yaml").at("cloud").T_base_sensor;
  const graph::Packet packet = io::load_pcd(dataset / "cloud" / "000001.pcd", io::PointType::XYZI);
  const auto sweep = graph::packet_as<CloudXYZI>(packet, "cloud");

  const Eigen::Vector3d v = T_base_sensor.translation();
  graph::NodeHarness doors(testing::node_registry(), "laser.doors",
                           "{viewpoint: [" + std::to_string(v.x()) + ", " + std::to_string(v.y()) +
                               ", " + std::to_string(v.z()) + "]}");
  doors.feed("cloud", std::make_shared<const CloudXYZI>(base_frame_crop(*sweep, T_base_sensor)));
  doors.run();
  const Doors found = *doors.output<Doors>("doors");

  // Ground truth is in the world frame (the base frame of frame 0).
  nlohmann::json truth;
  std::ifstream(dataset / "groundtruth.json") >> truth;
  const auto& door = truth.at("doors").at(0);
  const Eigen::Isometry3d T_world_base =
      pose_from_json(truth.at("frames").at(1).at("T_world_base"));
  const Eigen::Vector3d centre = vector_from_json(door.at("center"));
  const Eigen::Vector3d normal = vector_from_json(door.at("normal"));
  const double width = door.at("width");

  ASSERT_FALSE(found.empty());
  bool matched = false;
  for (const Door& d : found) {
    const Eigen::Vector3d c = T_world_base * d.center;
    const Eigen::Vector3d n = T_world_base.linear() * d.normal;
    const double angle_deg = std::acos(std::min(1.0, std::abs(n.dot(normal)))) * 180.0 / M_PI;
    if ((c - centre).norm() <= 0.25 && std::abs(d.width - width) <= 0.15 && angle_deg <= 30) {
      matched = true;
      EXPECT_EQ(d.state, "ajar");
      EXPECT_NEAR(d.angle_deg, 30.0, 5.0);  // the scenario's opening angle
    }
  }
  EXPECT_TRUE(matched) << "no door within the suite's tolerances of the ajar leaf";
}

}  // namespace
}  // namespace lintel
