// simulate(): load the scenario, build the scene, then per frame place the robot, render every
// sensor, measure visibility and append frames.csv / ground-truth rows; finally write
// sensor.yaml, frames.csv and groundtruth.json and move OUT.partial to OUT.
#include "sim/simulate.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "sim/dataset_writer.hpp"
#include "sim/groundtruth.hpp"
#include "sim/image_labels.hpp"
#include "sim/output_folder.hpp"
#include "sim/rng.hpp"
#include "sim/scenario.hpp"

namespace lintel::sim {
namespace {

namespace fs = std::filesystem;
using Eigen::Isometry3d;

std::string frame_file(const std::string& folder, int frame, const char* extension) {
  char name[32];
  std::snprintf(name, sizeof name, "%06d.%s", frame, extension);
  return folder + "/" + name;
}

std::string csv_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", value == 0 ? 0.0 : value);
  return text;
}

Mount right_of(const Mount& left, double baseline) {
  Mount right = left;
  const Eigen::Vector3d offset = left.T_base_sensor().linear() * Eigen::Vector3d(baseline, 0, 0);
  for (int i = 0; i < 3; ++i) right.xyz[static_cast<std::size_t>(i)] += offset[i];
  return right;
}

bool in_image(const Pinhole& k, const Eigen::Vector3d& p, double min_z, double max_z) {
  if (p.z() < min_z || p.z() > max_z) return false;
  Eigen::Vector2d pixel;
  return project(k, p, pixel) && pixel.x() >= -0.5 && pixel.y() >= -0.5 &&
         pixel.x() < k.width - 0.5 && pixel.y() < k.height - 0.5;
}

FieldOfView main_fov(const Scenario& s) {
  if (s.main_sensor == "depth")
    return [k = s.depth->camera, lo = s.depth->min_range,
            hi = s.depth->max_range](const Eigen::Vector3d& p) { return in_image(k, p, lo, hi); };
  if (s.main_sensor == "laser")
    return [l = *s.laser](const Eigen::Vector3d& p) {
      constexpr double kDeg = 3.14159265358979323846 / 180.0;
      const double range = p.norm();
      if (range < l.min_range || range > l.max_range) return false;
      if (std::fabs(std::atan2(p.y(), p.x())) > l.fov_deg / 2 * kDeg) return false;
      if (std::fabs(p.x()) < 1e-6) return true;
      const double tilt = std::atan(-p.z() / p.x());
      return tilt >= l.tilt_min_deg * kDeg - 1e-9 && tilt <= l.tilt_max_deg * kDeg + 1e-9;
    };
  const CameraSpec& c = s.main_sensor == "color" ? *s.color : *s.stereo;
  return [k = c.camera](const Eigen::Vector3d& p) { return in_image(k, p, 0.05, 1e3); };
}

// The scenario sensor behind a dataset sensor name.
std::string scenario_sensor(const Scenario& s, const std::string& dataset_name) {
  if (dataset_name == "cloud") return s.laser ? "laser" : "depth";
  if (dataset_name == "left" || dataset_name == "right") return "stereo";
  return dataset_name;
}

// T_base_sensor at a (fractional) frame: the mount, or for sensors on the arm T_base_ee * mount.
Isometry3d in_base(const Scenario& s, const std::string& sensor, const Mount& mount, double frame,
                   int frames) {
  if (s.arm && s.arm->carries(sensor)) return s.arm->at(frame, frames) * mount.T_base_sensor();
  return mount.T_base_sensor();
}

Mount main_mount(const Scenario& s) {
  if (s.main_sensor == "depth") return s.depth->mount;
  if (s.main_sensor == "laser") return s.laser->mount;
  return s.main_sensor == "color" ? s.color->mount : s.stereo->mount;
}

std::vector<SensorEntry> sensor_entries(const Scenario& s) {
  std::vector<SensorEntry> entries;
  if (s.laser) entries.push_back({"cloud", "laser", s.laser->mount, nullptr, false, 0});
  if (s.depth) {
    if (!s.laser)
      entries.push_back(
          {"cloud", "camera_depth_optical", s.depth->mount, &s.depth->camera, false, 0});
    entries.push_back({"depth", "camera_depth_optical", s.depth->mount, &s.depth->camera, true, 0});
  }
  if (s.color)
    entries.push_back(
        {"color", "camera_color_optical", s.color->mount, &s.color->camera, false, 0});
  if (s.stereo) {
    entries.push_back(
        {"left", "left_optical", s.stereo->mount, &s.stereo->camera, false, s.stereo->baseline});
    entries.push_back({"right", "right_optical", right_of(s.stereo->mount, s.stereo->baseline),
                       &s.stereo->camera, false, s.stereo->baseline});
  }
  for (SensorEntry& e : entries) e.on_arm = s.arm && s.arm->carries(scenario_sensor(s, e.name));
  return entries;
}

void check_unique_ids(const Scenario& s, const Scene& scene) {
  std::set<std::string> ids;
  const auto add = [&](const std::string& id) {
    if (!ids.insert(id).second)
      throw SimError(s.file + ": error: id '" + id +
                     "' is used by two doors/doorways; ids must be unique");
  };
  for (const auto& d : scene.doors) add(d.id);
  for (const auto& w : scene.doorways) add(w.id);
}

// Camera poses over the exposure ending at `frame` (one pose without motion blur).
std::vector<Isometry3d> exposure_poses(const Scenario& s, const CameraSpec& c,
                                       const std::string& sensor, const Mount& mount, int frame,
                                       int frames) {
  std::vector<Isometry3d> poses;
  const int n = std::max(1, c.blur_samples);
  for (int i = 0; i < n; ++i) {
    const double back = n == 1 ? 0.0 : c.exposure_s * s.rate_hz * (1.0 - double(i) / (n - 1));
    const double at = s.trajectory.type == "grid" ? frame : std::max(0.0, frame - back);
    poses.push_back(base_pose(s.trajectory, at, frames) * in_base(s, sensor, mount, at, frames));
  }
  return poses;
}

// frames[].handles_in_view: for each camera, the doors whose handle grasp point it sees
// (point_in_view, the pose of frames[].sensors); the depth camera within its range.
void add_handles_in_view(const Scenario& s, const Scene& scene, const World& world,
                         const Isometry3d& T_scene_base, int k, int frames, GroundTruthFrame& gt) {
  const bool any_handle = std::any_of(scene.doors.begin(), scene.doors.end(),
                                      [](const DoorTruth& d) { return d.handle.has_value(); });
  if (!any_handle) return;
  for (const SensorEntry& e : sensor_entries(s)) {
    if (e.camera == nullptr || e.name == "cloud") continue;
    const bool depth = e.name == "depth";
    const double min_z = depth ? s.depth->min_range : 0.05,
                 max_z = depth ? s.depth->max_range : 1e3;
    const Isometry3d T_scene_camera =
        T_scene_base * in_base(s, scenario_sensor(s, e.name), e.mount, k, frames);
    std::vector<std::string> ids;
    for (const DoorTruth& d : scene.doors)
      if (d.handle && point_in_view(world, d.handle->position, {d.handle_object}, T_scene_camera,
                                    *e.camera, min_z, max_z))
        ids.push_back(d.id);
    gt.handles_in_view.emplace_back(e.name, std::move(ids));
  }
}

}  // namespace

SimSummary simulate(const std::string& scenario_path, const std::string& out_dir,
                    const SimOptions& options) {
  const Scenario s = load_scenario(scenario_path);
  const int frames = options.frames.value_or(s.frames);
  if (frames < 1) throw SimError("frames must be >= 1, got " + std::to_string(frames));
  Scene scene;
  try {
    build_scene(s.scene, scene);
  } catch (const std::invalid_argument& e) {
    throw SimError(s.file + ": error: " + e.what());
  }
  check_unique_ids(s, scene);

  OutputFolder out(out_dir);
  const std::vector<SensorEntry> entries = sensor_entries(s);
  for (const SensorEntry& e : entries) out.make_folder(e.name);
  if (s.color || s.stereo) {
    out.make_folder("labels");
    out.write_text("labels/classes.txt", kLabelClasses);
  }

  std::vector<Isometry3d> T_scene_base;
  for (int k = 0; k < frames; ++k) T_scene_base.push_back(base_pose(s.trajectory, k, frames));
  const Isometry3d T_world_scene = T_scene_base.front().inverse();
  std::vector<Isometry3d> truth;
  for (const Isometry3d& T : T_scene_base) truth.push_back(T_world_scene * T);
  const std::vector<Isometry3d> odometry = drifting_odometry(truth, s.odometry, options.seed);

  // Doorway normals point from the sensor side (at frame 0) through the opening.
  const Eigen::Vector3d sensor0 =
      (T_scene_base.front() * in_base(s, s.main_sensor, main_mount(s), 0, frames)).translation();
  for (DoorwayTruth& w : scene.doorways)
    if ((sensor0 - w.center).dot(w.normal) > 0) w.normal = -w.normal;
  const FieldOfView fov = main_fov(s);

  std::string csv = "frame,t,cloud,depth,color,left,right,x,y,z,qx,qy,qz,qw\n";
  std::string robot_csv = "frame,x,y,z,qx,qy,qz,qw\n";  // arm only: true T_base_ee
  std::vector<GroundTruthFrame> gt_frames;
  for (int k = 0; k < frames; ++k) {
    const double t = k / s.rate_hz;
    const World world(scene, t);
    std::map<std::string, std::string> files;
    GroundTruthFrame gt;
    gt.frame = k;
    gt.t = t;
    gt.T_world_base = truth[static_cast<std::size_t>(k)];
    for (const SensorEntry& e : entries)
      gt.T_world_sensor.emplace_back(
          e.name, gt.T_world_base * in_base(s, scenario_sensor(s, e.name), e.mount, k, frames));
    const Isometry3d& base = T_scene_base[static_cast<std::size_t>(k)];
    if (s.depth) {
      const DepthImage depth = render_depth(
          world, *s.depth, base * in_base(s, "depth", s.depth->mount, k, frames), options.seed, k);
      files["depth"] = frame_file("depth", k, "png");
      write_depth_png(out.partial() / files["depth"], depth);
      if (!s.laser) {
        files["cloud"] = frame_file("cloud", k, "pcd");
        write_depth_cloud(out.partial() / files["cloud"], depth, s.depth->camera);
      }
    }
    if (s.laser) {
      files["cloud"] = frame_file("cloud", k, "pcd");
      std::vector<int> hits;
      write_laser_cloud(
          out.partial() / files["cloud"],
          render_laser(world, *s.laser, base * in_base(s, "laser", s.laser->mount, k, frames),
                       options.seed, k, &hits));
      for (const DoorTruth& d : scene.doors)
        if (d.handle_object >= 0)
          gt.handle_hits.emplace_back(d.id, static_cast<std::size_t>(d.handle_object) < hits.size()
                                                ? hits[static_cast<std::size_t>(d.handle_object)]
                                                : 0);
    }
    if (s.color) {
      files["color"] = frame_file("color", k, "png");
      write_color_png(out.partial() / files["color"],
                      render_color(world, *s.color,
                                   exposure_poses(s, *s.color, "color", s.color->mount, k, frames),
                                   options.seed, k, kColorStream));
    }
    if (s.stereo) {
      const Mount right = right_of(s.stereo->mount, s.stereo->baseline);
      files["left"] = frame_file("left", k, "png");
      files["right"] = frame_file("right", k, "png");
      write_color_png(
          out.partial() / files["left"],
          render_color(world, *s.stereo,
                       exposure_poses(s, *s.stereo, "stereo", s.stereo->mount, k, frames),
                       options.seed, k, kLeftStream));
      write_color_png(
          out.partial() / files["right"],
          render_color(world, *s.stereo, exposure_poses(s, *s.stereo, "stereo", right, k, frames),
                       options.seed, k, kRightStream));
    }
    // 2D labels for the colour camera, else the left stereo camera (docs/sim.md).
    if (const CameraSpec* labelled = s.color ? &*s.color : (s.stereo ? &*s.stereo : nullptr)) {
      const char* sensor = s.color ? "color" : "stereo";
      const Isometry3d T_scene_camera =
          exposure_poses(s, *labelled, sensor, labelled->mount, k, frames).back();
      const std::string image = files[s.color ? "color" : "left"];
      out.write_text("labels/" + fs::path(image).stem().string() + ".txt",
                     yolo_labels(scene, render_object_ids(world, labelled->camera, T_scene_camera),
                                 labelled->camera.width, labelled->camera.height));
    }
    const Isometry3d T_scene_main = base * in_base(s, s.main_sensor, main_mount(s), k, frames);
    for (const DoorTruth& d : scene.doors)
      gt.visible.emplace_back(d.id,
                              visible_fraction(world, d.corners, {d.object}, T_scene_main, fov));
    for (const DoorwayTruth& w : scene.doorways)
      gt.visible.emplace_back(
          w.id, visible_fraction(world, w.corners, w.door_objects, T_scene_main, fov));
    add_handles_in_view(s, scene, world, base, k, frames, gt);
    gt_frames.push_back(gt);

    const Isometry3d& odom = odometry[static_cast<std::size_t>(k)];
    Eigen::Quaterniond q(odom.linear());
    q.normalize();
    if (q.w() < 0) q.coeffs() *= -1;
    csv += std::to_string(k) + "," + csv_number(t);
    for (const char* column : {"cloud", "depth", "color", "left", "right"}) {
      csv += ",";
      csv += files[column];
    }
    for (const double v : {odom.translation().x(), odom.translation().y(), odom.translation().z(),
                           q.x(), q.y(), q.z(), q.w()}) {
      csv += ",";
      csv += csv_number(v);
    }
    csv += "\n";
    if (s.arm) {
      const Isometry3d ee = s.arm->at(k, frames);
      Eigen::Quaterniond qe(ee.linear());
      qe.normalize();
      if (qe.w() < 0) qe.coeffs() *= -1;
      robot_csv += std::to_string(k);
      for (const double v : {ee.translation().x(), ee.translation().y(), ee.translation().z(),
                             qe.x(), qe.y(), qe.z(), qe.w()}) {
        robot_csv += ",";
        robot_csv += csv_number(v);
      }
      robot_csv += "\n";
    }
    if (options.on_progress) options.on_progress(k + 1, frames);
  }

  std::string description = "lintel sim scenario '" + s.name + "'";
  if (!s.description.empty()) description += ": " + s.description;
  out.write_text("sensor.yaml", sensor_yaml(description, entries));
  out.write_text("frames.csv", csv);
  std::vector<std::pair<std::string, Isometry3d>> T_ee_sensor;
  if (s.arm) {
    out.write_text("robot_poses.csv", robot_csv);
    for (const SensorEntry& e : entries)
      if (s.arm->carries(scenario_sensor(s, e.name)))
        T_ee_sensor.emplace_back(e.name, e.mount.T_base_sensor());
  }
  out.write_text("groundtruth.json",
                 groundtruth_json(s.name, scene, T_world_scene, gt_frames, T_ee_sensor));
  out.commit();

  SimSummary summary;
  summary.frames = frames;
  summary.scenario = s.name;
  for (const SensorEntry& e : entries) summary.sensors.push_back(e.name);
  return summary;
}

}  // namespace lintel::sim
