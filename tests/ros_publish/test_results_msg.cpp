// lintel results <-> lintel_msgs/Results (ros/results_msg.hpp, docs/ros.md "Results message"):
// every field survives the conversion and ROS serialisation; non-finite numbers are refused
// naming the field, as in the JSON Lines writer. C++17 (ROS message types).
#include <gtest/gtest.h>

#include <ros/serialization.h>

#include <limits>
#include <tuple>
#include <vector>

#include "ros/results_msg.hpp"

namespace lintel::ros1 {
namespace {

lintel_msgs::Results serialised_round_trip(const lintel_msgs::Results& msg) {
  namespace ser = ros::serialization;
  std::vector<std::uint8_t> buffer(ser::serializationLength(msg));
  ser::OStream out(buffer.data(), static_cast<std::uint32_t>(buffer.size()));
  ser::serialize(out, msg);
  lintel_msgs::Results back;
  ser::IStream in(buffer.data(), static_cast<std::uint32_t>(buffer.size()));
  ser::deserialize(in, back);
  return back;
}

Door full_door() {
  Door door;
  door.center = {3.0, 0.5, 1.0};
  door.normal = {-1, 0, 0};
  door.width = 0.9;
  door.height = 2.05;
  door.corners = {{3, 0.05, 0}, {3, 0.95, 0}, {3, 0.95, 2.05}, {3, 0.05, 2.05}};
  door.state = "ajar";
  door.angle_deg = 23.5;
  door.score = 0.81;
  Handle handle{{2.95, 0.85, 1.0}, {0, 1, 0}, 0.6, "intensity", 37, std::nullopt, ""};
  handle.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  door.handle = handle;
  door.width_seen = true;
  door.height_seen = false;
  door.track = DoorTrack{};
  door.track->status = "updated";
  door.world_frame = true;
  return door;
}

TEST(ResultsMsg, EveryFieldSurvivesConversionAndSerialisation) {
  const Doors doors{full_door()};
  const Doorways doorways{Doorway{{4, 1, 0}, {1, 0, 0}, 0.92, 0.7}};
  const Handles handles{Handle{{1, 2, 1.1}, {0, 0, 1}, 0.4, "geometry", 12, std::nullopt, ""}};
  const Boxes boxes{Box{"handle", 10, 20, 30.5, 40, 0.55}};
  FrameResults results;
  results.frame.frame = 42;
  results.frame.t = 1700000000.25;
  results.frame.source = "/points@1700000000.25";
  results.doors = &doors;
  results.doorways = &doorways;
  results.handles = &handles;
  results.boxes = &boxes;
  ResultFrames frames;
  frames.world_frame = "map";

  const lintel_msgs::Results msg = serialised_round_trip(to_results_msg(results, frames));
  EXPECT_EQ(msg.header.frame_id, "map");
  EXPECT_EQ(msg.frame_id, "world");
  EXPECT_EQ(msg.header.stamp, ros::Time(1700000000.25));
  EXPECT_EQ(msg.doors.at(0).width_seen, lintel_msgs::Door::YES);
  EXPECT_EQ(msg.doors.at(0).height_seen, lintel_msgs::Door::NO);

  const DecodedResults back = from_results_msg(msg);
  EXPECT_EQ(back.frame.frame, 42);
  EXPECT_NEAR(back.frame.t, 1700000000.25, 1e-6);
  EXPECT_EQ(back.frame.source, "/points@1700000000.25");
  EXPECT_EQ(back.tf_frame, "map");
  EXPECT_TRUE(back.error.empty());

  ASSERT_EQ(back.doors.size(), 1u);
  const Door& d = back.doors[0];
  const Door& want = doors[0];
  EXPECT_EQ(d.center, want.center);
  EXPECT_EQ(d.normal, want.normal);
  EXPECT_EQ(d.width, want.width);
  EXPECT_EQ(d.height, want.height);
  EXPECT_EQ(d.corners, want.corners);
  EXPECT_EQ(d.state, "ajar");
  EXPECT_EQ(d.angle_deg, 23.5);
  EXPECT_EQ(d.score, want.score);
  EXPECT_TRUE(d.world_frame);
  EXPECT_EQ(d.width_seen, std::optional<bool>(true));
  EXPECT_EQ(d.height_seen, std::optional<bool>(false));
  ASSERT_TRUE(d.track.has_value());
  EXPECT_EQ(d.track->status, "updated");
  ASSERT_TRUE(d.handle.has_value());
  EXPECT_EQ(d.handle->position, want.handle->position);
  EXPECT_EQ(d.handle->axis, want.handle->axis);
  EXPECT_EQ(d.handle->cue, "intensity");
  EXPECT_EQ(d.handle->points, 37);
  ASSERT_TRUE(d.handle->orientation.has_value());
  EXPECT_TRUE(d.handle->orientation->isApprox(*want.handle->orientation));

  ASSERT_EQ(back.doorways.size(), 1u);
  EXPECT_EQ(back.doorways[0].center, doorways[0].center);
  EXPECT_EQ(back.doorways[0].normal, doorways[0].normal);
  EXPECT_EQ(back.doorways[0].width, 0.92);
  EXPECT_EQ(back.doorways[0].score, 0.7);
  ASSERT_EQ(back.handles.size(), 1u);
  EXPECT_EQ(back.handles[0].position, handles[0].position);
  EXPECT_FALSE(back.handles[0].orientation.has_value());
  EXPECT_EQ(back.handles[0].cue, "geometry");
  ASSERT_EQ(back.boxes.size(), 1u);
  EXPECT_EQ(back.boxes[0].class_name, "handle");
  EXPECT_EQ(back.boxes[0].x1, 30.5);
  EXPECT_EQ(back.boxes[0].score, 0.55);
}

TEST(ResultsMsg, UnconnectedInputsGiveEmptyArraysInTheBaseFrame) {
  FrameResults results;
  results.frame.t = 0;
  const lintel_msgs::Results msg = to_results_msg(results, ResultFrames{});
  EXPECT_EQ(msg.header.frame_id, "base_link");
  EXPECT_EQ(msg.frame_id, "base");
  EXPECT_TRUE(msg.doors.empty() && msg.doorways.empty() && msg.handles.empty() &&
              msg.boxes.empty());
  Door no_handle = full_door();
  no_handle.handle.reset();
  no_handle.width_seen.reset();
  no_handle.track.reset();
  const Doors doors{no_handle};
  results.doors = &doors;
  const lintel_msgs::Results one = to_results_msg(results, ResultFrames{});
  EXPECT_FALSE(one.doors.at(0).has_handle);
  EXPECT_EQ(one.doors.at(0).width_seen, lintel_msgs::Door::UNKNOWN);
  const DecodedResults back = from_results_msg(one);
  EXPECT_FALSE(back.doors.at(0).handle.has_value());
  EXPECT_FALSE(back.doors.at(0).width_seen.has_value());
  EXPECT_FALSE(back.doors.at(0).track.has_value());
}

// The frame's t is a double (about 0.2 us apart near 1.7e9 s): the header stamp is rounded to
// the microsecond, so the stamps of a 10 Hz sensor come back exactly.
TEST(ResultsMsg, HeaderStampIsTheFrameTimeToTheMicrosecond) {
  FrameResults results;
  for (const auto& [t, sec, nsec] : {std::tuple{1700000000.1, 1700000000u, 100000000u},
                                     {1700000000.999999, 1700000000u, 999999000u},
                                     {1700000000.9999996, 1700000001u, 0u},
                                     {12.345678, 12u, 345678000u}}) {
    results.frame.t = t;
    const lintel_msgs::Results msg = to_results_msg(results, ResultFrames{});
    EXPECT_EQ(msg.header.stamp.sec, sec) << t;
    EXPECT_EQ(msg.header.stamp.nsec, nsec) << t;
  }
}

TEST(ResultsMsg, FailedFrameCarriesTheErrorAndNoResults) {
  const Doors doors{full_door()};
  FrameResults results;
  results.frame.frame = 3;
  results.doors = &doors;
  results.error = "node 'crop' (cloud.crop_box): min must not exceed max";
  const lintel_msgs::Results msg = to_results_msg(results, ResultFrames{});
  EXPECT_EQ(msg.error, results.error);
  EXPECT_TRUE(msg.doors.empty());
  EXPECT_EQ(msg.frame, 3);
}

TEST(ResultsMsg, NonFiniteNumbersAndStampsAreRefusedNamingTheField) {
  Door door = full_door();
  door.corners[2].y() = std::numeric_limits<double>::quiet_NaN();
  const Doors doors{full_door(), door};
  FrameResults results;
  results.doors = &doors;
  try {
    to_results_msg(results, ResultFrames{});
    FAIL() << "a NaN corner was converted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("doors[1].corners is not finite"), std::string::npos)
        << e.what();
  }
  results.doors = nullptr;
  results.frame.t = -1;
  EXPECT_THROW(to_results_msg(results, ResultFrames{}), std::invalid_argument);
  results.frame.t = std::numeric_limits<double>::infinity();
  EXPECT_THROW(to_results_msg(results, ResultFrames{}), std::invalid_argument);
}

}  // namespace
}  // namespace lintel::ros1
