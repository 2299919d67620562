#include "groundtruth/door_layout.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <map>
#include <set>

namespace lintel::groundtruth {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& message) const {
    const int line = node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
    throw TagError(file_ + ":" + std::to_string(line) + ": " + message);
  }
  void only_keys(const YAML::Node& map, const std::string& what,
                 const std::set<std::string>& allowed) const {
    if (!map.IsMap()) fail(map, what + " must be a mapping");
    for (const auto& kv : map) {
      const std::string key = kv.first.as<std::string>();
      if (allowed.count(key) == 0) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(kv.first, "unknown key '" + key + "' in " + what + " (allowed: " + list + ")");
      }
    }
  }
  double number(const YAML::Node& node, const std::string& what) const {
    try {
      const double v = node.as<double>();
      if (!std::isfinite(v)) fail(node, what + " must be finite");
      return v;
    } catch (const YAML::Exception&) {
      fail(node, what + " must be a number");
    }
  }
  int integer(const YAML::Node& node, const std::string& what) const {
    try {
      return node.as<int>();
    } catch (const YAML::Exception&) {
      fail(node, what + " must be a whole number");
    }
  }
  std::string text(const YAML::Node& node, const std::string& what) const {
    if (!node.IsScalar()) fail(node, what + " must be a string");
    return node.as<std::string>();
  }
  // A length in metres within [lo, hi]; values 1000x too big are called out as millimetres.
  double metres(const YAML::Node& node, const std::string& what, double lo, double hi) const {
    const double v = number(node, what);
    if (v > hi && v / 1000.0 <= hi)
      fail(node, what + " is " + std::to_string(v) +
                     ": that looks like millimetres; lengths are in metres");
    if (v < lo || v > hi)
      fail(node, what + " must be within " + std::to_string(lo) + ".." + std::to_string(hi) + " m");
    return v;
  }

 private:
  std::string file_;
};

LayoutTag read_tag(const Reader& r, const YAML::Node& node, const DoorTagLayout& layout,
                   bool on_frame) {
  const std::string what = on_frame ? "frame tag" : "tag";
  r.only_keys(node, what, {"id", "size", "from", "offset", "rotate_deg", "z"});
  for (const char* key : {"id", "size", "from", "offset"})
    if (!node[key]) r.fail(node, what + " is missing '" + std::string(key) + "'");
  LayoutTag tag;
  tag.on_frame = on_frame;
  tag.line = node.Mark().line + 1;
  tag.id = r.integer(node["id"], what + " id");
  if (tag.id < 0) r.fail(node["id"], what + " id must be >= 0");
  tag.size = r.metres(node["size"], what + " size", 0.005, 1.0);
  const std::string from = r.text(node["from"], what + " from");
  const YAML::Node offset = node["offset"];
  if (!offset.IsSequence() || offset.size() != 2)
    r.fail(offset, what + " offset must be [across, up] in metres");
  const double across = r.metres(offset[0], what + " offset", -5, 5);
  const double up = r.metres(offset[1], what + " offset", -5, 5);
  // Offsets point from the named corner into the leaf.
  double x = 0, y = 0;
  if (from == "bottom_left") {
    x = across, y = up;
  } else if (from == "bottom_right") {
    x = layout.width - across, y = up;
  } else if (from == "top_left") {
    x = across, y = layout.height - up;
  } else if (from == "top_right") {
    x = layout.width - across, y = layout.height - up;
  } else {
    r.fail(node["from"],
           what + " from must be bottom_left, bottom_right, top_left or top_right, not '" + from +
               "'");
  }
  const double z = node["z"] ? r.metres(node["z"], what + " z", -0.5, 0.5) : 0.0;
  tag.center = Eigen::Vector3d(x, y, z);
  tag.rotate_deg = node["rotate_deg"] ? r.number(node["rotate_deg"], what + " rotate_deg") : 0.0;
  // apriltag_pose.h tag frame: x = the print's right, y = its down, z = into the face.
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(tag.rotate_deg * kDegToRad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Matrix3d R;
  R.col(0) = turn * Eigen::Vector3d::UnitX();
  R.col(1) = -(turn * Eigen::Vector3d::UnitY());
  R.col(2) = -Eigen::Vector3d::UnitZ();
  tag.T_door_tag.linear() = R;
  tag.T_door_tag.translation() = tag.center;
  if (!on_frame) {
    for (const auto& c : tag.corners_door())
      if (c.x() < -1e-6 || c.x() > layout.width + 1e-6 || c.y() < -1e-6 ||
          c.y() > layout.height + 1e-6)
        r.fail(node, "tag " + std::to_string(tag.id) + " does not fit on the " +
                         std::to_string(layout.width) + " x " + std::to_string(layout.height) +
                         " m leaf (check 'from' and 'offset')");
  }
  return tag;
}

}  // namespace

std::array<Eigen::Vector3d, 4> LayoutTag::corners_door() const {
  std::array<Eigen::Vector3d, 4> out;
  const auto object = tag_object_corners(size);
  for (std::size_t i = 0; i < 4; ++i) out[i] = T_door_tag * object[i];
  return out;
}

const LayoutTag* DoorTagLayout::find(int id) const {
  for (const auto& t : tags)
    if (t.id == id) return &t;
  for (const auto& t : frame_tags)
    if (t.id == id) return &t;
  return nullptr;
}

std::array<Eigen::Vector3d, 4> DoorTagLayout::door_corners() const {
  const Eigen::Vector3d bl(0, 0, 0), br(width, 0, 0), tr(width, height, 0), tl(0, height, 0);
  if (hinge == "left") return {bl, br, tr, tl};
  return {br, bl, tl, tr};
}

DoorTagLayout read_door_layout(const std::filesystem::path& file) {
  const Reader r(file.string());
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::BadFile&) {
    throw TagError(file.string() + ": cannot read the door tag layout");
  } catch (const YAML::ParserException& e) {
    throw TagError(file.string() + ":" + std::to_string(e.mark.line + 1) +
                   ": not valid YAML: " + e.msg);
  }
  r.only_keys(root, "the layout",
              {"door", "family", "sensor", "tags", "frame_tags", "detector", "smoothing_window"});
  DoorTagLayout layout;
  layout.file = file;
  if (!root["door"]) r.fail(root, "the layout is missing 'door' (width, height, hinge)");
  const YAML::Node door = root["door"];
  r.only_keys(door, "door", {"id", "width", "height", "hinge"});
  if (!door["width"] || !door["height"])
    r.fail(door, "door needs width and height (m, tape-measured)");
  if (door["id"]) layout.door_id = r.text(door["id"], "door id");
  layout.width = r.metres(door["width"], "door width", 0.2, 4.0);
  layout.height = r.metres(door["height"], "door height", 0.3, 5.0);
  if (door["hinge"]) layout.hinge = r.text(door["hinge"], "door hinge");
  if (layout.hinge != "left" && layout.hinge != "right")
    r.fail(door["hinge"], "door hinge must be left or right");
  if (root["family"]) layout.family = r.text(root["family"], "family");
  bool known = false;
  for (const auto& f : tag_families()) known = known || f == layout.family;
  if (!known) r.fail(root["family"], "unknown AprilTag family '" + layout.family + "'");
  layout.detector.family = layout.family;
  if (root["sensor"]) layout.sensor = r.text(root["sensor"], "sensor");
  if (const YAML::Node d = root["detector"]) {
    r.only_keys(
        d, "detector",
        {"decimation", "blur", "threads", "refine_edges", "max_hamming", "subpixel", "srgb"});
    if (d["decimation"])
      layout.detector.decimation = r.number(d["decimation"], "detector decimation");
    if (d["blur"]) layout.detector.blur = r.number(d["blur"], "detector blur");
    if (d["threads"]) layout.detector.threads = r.integer(d["threads"], "detector threads");
    if (d["refine_edges"]) layout.detector.refine_edges = d["refine_edges"].as<bool>();
    if (d["subpixel"]) layout.detector.subpixel = d["subpixel"].as<bool>();
    if (d["srgb"]) layout.detector.srgb = d["srgb"].as<bool>();
    if (d["max_hamming"])
      layout.detector.max_hamming = r.integer(d["max_hamming"], "detector max_hamming");
    if (layout.detector.decimation < 1) r.fail(d["decimation"], "detector decimation must be >= 1");
    if (layout.detector.threads < 1) r.fail(d["threads"], "detector threads must be >= 1");
    if (layout.detector.max_hamming < 0 || layout.detector.max_hamming > 3)
      r.fail(d["max_hamming"], "detector max_hamming must be 0-3");
  }
  if (root["smoothing_window"]) {
    layout.smoothing_window = r.integer(root["smoothing_window"], "smoothing_window");
    if (layout.smoothing_window < 1 || layout.smoothing_window % 2 == 0)
      r.fail(root["smoothing_window"], "smoothing_window must be an odd number of frames >= 1");
  }
  if (!root["tags"] || !root["tags"].IsSequence() || root["tags"].size() == 0)
    r.fail(root, "the layout needs a non-empty 'tags' list (tags on the leaf)");
  std::map<int, int> seen;  // id -> line
  const auto add = [&](const YAML::Node& list, bool on_frame, std::vector<LayoutTag>& out) {
    if (!list.IsSequence())
      r.fail(list, std::string(on_frame ? "frame_tags" : "tags") + " must be a list");
    for (const auto& node : list) {
      LayoutTag tag = read_tag(r, node, layout, on_frame);
      if (const auto it = seen.find(tag.id); it != seen.end())
        r.fail(node, "tag id " + std::to_string(tag.id) + " is used twice (first on line " +
                         std::to_string(it->second) + ")");
      seen[tag.id] = tag.line;
      out.push_back(tag);
    }
  };
  add(root["tags"], false, layout.tags);
  if (root["frame_tags"]) add(root["frame_tags"], true, layout.frame_tags);
  return layout;
}

}  // namespace lintel::groundtruth
