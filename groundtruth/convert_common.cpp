#include "groundtruth/convert_common.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>

#include "graph/parse.hpp"
#include "groundtruth/convert.hpp"
#include "nodes/common/types.hpp"
#include "nodes/io/dataset.hpp"

namespace lintel::groundtruth {
namespace fs = std::filesystem;

namespace {

class Checker {
 public:
  explicit Checker(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(const YAML::Node& node, const std::string& message) const {
    std::string where = file_;
    if (node.Mark().line >= 0) {
      where += ':';
      where += std::to_string(node.Mark().line + 1);
    }
    where += ": ";
    where += message;
    throw ConvertError(where);
  }
  double number(const YAML::Node& node, const std::string& what) const {
    if (!node.IsScalar()) fail(node, what + " must be a number");
    const std::string& text = node.Scalar();
    const auto value = parse_finite(text);
    if (!value) fail(node, what + " must be a number, not '" + text + "'");
    return *value;
  }
  std::array<double, 3> triple(const YAML::Node& node, const std::string& what) const {
    if (!node.IsSequence() || node.size() != 3) fail(node, what + " must be a list of 3 numbers");
    return {number(node[0], what), number(node[1], what), number(node[2], what)};
  }

 private:
  std::string file_;
};

}  // namespace

Eigen::Isometry3d ConvertCamera::T_base_sensor() const {
  return pose_from_xyz_rpy_deg({xyz[0], xyz[1], xyz[2], rpy_deg[0], rpy_deg[1], rpy_deg[2]});
}

ConvertCamera read_convert_intrinsics(const fs::path& file) {
  if (!fs::is_regular_file(file)) throw ConvertError(file.string() + ": no such intrinsics file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw ConvertError(file.string() + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  const Checker check(file.string());
  if (!root.IsMap()) check.fail(root, "must be a mapping of fx, fy, cx, cy, ...");
  const std::set<std::string> camera_keys = {"fx", "fy", "cx", "cy", "width", "height"};
  const std::set<std::string> other_keys = {"intrinsics", "distortion", "depth_scale",
                                            "T_base_sensor", "frame"};
  const bool nested = static_cast<bool>(root["intrinsics"]);
  const YAML::Node camera = nested ? root["intrinsics"] : root;
  auto only_keys = [&](const YAML::Node& map, std::set<std::string> allowed) {
    std::string names;
    for (const auto& name : allowed) names += (names.empty() ? "" : ", ") + name;
    for (auto it = map.begin(); it != map.end(); ++it)
      if (allowed.count(it->first.Scalar()) == 0)
        check.fail(it->first, "unknown key '" + it->first.Scalar() + "' (allowed: " + names + ")");
  };
  if (nested) {
    if (!camera.IsMap()) check.fail(camera, "intrinsics must be a mapping of fx, fy, cx, cy, ...");
    only_keys(root, other_keys);
    only_keys(camera, camera_keys);
  } else {
    std::set<std::string> allowed = camera_keys;
    for (const auto& key : other_keys)
      if (key != "intrinsics") allowed.insert(key);
    only_keys(root, allowed);
  }
  ConvertCamera out;
  double* values[4] = {&out.fx, &out.fy, &out.cx, &out.cy};
  const char* names[4] = {"fx", "fy", "cx", "cy"};
  for (int i = 0; i < 4; ++i) {
    if (!camera[names[i]]) check.fail(camera, std::string("is missing '") + names[i] + "'");
    *values[i] = check.number(camera[names[i]], names[i]);
  }
  if (out.fx <= 0 || out.fy <= 0) check.fail(camera, "fx and fy must be > 0");
  for (const char* key : {"width", "height"}) {
    if (!camera[key]) continue;
    const double v = check.number(camera[key], key);
    if (v < 1 || v != std::floor(v))
      check.fail(camera[key], std::string(key) + " must be an integer > 0");
    (std::string(key) == "width" ? out.width : out.height) = static_cast<int>(v);
  }
  if ((out.width == 0) != (out.height == 0))
    check.fail(camera, "give both width and height, or neither");
  if (const YAML::Node d = root["distortion"]) {
    if (!d.IsSequence()) check.fail(d, "distortion must be a list of numbers");
    for (const auto& value : d) out.distortion.push_back(check.number(value, "distortion"));
    const std::set<std::size_t> sizes = {4, 5, 8, 12, 14};
    if (!sizes.count(out.distortion.size()))
      check.fail(d, "distortion needs 4, 5, 8, 12 or 14 numbers");
  }
  if (const YAML::Node s = root["depth_scale"]) {
    out.depth_scale = check.number(s, "depth_scale");
    if (*out.depth_scale <= 0) check.fail(s, "depth_scale must be > 0");
  }
  if (const YAML::Node pose = root["T_base_sensor"]) {
    if (!pose.IsMap() || !pose["xyz"] || !pose["rpy_deg"] || pose.size() != 2)
      check.fail(pose, "T_base_sensor must be {xyz: [x, y, z], rpy_deg: [r, p, y]}");
    out.xyz = check.triple(pose["xyz"], "T_base_sensor.xyz");
    out.rpy_deg = check.triple(pose["rpy_deg"], "T_base_sensor.rpy_deg");
    out.pose_given = true;
  }
  if (const YAML::Node frame = root["frame"]) out.frame = frame.Scalar();
  return out;
}

PartialFolder::PartialFolder(fs::path out_dir) : out_(std::move(out_dir)) {
  while (!out_.empty() && out_.filename().empty()) out_ = out_.parent_path();  // trailing '/'
  if (out_.empty()) throw ConvertError("the output folder name is empty");
  if (fs::exists(out_))
    throw ConvertError(out_.string() +
                       ": already exists; remove it or choose another output folder");
  partial_ = out_;
  partial_ += ".partial";
  std::error_code ec;
  fs::remove_all(partial_, ec);
  fs::create_directories(partial_, ec);
  if (ec) throw ConvertError(partial_.string() + ": cannot create: " + ec.message());
}

PartialFolder::~PartialFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(partial_, ec);
}

void PartialFolder::commit() {
  try {
    io::read_dataset(partial_);
  } catch (const io::DatasetError& e) {
    throw ConvertError(std::string("the converted dataset does not read back: ") + e.what());
  }
  std::error_code ec;
  fs::rename(partial_, out_, ec);
  if (ec) throw ConvertError(out_.string() + ": cannot rename from .partial: " + ec.message());
  committed_ = true;
}

std::string format_number(double value) {
  char text[64];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, value);
    if (std::stod(text) == value) break;
  }
  return text;
}

std::string frame_file_name(std::int64_t frame, const std::string& extension) {
  char text[32];
  std::snprintf(text, sizeof text, "%06lld", static_cast<long long>(frame));
  return text + extension;
}

double parse_number(const std::string& cell, const std::string& where) {
  char* end = nullptr;
  const double value = std::strtod(cell.c_str(), &end);
  if (cell.empty() || end != cell.c_str() + cell.size() || !std::isfinite(value))
    throw ConvertError(where + "'" + cell + "' is not a number");
  return value;
}

std::string lower_extension(const fs::path& file) {
  std::string ext = file.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::vector<fs::path> list_files(const fs::path& folder,
                                 const std::vector<std::string>& extensions) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.is_regular_file() && std::find(extensions.begin(), extensions.end(),
                                             lower_extension(entry.path())) != extensions.end())
      files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

namespace {

std::optional<std::int64_t> stem_number(const fs::path& file) {
  const std::string stem = file.stem().string();
  if (stem.empty() || stem.size() > 18 ||
      !std::all_of(stem.begin(), stem.end(), [](unsigned char c) { return std::isdigit(c); }))
    return std::nullopt;
  return std::stoll(stem);
}

}  // namespace

std::vector<NumberedFile> number_files(const std::vector<fs::path>& files) {
  const bool numbered = std::all_of(files.begin(), files.end(),
                                    [](const fs::path& f) { return stem_number(f).has_value(); });
  std::vector<NumberedFile> out;
  for (std::size_t i = 0; i < files.size(); ++i)
    out.push_back({numbered ? *stem_number(files[i]) : static_cast<std::int64_t>(i), files[i]});
  std::sort(out.begin(), out.end(),
            [](const NumberedFile& a, const NumberedFile& b) { return a.frame < b.frame; });
  for (std::size_t i = 1; i < out.size(); ++i)
    if (out[i].frame == out[i - 1].frame)
      throw ConvertError(out[i].file.string() + ": frame " + std::to_string(out[i].frame) +
                         " is also " + out[i - 1].file.string());
  return out;
}

ColorPairing pair_color_files(const std::vector<NumberedFile>& depth,
                              const std::vector<fs::path>& color) {
  const auto key = [](const fs::path& file) {
    const auto number = stem_number(file);
    return number ? std::to_string(*number) : file.stem().string();
  };
  std::map<std::string, std::size_t> color_of_key;
  for (std::size_t i = 0; i < color.size(); ++i) color_of_key.emplace(key(color[i]), i);
  ColorPairing pairing;
  std::vector<bool> used(color.size(), false);
  for (const NumberedFile& d : depth) {
    const auto it = color_of_key.find(key(d.file));
    pairing.partner.push_back(it == color_of_key.end() ? fs::path() : color[it->second]);
    if (it != color_of_key.end()) used[it->second] = true;
  }
  const bool none_matched = std::none_of(used.begin(), used.end(), [](bool u) { return u; });
  if (none_matched && depth.size() == color.size()) {
    // Name order: depth is sorted by frame, which is its name order unless the stems are
    // numbers, and then the colour images sort by number too.
    std::vector<fs::path> sorted = color;
    std::stable_sort(sorted.begin(), sorted.end(), [&](const fs::path& a, const fs::path& b) {
      const auto na = stem_number(a), nb = stem_number(b);
      return na && nb ? *na < *nb : a < b;
    });
    pairing.partner = sorted;
    return pairing;
  }
  for (std::size_t i = 0; i < color.size(); ++i)
    if (!used[i]) pairing.unpaired.push_back(color[i]);
  return pairing;
}

std::string sensor_yaml_entry(const std::string& sensor, const std::string& frame_name,
                              const ConvertCamera& camera) {
  std::string y = "  " + sensor + ":\n    frame: " + frame_name + "\n";
  y += "    T_base_sensor: {xyz: [" + format_number(camera.xyz[0]) + ", " +
       format_number(camera.xyz[1]) + ", " + format_number(camera.xyz[2]) + "], rpy_deg: [" +
       format_number(camera.rpy_deg[0]) + ", " + format_number(camera.rpy_deg[1]) + ", " +
       format_number(camera.rpy_deg[2]) + "]}\n";
  y += "    intrinsics: {fx: " + format_number(camera.fx) + ", fy: " + format_number(camera.fy) +
       ", cx: " + format_number(camera.cx) + ", cy: " + format_number(camera.cy) +
       ", width: " + std::to_string(camera.width) + ", height: " + std::to_string(camera.height) +
       "}\n";
  if (!camera.distortion.empty()) {
    y += "    distortion: [";
    for (std::size_t i = 0; i < camera.distortion.size(); ++i)
      y += (i ? ", " : "") + format_number(camera.distortion[i]);
    y += "]\n";
  }
  if (camera.depth_scale) y += "    depth_scale: " + format_number(*camera.depth_scale) + "\n";
  return y;
}

}  // namespace lintel::groundtruth
