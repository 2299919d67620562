// groundtruth.json from the tag measurements (docs/formats.md "Ground truth" and its `tag_door`
// extension), and the careful atomic writer.

#include <cmath>
#include <fstream>

#include "graph/atomic_file.hpp"
#include "groundtruth/tag_groundtruth.hpp"

namespace lintel::groundtruth {
namespace {

constexpr const char* kGenerator = "lintel groundtruth";

nlohmann::json vec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

nlohmann::json corners_json(const std::array<Eigen::Vector3d, 4>& c) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& p : c) a.push_back(vec(p));
  return a;
}

nlohmann::json pose_json(const Eigen::Isometry3d& T) {
  Eigen::Quaterniond q(T.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1;
  return {{"xyz", vec(T.translation())}, {"quat_xyzw", {q.x(), q.y(), q.z(), q.w()}}};
}

std::string state_of(double angle_deg) {
  return angle_deg < 2 ? "closed" : angle_deg <= 45 ? "ajar" : "open";
}

Eigen::Vector3d centre(const std::array<Eigen::Vector3d, 4>& c) {
  return 0.25 * (c[0] + c[1] + c[2] + c[3]);
}

// Fraction of a 16 x 24 grid on the leaf that projects into the image in front of the camera
// (no occlusion test: nothing but the tags is known about the scene).
double in_view(const TagGroundTruth& gt, const std::array<Eigen::Vector3d, 4>& c,
               const Eigen::Isometry3d& T_world_camera) {
  const Eigen::Isometry3d T_camera_world = T_world_camera.inverse();
  int inside = 0;
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 24; ++j) {
      const Eigen::Vector3d p =
          T_camera_world * (c[0] + (i + 0.5) / 16 * (c[1] - c[0]) + (j + 0.5) / 24 * (c[3] - c[0]));
      if (p.z() <= 0.05) continue;
      const double u = gt.camera.fx * p.x() / p.z() + gt.camera.cx,
                   v = gt.camera.fy * p.y() / p.z() + gt.camera.cy;
      inside += u >= -0.5 && v >= -0.5 && u < gt.image_width - 0.5 && v < gt.image_height - 0.5;
    }
  return inside / (16.0 * 24.0);
}

nlohmann::json door_json(const TagGroundTruth& gt) {
  const StaticDoor& d = gt.door;
  const auto& L = gt.layout;
  const double angle = d.opening_angle_deg;
  return {{"id", L.door_id},
          {"corners", corners_json(d.corners)},
          {"opening_corners", corners_json(d.opening_corners)},
          {"center", vec(centre(d.corners))},
          {"normal", vec(d.normal)},
          {"width", L.width},
          {"height", L.height},
          {"hinge_axis", {{"point", vec(d.corners[0])}, {"direction", vec(d.up)}}},
          {"hinge_side", L.hinge},
          {"opening_angle_deg", angle},
          {"state", state_of(angle)},
          {"handle", nullptr}};
}

nlohmann::json measurement_json(const TagGroundTruth& gt, const DoorFrameMeasurement& m) {
  std::array<Eigen::Vector3d, 4> world, camera;
  const auto door = gt.layout.door_corners();
  for (std::size_t i = 0; i < 4; ++i)
    world[i] = m.T_world_door * door[i], camera[i] = m.T_camera_door * door[i];
  const auto opt = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  return {{"corners", corners_json(world)},
          {"corners_camera", corners_json(camera)},
          {"center", vec(centre(world))},
          {"normal", vec(m.T_world_door.linear().col(2))},
          {"width", gt.layout.width},
          {"height", gt.layout.height},
          {"hinge_angle_deg", opt(m.hinge_angle_deg)},
          {"rms_px", m.rms_px},
          {"max_px", m.max_px},
          {"smoothed",
           {{"corners", corners_json(m.smoothed_corners)},
            {"center", vec(centre(m.smoothed_corners))},
            {"normal", vec(m.smoothed_normal)},
            {"hinge_angle_deg", opt(m.smoothed_hinge_angle_deg)},
            {"measurements", m.smoothed_from}}}};
}

}  // namespace

nlohmann::json groundtruth_json(const TagGroundTruth& gt) {
  nlohmann::json root;
  root["format"] = "lintel-groundtruth";
  root["version"] = 1;
  root["scenario"] = gt.scenario;
  root["doors"] = nlohmann::json::array();
  if (gt.door.found) root["doors"].push_back(door_json(gt));
  root["doorways"] = nlohmann::json::array();
  nlohmann::json frames = nlohmann::json::array(), tag_frames = nlohmann::json::array();
  for (const auto& m : gt.frames) {
    nlohmann::json f = {
        {"frame", m.frame}, {"t", m.t}, {"T_world_base", pose_json(m.T_world_base)}};
    f["sensors"][gt.layout.sensor]["T_world_sensor"] = pose_json(m.T_world_camera);
    f["visible"] = nlohmann::json::object();
    if (gt.door.found) {
      const auto& leaf = m.measured ? m.smoothed_corners : gt.door.corners;
      f["visible"][gt.layout.door_id] = in_view(gt, leaf, m.T_world_camera);
    }
    frames.push_back(f);
    tag_frames.push_back(
        {{"frame", m.frame},
         {"t", m.t},
         {"leaf_tags", m.leaf_tags},
         {"frame_tags", m.frame_tags},
         {"door", m.measured ? measurement_json(gt, m) : nlohmann::json(nullptr)}});
  }
  root["frames"] = frames;
  const auto& p = gt.layout.detector;
  root["tag_door"] = {{"generator", kGenerator},
                      {"layout", gt.layout.file.string()},
                      {"door", gt.layout.door_id},
                      {"sensor", gt.layout.sensor},
                      {"family", gt.layout.family},
                      {"odometry", gt.has_odometry},
                      {"hinge_reference", gt.hinge_reference},
                      {"smoothing_window", gt.layout.smoothing_window},
                      {"static_frames", gt.door.frames},
                      {"detector",
                       {{"decimation", p.decimation},
                        {"blur", p.blur},
                        {"threads", p.threads},
                        {"refine_edges", p.refine_edges},
                        {"max_hamming", p.max_hamming},
                        {"subpixel", p.subpixel},
                        {"srgb", p.srgb}}},
                      {"frames", tag_frames}};
  return root;
}

std::filesystem::path write_groundtruth_file(const nlohmann::json& json,
                                             const std::filesystem::path& out, bool force) {
  namespace fs = std::filesystem;
  fs::path backup;
  if (fs::exists(out)) {
    bool ours = false;
    if (std::ifstream in(out); in) {
      const auto old = nlohmann::json::parse(in, nullptr, false);
      ours = old.is_object() && old.contains("tag_door") && old["tag_door"].is_object() &&
             old["tag_door"].value("generator", "") == kGenerator;
    }
    if (!ours && !force)
      throw TagError(
          out.string() +
          " exists and was not written by lintel groundtruth (a simulator's ground truth?); "
          "give --out FILE to write elsewhere, or --force to replace it (the old file is kept as "
          ".bak)");
    if (!ours) {
      backup = fs::path(out.string() + ".bak");
      for (int n = 1; fs::exists(backup); ++n)
        backup = fs::path(out.string() + ".bak." + std::to_string(n));
    }
  }
  std::error_code ec;
  if (!backup.empty()) {
    fs::copy_file(out, backup, ec);  // copy, so `out` is never missing
    if (ec) throw TagError(backup.string() + ": cannot keep the old ground truth: " + ec.message());
  }
  try {
    write_file_atomically(out, json.dump(1) + "\n");
  } catch (const FileWriteError& error) {
    throw TagError(error.what());
  }
  return backup;
}

}  // namespace lintel::groundtruth
