#include "ros/markers.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "ros/results_msg.hpp"

namespace lintel::ros1 {
namespace {

using visualization_msgs::Marker;

const Eigen::Vector3d kUp = Eigen::Vector3d::UnitZ();

geometry_msgs::Point point(const Eigen::Vector3d& p) {
  geometry_msgs::Point out;
  out.x = p.x();
  out.y = p.y();
  out.z = p.z();
  return out;
}

// The horizontal direction in a plane with this normal (a door leaf, a doorway): up x normal,
// or x when the normal is vertical.
Eigen::Vector3d along_plane(const Eigen::Vector3d& normal) {
  const Eigen::Vector3d u = kUp.cross(normal);
  return u.norm() > 1e-9 ? Eigen::Vector3d(u.normalized()) : Eigen::Vector3d::UnitX();
}

Eigen::Vector3d unit_or(const Eigen::Vector3d& v, const Eigen::Vector3d& fallback) {
  return v.norm() > 1e-9 ? Eigen::Vector3d(v.normalized()) : fallback;
}

class MarkerBuilder {
 public:
  MarkerBuilder(const std_msgs::Header& header, visualization_msgs::MarkerArray& array)
      : header_(header), array_(array) {}

  Marker& add(const char* ns, std::int32_t type, const std::array<float, 4>& rgba) {
    Marker marker;
    marker.header = header_;
    marker.ns = ns;
    marker.id = next_id_[ns]++;
    marker.type = type;
    marker.action = Marker::ADD;
    marker.pose.orientation.w = 1.0;  // identity: points are in the header's frame
    marker.color.r = rgba[0];
    marker.color.g = rgba[1];
    marker.color.b = rgba[2];
    marker.color.a = rgba[3];
    marker.frame_locked = false;
    array_.markers.push_back(std::move(marker));
    return array_.markers.back();
  }

  void arrow(const char* ns, const Eigen::Vector3d& from, const Eigen::Vector3d& to, double shaft_m,
             const std::array<float, 4>& rgba) {
    Marker& m = add(ns, Marker::ARROW, rgba);
    m.points = {point(from), point(to)};
    m.scale.x = shaft_m;                   // shaft diameter
    m.scale.y = 2.0 * shaft_m;             // head diameter
    m.scale.z = 0.3 * (to - from).norm();  // head length
  }

  void text(const char* ns, const Eigen::Vector3d& at, const std::string& label, double height_m,
            const std::array<float, 4>& rgba) {
    Marker& m = add(ns, Marker::TEXT_VIEW_FACING, rgba);
    m.pose.position = point(at);
    m.scale.z = height_m;
    m.text = label;
  }

 private:
  const std_msgs::Header& header_;
  visualization_msgs::MarkerArray& array_;
  std::map<std::string, std::int32_t> next_id_;
};

void add_handle(MarkerBuilder& builder, const Handle& handle, const MarkerStyle& style) {
  const std::array<float, 4> yellow{1.0F, 0.85F, 0.1F, 1.0F};
  Marker& sphere = builder.add(marker_ns::kHandles, Marker::SPHERE, yellow);
  sphere.pose.position = point(handle.position);
  sphere.scale.x = sphere.scale.y = sphere.scale.z = style.handle_diameter_m;
  const Eigen::Vector3d axis = unit_or(handle.axis, Eigen::Vector3d::UnitY());
  builder.arrow(marker_ns::kHandleAxes, handle.position,
                handle.position + style.handle_axis_length_m * axis, 0.4 * style.line_width_m,
                yellow);
}

}  // namespace

std::array<float, 4> state_colour(const std::string& state) {
  if (state == "closed") return {0.9F, 0.2F, 0.2F, 1.0F};
  if (state == "ajar") return {1.0F, 0.6F, 0.0F, 1.0F};
  if (state == "open") return {0.2F, 0.8F, 0.3F, 1.0F};
  return {0.6F, 0.6F, 0.6F, 1.0F};
}

std::string door_label(const Door& door) {
  std::ostringstream label;
  label << door.state << ' ' << std::lround(door.angle_deg) << "\u00b0";
  return label.str();
}

std::array<Eigen::Vector3d, 4> leaf_outline(const Door& door) {
  if (door.corners.size() == 4)
    return {door.corners[0], door.corners[1], door.corners[2], door.corners[3]};
  // Standing in front of the leaf (looking along -normal), u = up x normal points to the
  // viewer's right and v = normal x u up the leaf.
  const Eigen::Vector3d normal = unit_or(door.normal, Eigen::Vector3d::UnitX());
  const Eigen::Vector3d u = along_plane(normal);
  const Eigen::Vector3d v = normal.cross(u).normalized();  // up in the leaf plane
  const Eigen::Vector3d half_w = 0.5 * door.width * u;
  const Eigen::Vector3d half_h = 0.5 * door.height * v;
  return {door.center - half_w - half_h, door.center + half_w - half_h,
          door.center + half_w + half_h, door.center - half_w + half_h};
}

visualization_msgs::MarkerArray results_markers(const FrameResults& results,
                                                const ResultFrames& frames,
                                                const MarkerStyle& style) {
  visualization_msgs::MarkerArray array;
  std_msgs::Header header;
  header.stamp = frame_stamp(results.frame.t);
  header.frame_id = results_tf_frame(results, frames);

  Marker clear;
  clear.header = header;
  clear.action = Marker::DELETEALL;
  clear.pose.orientation.w = 1.0;
  array.markers.push_back(clear);
  if (!results.error.empty()) return array;

  MarkerBuilder builder(header, array);
  if (results.doors) {
    for (const Door& door : *results.doors) {
      const std::array<float, 4> colour = state_colour(door.state);
      const std::array<Eigen::Vector3d, 4> outline = leaf_outline(door);
      Marker& leaf = builder.add(marker_ns::kDoors, Marker::LINE_STRIP, colour);
      for (const Eigen::Vector3d& corner : outline) leaf.points.push_back(point(corner));
      leaf.points.push_back(point(outline[0]));  // closed
      leaf.scale.x = style.line_width_m;

      const Eigen::Vector3d normal = unit_or(door.normal, Eigen::Vector3d::UnitX());
      builder.arrow(marker_ns::kDoorNormals, door.center,
                    door.center + style.normal_length_m * normal, style.line_width_m, colour);
      double top = door.center.z() + 0.5 * door.height;
      for (const Eigen::Vector3d& corner : outline) top = std::max(top, corner.z());
      const Eigen::Vector3d label_at(door.center.x(), door.center.y(), top + style.label_above_m);
      builder.text(marker_ns::kDoorLabels, label_at, door_label(door), style.text_height_m, colour);
    }
    for (const Door& door : *results.doors)
      if (door.handle) add_handle(builder, *door.handle, style);
  }
  if (results.handles)
    for (const Handle& handle : *results.handles) add_handle(builder, handle, style);
  if (results.doorways) {
    const std::array<float, 4> cyan{0.0F, 0.75F, 1.0F, 1.0F};
    for (const Doorway& doorway : *results.doorways) {
      const Eigen::Vector3d u = along_plane(unit_or(doorway.normal, Eigen::Vector3d::UnitX()));
      Marker& strip = builder.add(marker_ns::kDoorways, Marker::LINE_STRIP, cyan);
      strip.points = {point(doorway.center - 0.5 * doorway.width * u),
                      point(doorway.center + 0.5 * doorway.width * u)};
      strip.scale.x = 2.0 * style.line_width_m;
      std::ostringstream label;
      label.setf(std::ios::fixed);
      label.precision(2);
      label << "doorway " << doorway.width << " m";
      builder.text(marker_ns::kDoorwayLabels, doorway.center + style.label_above_m * kUp,
                   label.str(), style.text_height_m, cyan);
    }
  }
  return array;
}

}  // namespace lintel::ros1
