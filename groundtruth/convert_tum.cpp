// convert_tum: the TUM RGB-D benchmark layout (Sturm et al. 2012; vision.in.tum.de, "File
// Formats") -> dataset folder with `depth` and `color` sensors and odometry.
//   rgb.txt, depth.txt   `timestamp filename` per line, `#` comments
//   groundtruth.txt      `timestamp tx ty tz qx qy qz qw`: the colour camera's optical frame in
//                        the motion-capture world (optional: without it, no odometry)
//   depth/*.png          uint16, 5000 units per metre, registered to the colour camera
// Association follows the benchmark's associate.py: every colour/depth pair closer than the
// tolerance, taken greedily in increasing time difference, each stamp used once. The frame's
// time is the depth stamp (the geometry comes from the depth image); its pose is interpolated
// there between the ground-truth samples around it (translation linear, rotation slerp) when
// both are within the tolerance, else it is the nearest sample within the tolerance.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "groundtruth/convert.hpp"
#include "groundtruth/convert_common.hpp"
#include "groundtruth/convert_writer.hpp"

namespace lintel::groundtruth {
namespace fs = std::filesystem;

namespace {

// TUM's depth factor: 5000 units per metre.
constexpr double kTumDepthScale = 1.0 / 5000.0;

struct Stamped {
  double t = 0;
  std::string file;  // relative to the TUM folder
  int line = 0;
};

struct Sample {
  double t = 0;
  CameraPose T_world_camera;
};

// The whitespace-separated fields of each non-comment line, with its line number.
std::vector<std::pair<int, std::vector<std::string>>> read_fields(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw ConvertError(file.string() + ": cannot open");
  std::vector<std::pair<int, std::vector<std::string>>> lines;
  std::string text;
  for (int number = 1; std::getline(in, text); ++number) {
    const auto first = text.find_first_not_of(" \t\r");
    if (first == std::string::npos || text[first] == '#') continue;
    std::istringstream stream(text);
    std::vector<std::string> fields;
    for (std::string field; stream >> field;) fields.push_back(field);
    lines.emplace_back(number, std::move(fields));
  }
  return lines;
}

std::string where(const fs::path& file, int line) {
  return file.string() + ":" + std::to_string(line) + ": ";
}

std::vector<Stamped> read_image_list(const fs::path& file) {
  std::vector<Stamped> images;
  for (const auto& [line, fields] : read_fields(file)) {
    if (fields.size() != 2)
      throw ConvertError(where(file, line) + "expected 'timestamp filename', found " +
                         std::to_string(fields.size()) + " fields");
    images.push_back({parse_number(fields[0], where(file, line)), fields[1], line});
  }
  if (images.empty()) throw ConvertError(file.string() + ": lists no images");
  std::stable_sort(images.begin(), images.end(),
                   [](const Stamped& a, const Stamped& b) { return a.t < b.t; });
  return images;
}

std::vector<Sample> read_groundtruth(const fs::path& file) {
  std::vector<Sample> samples;
  for (const auto& [line, fields] : read_fields(file)) {
    const std::string at = where(file, line);
    if (fields.size() != 8)
      throw ConvertError(at + "expected 'timestamp tx ty tz qx qy qz qw', found " +
                         std::to_string(fields.size()) + " fields");
    double v[8];
    for (int i = 0; i < 8; ++i) v[i] = parse_number(fields[static_cast<std::size_t>(i)], at);
    samples.push_back(
        {v[0], pose_from_xyz_quaternion({v[1], v[2], v[3]}, v[4], v[5], v[6], v[7], at)});
  }
  if (samples.empty()) throw ConvertError(file.string() + ": holds no poses");
  std::stable_sort(samples.begin(), samples.end(),
                   [](const Sample& a, const Sample& b) { return a.t < b.t; });
  return samples;
}

// Greedy one-to-one association by increasing time difference (associate.py). Returns, per
// depth image, the index of its colour image or -1.
std::vector<int> associate(const std::vector<Stamped>& depth, const std::vector<Stamped>& color,
                           double max_dt) {
  struct Candidate {
    double dt;
    std::size_t d, c;
  };
  std::vector<Candidate> candidates;
  for (std::size_t d = 0; d < depth.size(); ++d) {
    const double t = depth[d].t;
    auto c = std::lower_bound(color.begin(), color.end(), t - max_dt,
                              [](const Stamped& s, double value) { return s.t < value; });
    for (; c != color.end() && c->t <= t + max_dt; ++c)
      candidates.push_back({std::abs(c->t - t), d, static_cast<std::size_t>(c - color.begin())});
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.dt < b.dt; });
  std::vector<int> partner(depth.size(), -1);
  std::vector<bool> taken(color.size(), false);
  for (const Candidate& candidate : candidates) {
    if (partner[candidate.d] >= 0 || taken[candidate.c]) continue;
    partner[candidate.d] = static_cast<int>(candidate.c);
    taken[candidate.c] = true;
  }
  return partner;
}

// The pose at t: interpolated between the samples on either side when both are within max_dt
// of t, else the one that is within max_dt (a sparse or gappy trajectory), else none.
std::optional<CameraPose> pose_at(const std::vector<Sample>& samples, double t, double max_dt) {
  const auto after = std::lower_bound(samples.begin(), samples.end(), t,
                                      [](const Sample& s, double value) { return s.t < value; });
  const Sample* next = after == samples.end() ? nullptr : &*after;
  const Sample* previous = after == samples.begin() ? nullptr : &*(after - 1);
  if (next && next->t == t) return next->T_world_camera;
  const bool previous_near = previous && t - previous->t <= max_dt;
  const bool next_near = next && next->t - t <= max_dt;
  if (previous_near && next_near) {
    const double s = (t - previous->t) / (next->t - previous->t);
    const Eigen::Quaterniond q0(previous->T_world_camera.linear());
    const Eigen::Quaterniond q1(next->T_world_camera.linear());
    CameraPose T = CameraPose::Identity();
    T.linear() = q0.slerp(s, q1).toRotationMatrix();
    T.translation() =
        (1 - s) * previous->T_world_camera.translation() + s * next->T_world_camera.translation();
    return T;
  }
  if (previous_near) return previous->T_world_camera;
  if (next_near) return next->T_world_camera;
  return std::nullopt;
}

std::string stamp_text(const Stamped& image, const fs::path& list) {
  return (list.parent_path() / image.file).string() + " (" + list.filename().string() + ":" +
         std::to_string(image.line) + ", t " + format_number(image.t) + ")";
}

}  // namespace

ConversionReport convert_tum(const std::string& tum_dir, const std::string& intrinsics_yaml,
                             double max_dt_s, const std::string& out_dir,
                             const SensorPoseOptions& pose) {
  const fs::path root = tum_dir;
  if (!fs::is_directory(root)) throw ConvertError(tum_dir + ": no such folder");
  if (intrinsics_yaml.empty())
    throw ConvertError("the TUM layout has no intrinsics; give an intrinsics YAML file");
  if (!(max_dt_s > 0)) throw ConvertError("the association tolerance must be > 0 s");
  const fs::path rgb_txt = root / "rgb.txt", depth_txt = root / "depth.txt",
                 groundtruth_txt = root / "groundtruth.txt";
  const ConvertCamera camera = read_convert_intrinsics(intrinsics_yaml);
  const std::vector<Stamped> color = read_image_list(rgb_txt);
  const std::vector<Stamped> depth = read_image_list(depth_txt);
  std::vector<Sample> samples;
  const bool have_groundtruth = fs::exists(groundtruth_txt);
  if (have_groundtruth) samples = read_groundtruth(groundtruth_txt);

  DatasetWriter out(out_dir, "converted from " + root.generic_string() + " by lintel convert tum");
  out.set_depth_sensor(camera.frame.empty() ? "camera_depth_optical" : camera.frame, camera,
                       kTumDepthScale);
  out.set_color_sensor("camera_color_optical", camera);
  if (!have_groundtruth)
    out.warn(groundtruth_txt.string() + ": not found; the dataset has no odometry");
  const std::vector<int> partner = associate(depth, color, max_dt_s);
  std::vector<bool> color_used(color.size(), false);
  for (std::size_t d = 0; d < depth.size(); ++d) {
    if (partner[d] < 0) {
      out.note_unassociated(stamp_text(depth[d], depth_txt) + ": no colour image within " +
                            format_number(max_dt_s) + " s");
      continue;
    }
    const Stamped& c = color[static_cast<std::size_t>(partner[d])];
    color_used[static_cast<std::size_t>(partner[d])] = true;
    std::optional<CameraPose> T_world_camera;
    if (have_groundtruth) {
      T_world_camera = pose_at(samples, depth[d].t, max_dt_s);
      if (!T_world_camera) {
        out.note_unassociated(stamp_text(depth[d], depth_txt) + ": no ground-truth pose within " +
                              format_number(max_dt_s) + " s");
        continue;
      }
    }
    // Frame numbers count the depth images, so a dropped or unassociated one leaves a gap.
    out.add({static_cast<std::int64_t>(d), depth[d].t, root / depth[d].file, root / c.file,
             T_world_camera});
  }
  for (std::size_t c = 0; c < color.size(); ++c)
    if (!color_used[c])
      out.note_unassociated(stamp_text(color[c], rgb_txt) + ": no depth image within " +
                            format_number(max_dt_s) + " s");
  return out.commit(pose, tum_dir);
}

}  // namespace lintel::groundtruth
