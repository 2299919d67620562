#include "groundtruth/tag_groundtruth.hpp"

#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "groundtruth/door_pose.hpp"
#include "nodes/io/dataset.hpp"

namespace lintel::groundtruth {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// Opening angle of the leaf against the closed reference: the angle its x axis (along the
// bottom edge) has turned about the hinge, 0 closed, positive whichever way it swings.
double hinge_angle_deg(const Eigen::Isometry3d& T_world_door,
                       const Eigen::Isometry3d& T_world_closed) {
  const Eigen::Vector3d x = T_world_closed.linear().transpose() * T_world_door.linear().col(0);
  return std::atan2(std::abs(x.z()), x.x()) * kRadToDeg;
}

std::array<Eigen::Vector3d, 4> world_corners(const DoorTagLayout& layout,
                                             const Eigen::Isometry3d& T_world_door) {
  std::array<Eigen::Vector3d, 4> out;
  const auto door = layout.door_corners();
  for (std::size_t i = 0; i < 4; ++i) out[i] = T_world_door * door[i];
  return out;
}

double corner_distance(const std::array<Eigen::Vector3d, 4>& a,
                       const std::array<Eigen::Vector3d, 4>& b) {
  double d = 0;
  for (std::size_t i = 0; i < 4; ++i) d = std::max(d, (a[i] - b[i]).norm());
  return d;
}

// The averaging filter: each measured frame is replaced by the mean of the measurements within
// ±window/2 frames whose corners agree with it (within `tolerance`), so a static stretch is
// averaged and a moving leaf is not smeared.
void smooth(TagGroundTruth& gt, double tolerance) {
  const int half = gt.layout.smoothing_window / 2;
  auto& frames = gt.frames;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    auto& f = frames[i];
    if (!f.measured) continue;
    const auto mine = world_corners(gt.layout, f.T_world_door);
    std::array<Eigen::Vector3d, 4> sum{};
    for (auto& s : sum) s.setZero();
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    double angle = 0;
    int n = 0, angles = 0;
    for (std::size_t j = 0; j < frames.size(); ++j) {
      const auto& g = frames[j];
      if (!g.measured || std::llabs(g.frame - f.frame) > half) continue;
      const auto theirs = world_corners(gt.layout, g.T_world_door);
      if (corner_distance(mine, theirs) > tolerance) continue;
      for (std::size_t k = 0; k < 4; ++k) sum[k] += theirs[k];
      normal += g.T_world_door.linear().col(2);
      if (g.hinge_angle_deg) angle += *g.hinge_angle_deg, ++angles;
      ++n;
    }
    for (std::size_t k = 0; k < 4; ++k) f.smoothed_corners[k] = sum[k] / n;
    f.smoothed_normal = normal.normalized();
    if (angles > 0) f.smoothed_hinge_angle_deg = angle / angles;
    f.smoothed_from = n;
  }
}

// The static door: the largest set of measurements whose corners agree with one of them.
void static_door(TagGroundTruth& gt, double tolerance) {
  std::vector<const DoorFrameMeasurement*> measured;
  for (const auto& f : gt.frames)
    if (f.measured) measured.push_back(&f);
  std::size_t best = 0, best_count = 0;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    const auto a = world_corners(gt.layout, measured[i]->T_world_door);
    std::size_t count = 0;
    for (const auto* m : measured)
      count += corner_distance(a, world_corners(gt.layout, m->T_world_door)) <= tolerance;
    if (count > best_count) best = i, best_count = count;
  }
  if (best_count == 0) return;
  StaticDoor& door = gt.door;
  const auto seed = world_corners(gt.layout, measured[best]->T_world_door);
  std::array<Eigen::Vector3d, 4> sum{}, closed{};
  for (auto& s : sum) s.setZero();
  for (auto& s : closed) s.setZero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero(), up = Eigen::Vector3d::Zero();
  double angle = 0;
  int n = 0, n_closed = 0;
  for (const auto* m : measured) {
    const auto c = world_corners(gt.layout, m->T_world_door);
    if (corner_distance(seed, c) > tolerance) continue;
    for (std::size_t k = 0; k < 4; ++k) sum[k] += c[k];
    normal += m->T_world_door.linear().col(2);
    up += m->T_world_door.linear().col(1);
    if (m->hinge_angle_deg) angle += *m->hinge_angle_deg;
    if (m->T_world_closed) {
      const auto o = world_corners(gt.layout, *m->T_world_closed);
      for (std::size_t k = 0; k < 4; ++k) closed[k] += o[k];
      ++n_closed;
    }
    ++n;
  }
  door.found = true;
  door.frames = n;
  for (std::size_t k = 0; k < 4; ++k) {
    door.corners[k] = sum[k] / n;
    door.opening_corners[k] =
        n_closed > 0 ? Eigen::Vector3d(closed[k] / n_closed) : door.corners[k];
  }
  door.normal = normal.normalized();
  door.up = up.normalized();
  door.opening_angle_deg = angle / n;
}

}  // namespace

TagGroundTruth measure_door_tags(const DoorTagLayout& layout,
                                 const std::filesystem::path& dataset_dir,
                                 const TagGroundTruthOptions& options) {
  io::Dataset dataset;
  try {
    dataset = io::read_dataset(dataset_dir);
  } catch (const io::DatasetError& e) {
    throw TagError(e.what());
  }
  TagGroundTruth gt;
  gt.layout = layout;
  gt.dataset = dataset_dir;
  gt.has_odometry = dataset.has_odometry;
  gt.hinge_reference = layout.frame_tags.empty() ? "first_frame" : "frame_tags";
  gt.scenario = dataset_dir.filename().string();
  if (std::ifstream in(dataset_dir / "groundtruth.json"); in) {  // keep the scenario name
    const auto j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_object() && j.contains("scenario") && j["scenario"].is_string())
      gt.scenario = j["scenario"];
  }
  const io::SensorInfo* sensor = dataset.find_sensor(layout.sensor);
  if (sensor == nullptr || !sensor->intrinsics)
    throw TagError(layout.file.string() + ": sensor '" + layout.sensor + "' is not a camera of " +
                   (dataset_dir / "sensor.yaml").string());
  gt.T_base_sensor = sensor->T_base_sensor;
  gt.camera = TagCamera{sensor->intrinsics->fx, sensor->intrinsics->fy, sensor->intrinsics->cx,
                        sensor->intrinsics->cy, sensor->distortion};
  gt.image_width = sensor->intrinsics->width;
  gt.image_height = sensor->intrinsics->height;
  const TagCamera ideal{gt.camera.fx, gt.camera.fy, gt.camera.cx, gt.camera.cy, {}};
  const TagDetector detector(layout.detector);

  std::optional<Eigen::Isometry3d> first_door;
  const int total = static_cast<int>(dataset.frames.size());
  for (int i = 0; i < total; ++i) {
    const io::DatasetFrame& frame = dataset.frames[static_cast<std::size_t>(i)];
    DoorFrameMeasurement m;
    m.frame = frame.frame;
    m.t = frame.t;
    if (frame.T_world_base) m.T_world_base = *frame.T_world_base;
    m.T_world_camera = m.T_world_base * gt.T_base_sensor;
    const std::string& file = frame.file(layout.sensor);
    if (!file.empty()) {
      const cv::Mat gray = cv::imread((dataset_dir / file).string(), cv::IMREAD_GRAYSCALE);
      if (gray.empty())
        throw TagError((dataset_dir / file).string() + ": cannot read the image (frames.csv line " +
                       std::to_string(frame.csv_line) + ")");
      const auto found =
          detector.detect({gray.data, gray.cols, gray.rows, static_cast<int>(gray.step)});
      const LayoutMatches matches = match_layout(layout, found, gt.camera);
      for (const auto& c : matches.leaf) m.leaf_tags.push_back(c.id);
      for (const auto& c : matches.frame) m.frame_tags.push_back(c.id);
      if (const auto leaf = fit_rigid_tags(matches.leaf, ideal)) {
        m.measured = true;
        m.T_camera_door = leaf->T_camera_object;
        m.T_world_door = m.T_world_camera * m.T_camera_door;
        m.rms_px = leaf->rms_px;
        m.max_px = leaf->max_px;
      }
      if (const auto closed = fit_rigid_tags(matches.frame, ideal))
        m.T_world_closed = m.T_world_camera * closed->T_camera_object;
    }
    if (m.measured) {
      if (!first_door) first_door = m.T_world_door;
      if (m.T_world_closed) {
        m.hinge_angle_deg = hinge_angle_deg(m.T_world_door, *m.T_world_closed);
      } else if (layout.frame_tags.empty()) {
        m.hinge_angle_deg = hinge_angle_deg(m.T_world_door, *first_door);
      }
    }
    gt.frames.push_back(std::move(m));
    if (options.on_progress) options.on_progress(i + 1, total);
  }
  smooth(gt, options.static_tolerance_m);
  static_door(gt, options.static_tolerance_m);
  return gt;
}

}  // namespace lintel::groundtruth
