#include "ros/results_msg.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace lintel::ros1 {
namespace {

double finite(double value, const std::string& field) {
  if (!std::isfinite(value)) {
    std::ostringstream message;
    message << field << " is not finite (" << value << ")";
    throw std::invalid_argument(message.str());
  }
  return value;
}

// "doors[2]", or "doors[2].width" with a member.
std::string field_name(const char* array, std::size_t index, const char* member = nullptr) {
  std::ostringstream name;
  name << array << '[' << index << ']';
  if (member != nullptr) name << '.' << member;
  return name.str();
}

geometry_msgs::Point point_msg(const Eigen::Vector3d& p, const std::string& field) {
  geometry_msgs::Point out;
  out.x = finite(p.x(), field);
  out.y = finite(p.y(), field);
  out.z = finite(p.z(), field);
  return out;
}

geometry_msgs::Vector3 vector_msg(const Eigen::Vector3d& v, const std::string& field) {
  geometry_msgs::Vector3 out;
  out.x = finite(v.x(), field);
  out.y = finite(v.y(), field);
  out.z = finite(v.z(), field);
  return out;
}

std::int8_t seen_msg(const std::optional<bool>& seen) {
  if (!seen) return lintel_msgs::Door::UNKNOWN;
  return *seen ? lintel_msgs::Door::YES : lintel_msgs::Door::NO;
}

std::optional<bool> seen_of(std::int8_t value) {
  if (value == lintel_msgs::Door::YES) return true;
  if (value == lintel_msgs::Door::NO) return false;
  return std::nullopt;
}

lintel_msgs::Handle handle_msg(const Handle& handle, const std::string& field) {
  lintel_msgs::Handle out;
  out.position = point_msg(handle.position, field + ".position");
  out.axis = vector_msg(handle.axis, field + ".axis");
  out.score = finite(handle.score, field + ".score");
  out.cue = handle.cue;
  out.points = handle.points;
  out.has_orientation = handle.orientation.has_value();
  const Eigen::Quaterniond q = handle.orientation.value_or(Eigen::Quaterniond::Identity());
  out.orientation.x = finite(q.x(), field + ".orientation");
  out.orientation.y = finite(q.y(), field + ".orientation");
  out.orientation.z = finite(q.z(), field + ".orientation");
  out.orientation.w = finite(q.w(), field + ".orientation");
  return out;
}

lintel_msgs::Door door_msg(const Door& door, std::size_t index) {
  lintel_msgs::Door out;
  out.center = point_msg(door.center, field_name("doors", index, "center"));
  out.normal = vector_msg(door.normal, field_name("doors", index, "normal"));
  out.width = finite(door.width, field_name("doors", index, "width"));
  out.height = finite(door.height, field_name("doors", index, "height"));
  for (const Eigen::Vector3d& corner : door.corners)
    out.corners.push_back(point_msg(corner, field_name("doors", index, "corners")));
  out.state = door.state;
  out.angle_deg = finite(door.angle_deg, field_name("doors", index, "angle_deg"));
  out.score = finite(door.score, field_name("doors", index, "score"));
  out.has_handle = door.handle.has_value();
  if (door.handle) out.handle = handle_msg(*door.handle, field_name("doors", index, "handle"));
  out.width_seen = seen_msg(door.width_seen);
  out.height_seen = seen_msg(door.height_seen);
  if (door.track) out.track_status = door.track->status;
  return out;
}

lintel_msgs::Doorway doorway_msg(const Doorway& doorway, std::size_t index) {
  lintel_msgs::Doorway out;
  out.center = point_msg(doorway.center, field_name("doorways", index, "center"));
  out.normal = vector_msg(doorway.normal, field_name("doorways", index, "normal"));
  out.width = finite(doorway.width, field_name("doorways", index, "width"));
  out.score = finite(doorway.score, field_name("doorways", index, "score"));
  return out;
}

lintel_msgs::Box box_msg(const Box& box, std::size_t index) {
  lintel_msgs::Box out;
  out.class_name = box.class_name;
  out.x0 = finite(box.x0, field_name("boxes", index, "xyxy"));
  out.y0 = finite(box.y0, field_name("boxes", index, "xyxy"));
  out.x1 = finite(box.x1, field_name("boxes", index, "xyxy"));
  out.y1 = finite(box.y1, field_name("boxes", index, "xyxy"));
  out.score = finite(box.score, field_name("boxes", index, "score"));
  return out;
}

Eigen::Vector3d point_of(const geometry_msgs::Point& p) {
  return {p.x, p.y, p.z};
}
Eigen::Vector3d vector_of(const geometry_msgs::Vector3& v) {
  return {v.x, v.y, v.z};
}

Handle handle_of(const lintel_msgs::Handle& msg) {
  Handle out;
  out.position = point_of(msg.position);
  out.axis = vector_of(msg.axis);
  out.score = msg.score;
  out.cue = msg.cue;
  out.points = msg.points;
  if (msg.has_orientation)
    out.orientation = Eigen::Quaterniond(msg.orientation.w, msg.orientation.x, msg.orientation.y,
                                         msg.orientation.z);
  return out;
}

}  // namespace

bool results_in_world(const Doors* doors) {
  if (doors == nullptr || doors->empty()) return false;
  const bool world = doors->front().world_frame;
  for (const Door& door : *doors)
    if (door.world_frame != world)
      throw std::invalid_argument("doors mix base-frame and world-frame coordinates");
  return world;
}

std::string results_tf_frame(const FrameResults& results, const ResultFrames& frames) {
  return results_in_world(results.doors) ? frames.world_frame : frames.base_frame;
}

ros::Time frame_stamp(double t) {
  if (!std::isfinite(t) || t < 0) {
    std::ostringstream message;
    message << "frame time t = " << t << " s cannot be a ROS stamp (it must be finite and >= 0)";
    throw std::invalid_argument(message.str());
  }
  // A double holds a stamp near 1.7e9 s to about 0.2 us, so ros::Time(t) would turn
  // 1700000000.1 into ...099999905 ns; rounded to the microsecond, the stamps sensors give (and
  // the simulator's) come back as they were. The input's exact stamp is in `source`.
  const double seconds = std::floor(t);
  auto micros = static_cast<std::int64_t>(std::llround((t - seconds) * 1e6));
  auto sec = static_cast<std::uint32_t>(seconds);
  if (micros >= 1000000) {
    micros -= 1000000;
    ++sec;
  }
  return ros::Time(sec, static_cast<std::uint32_t>(micros * 1000));
}

lintel_msgs::Results to_results_msg(const FrameResults& results, const ResultFrames& frames) {
  lintel_msgs::Results out;
  out.header.stamp = frame_stamp(results.frame.t);
  out.header.frame_id = results_tf_frame(results, frames);
  out.frame = results.frame.frame;
  out.source = results.frame.source;
  out.frame_id = results_in_world(results.doors) ? "world" : "base";
  out.error = results.error;
  if (!results.error.empty()) return out;  // a failed frame carries no results
  if (results.doors)
    for (std::size_t i = 0; i < results.doors->size(); ++i)
      out.doors.push_back(door_msg((*results.doors)[i], i));
  if (results.doorways)
    for (std::size_t i = 0; i < results.doorways->size(); ++i)
      out.doorways.push_back(doorway_msg((*results.doorways)[i], i));
  if (results.handles)
    for (std::size_t i = 0; i < results.handles->size(); ++i)
      out.handles.push_back(handle_msg((*results.handles)[i], field_name("handles", i)));
  if (results.boxes)
    for (std::size_t i = 0; i < results.boxes->size(); ++i)
      out.boxes.push_back(box_msg((*results.boxes)[i], i));
  return out;
}

DecodedResults from_results_msg(const lintel_msgs::Results& msg) {
  DecodedResults out;
  out.frame.frame = msg.frame;
  out.frame.t = msg.header.stamp.toSec();
  out.frame.source = msg.source;
  out.tf_frame = msg.header.frame_id;
  out.error = msg.error;
  const bool world = msg.frame_id == "world";
  for (const lintel_msgs::Door& d : msg.doors) {
    Door door;
    door.center = point_of(d.center);
    door.normal = vector_of(d.normal);
    door.width = d.width;
    door.height = d.height;
    for (const geometry_msgs::Point& corner : d.corners) door.corners.push_back(point_of(corner));
    door.state = d.state;
    door.angle_deg = d.angle_deg;
    door.score = d.score;
    if (d.has_handle) door.handle = handle_of(d.handle);
    door.width_seen = seen_of(d.width_seen);
    door.height_seen = seen_of(d.height_seen);
    if (!d.track_status.empty()) {
      door.track = DoorTrack{};
      door.track->status = d.track_status;
    }
    door.world_frame = world;
    out.doors.push_back(std::move(door));
  }
  for (const lintel_msgs::Doorway& d : msg.doorways)
    out.doorways.push_back({point_of(d.center), vector_of(d.normal), d.width, d.score});
  for (const lintel_msgs::Handle& h : msg.handles) out.handles.push_back(handle_of(h));
  for (const lintel_msgs::Box& b : msg.boxes)
    out.boxes.push_back({b.class_name, b.x0, b.y0, b.x1, b.y1, b.score});
  return out;
}

}  // namespace lintel::ros1
