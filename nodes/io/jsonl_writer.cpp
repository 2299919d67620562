#include "nodes/io/jsonl_writer.hpp"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "graph/node.hpp"
#include "nodes/cloud/dispatch.hpp"
#include "nodes/common/types.hpp"

namespace lintel::io {
namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

// Non-finite numbers would be written as null and break readers that expect numbers, so
// they are refused with the name of the field instead.
double finite(double value, const std::string& field) {
  if (!std::isfinite(value))
    throw graph::NodeError("jsonl_sink: " + field + " is not finite (" + std::to_string(value) +
                           ")");
  return value;
}

ordered_json vec3(const Eigen::Vector3d& v, const std::string& field) {
  return ordered_json::array({finite(v.x(), field), finite(v.y(), field), finite(v.z(), field)});
}

ordered_json handle_json(const Handle& handle, const std::string& field) {
  ordered_json out;
  out["position"] = vec3(handle.position, field + ".position");
  out["axis"] = vec3(handle.axis, field + ".axis");
  out["score"] = finite(handle.score, field + ".score");
  if (!handle.cue.empty()) out["cue"] = handle.cue;
  if (handle.points > 0) out["points"] = handle.points;
  if (!handle.side.empty()) out["side"] = handle.side;
  if (handle.orientation) {
    const Eigen::Quaterniond& q = *handle.orientation;
    const std::string where = field + ".orientation";
    out["orientation"] = ordered_json::array(
        {finite(q.x(), where), finite(q.y(), where), finite(q.z(), where), finite(q.w(), where)});
  }
  return out;
}

ordered_json track_json(const DoorTrack& track, const std::string& field) {
  ordered_json out;
  out["status"] = track.status;
  out["iou"] = track.iou ? ordered_json(finite(*track.iou, field + ".iou")) : ordered_json();
  out["measurements"] = track.measurements;
  out["strategy"] = track.strategy;
  out["hinge"] = track.hinge;
  out["complete"] = track.complete;
  out["updated_blocks"] = track.updated_blocks;
  out["gated_blocks"] = track.gated_blocks;
  out["handle_in_door"] =
      track.handle_known ? vec3(track.handle_in_door, field + ".handle_in_door") : ordered_json();
  return out;
}

ordered_json door_json(const Door& door, const std::string& field) {
  ordered_json out;
  out["center"] = vec3(door.center, field + ".center");
  out["normal"] = vec3(door.normal, field + ".normal");
  out["width"] = finite(door.width, field + ".width");
  out["height"] = finite(door.height, field + ".height");
  ordered_json corners = ordered_json::array();
  for (std::size_t i = 0; i < door.corners.size(); ++i)
    corners.push_back(vec3(door.corners[i], field + ".corners[" + std::to_string(i) + "]"));
  out["corners"] = std::move(corners);
  out["state"] = door.state;
  out["angle_deg"] = finite(door.angle_deg, field + ".angle_deg");
  out["score"] = finite(door.score, field + ".score");
  out["handle"] = door.handle ? handle_json(*door.handle, field + ".handle") : ordered_json();
  if (door.width_seen) out["width_seen"] = *door.width_seen;
  if (door.height_seen) out["height_seen"] = *door.height_seen;
  if (door.attributes) {
    const DoorAttributes& a = *door.attributes;
    const std::string where = field + ".attributes";
    out["attributes"] = {{"u_min", finite(a.u_min, where)},
                         {"u_max", finite(a.u_max, where)},
                         {"z_min", finite(a.z_min, where)},
                         {"z_max", finite(a.z_max, where)},
                         {"area_m2", finite(a.area_m2, where)},
                         {"inliers", a.inliers},
                         {"left_edge_height", finite(a.left_edge_height, where)},
                         {"right_edge_height", finite(a.right_edge_height, where)},
                         {"wall_seen", a.wall_seen}};
  }
  if (door.track) out["track"] = track_json(*door.track, field + ".track");
  return out;
}

ordered_json doorway_json(const Doorway& doorway, const std::string& field) {
  ordered_json out;
  out["center"] = vec3(doorway.center, field + ".center");
  out["normal"] = vec3(doorway.normal, field + ".normal");
  out["width"] = finite(doorway.width, field + ".width");
  out["score"] = finite(doorway.score, field + ".score");
  return out;
}

ordered_json box_json(const Box& box, const std::string& field) {
  ordered_json out;
  out["class"] = box.class_name;
  out["xyxy"] =
      ordered_json::array({finite(box.x0, field + ".xyxy"), finite(box.y0, field + ".xyxy"),
                           finite(box.x1, field + ".xyxy"), finite(box.y1, field + ".xyxy")});
  out["score"] = finite(box.score, field + ".score");
  return out;
}

template <class T, class ToJson>
ordered_json array_json(const std::vector<T>* items, const std::string& name, ToJson to_json) {
  ordered_json out = ordered_json::array();
  if (items == nullptr) return out;
  for (std::size_t i = 0; i < items->size(); ++i)
    out.push_back(to_json((*items)[i], name + "[" + std::to_string(i) + "]"));
  return out;
}

ordered_json frame_header(const graph::FrameInfo& frame) {
  ordered_json out;
  out["frame"] = frame.frame;
  out["t"] = std::isfinite(frame.t) ? frame.t : 0.0;
  out["source"] = frame.source;
  return out;
}

ordered_json point_json(const std::optional<std::array<double, 3>>& p) {
  if (!p) return nullptr;
  return ordered_json::array({(*p)[0], (*p)[1], (*p)[2]});
}

}  // namespace

CloudSummary summarize_cloud(const graph::Packet& packet) {
  return cloud::visit_cloud_or_normals(packet, [](const auto& cloud) {
    CloudSummary summary;
    summary.points = cloud.size();
    summary.width = cloud.width;
    summary.height = cloud.height;
    constexpr double kInf = std::numeric_limits<double>::infinity();
    std::array<double, 3> lo{kInf, kInf, kInf}, hi{-kInf, -kInf, -kInf};
    for (const auto& p : cloud) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
      ++summary.finite;
      const std::array<double, 3> xyz{p.x, p.y, p.z};
      for (int i = 0; i < 3; ++i) {
        lo[i] = std::min(lo[i], xyz[i]);
        hi[i] = std::max(hi[i], xyz[i]);
      }
    }
    if (summary.finite > 0) {
      summary.min = lo;
      summary.max = hi;
    }
    return summary;
  });
}

std::string result_line(const graph::FrameInfo& frame, const Doors* doors, const Doorways* doorways,
                        const Handles* handles, const Boxes* boxes, const CloudSummary* cloud) {
  ordered_json line = frame_header(frame);
  // The frame the coordinates are in (docs/formats.md, `frame_id`): world when the doors say
  // so, which they must all say alike.
  bool world = false;
  if (doors != nullptr && !doors->empty()) {
    world = doors->front().world_frame;
    for (const Door& d : *doors)
      if (d.world_frame != world)
        throw graph::NodeError("jsonl_sink: doors mix base-frame and world-frame coordinates");
  }
  line["frame_id"] = world ? "world" : "base";
  line["doors"] = array_json(doors, "doors", door_json);
  line["doorways"] = array_json(doorways, "doorways", doorway_json);
  line["handles"] = array_json(handles, "handles", handle_json);
  line["boxes"] = array_json(boxes, "boxes", box_json);
  if (cloud != nullptr) {
    ordered_json summary;
    summary["points"] = cloud->points;
    summary["finite"] = cloud->finite;
    summary["width"] = cloud->width;
    summary["height"] = cloud->height;
    summary["min"] = point_json(cloud->min);
    summary["max"] = point_json(cloud->max);
    line["cloud"] = std::move(summary);
  }
  return line.dump();
}

std::string failed_frame_line(const graph::FrameInfo& frame, const std::string& error) {
  ordered_json line = frame_header(frame);
  line["error"] = error;
  // Replace invalid UTF-8 (e.g. from a file name in an error) instead of throwing.
  return line.dump(-1, ' ', false, ordered_json::error_handler_t::replace);
}

JsonlWriter::JsonlWriter(fs::path path) : path_(std::move(path)) {
  if (path_.empty()) throw graph::NodeError("no output file: pass --output FILE");
  std::error_code ec;
  if (path_.has_parent_path()) fs::create_directories(path_.parent_path(), ec);
  if (ec)
    throw graph::NodeError(path_.parent_path().string() +
                           ": cannot create folder: " + ec.message());
  out_.open(partial_path(), std::ios::out | std::ios::trunc);
  if (!out_) throw graph::NodeError(partial_path().string() + ": cannot open for writing");
  // A results file left by an earlier run must not survive a run that then aborts: beside
  // the new <path>.partial it would look like this run's complete output.
  fs::remove(path_, ec);
}

fs::path JsonlWriter::partial_path() const {
  fs::path partial = path_;
  partial += ".partial";
  return partial;
}

void JsonlWriter::write(const std::string& line) {
  out_ << line << '\n';
  out_.flush();
  if (!out_) throw graph::NodeError(partial_path().string() + ": write failed (disk full?)");
}

void JsonlWriter::finish(bool complete) {
  if (finished_) return;
  finished_ = true;
  out_.close();
  if (!complete) return;  // keep <path>.partial: the run did not finish
  if (out_.fail()) throw graph::NodeError(partial_path().string() + ": closing failed");
  std::error_code ec;
  fs::rename(partial_path(), path_, ec);  // atomic on one file system (POSIX rename)
  if (ec)
    throw graph::NodeError("cannot rename " + partial_path().string() + " to " + path_.string() +
                           ": " + ec.message());
}

}  // namespace lintel::io
