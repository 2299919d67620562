// Reads the `materials:` and `scene:` sections of a scenario into a SceneDesc, checking every
// value and the geometry (openings inside their wall and not overlapping) with file:line:col.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>

#include "sim/scenario.hpp"
#include "sim/tag_family.hpp"
#include "sim/yaml_check.hpp"

namespace lintel::sim {
namespace {

constexpr double kBig = 1e4;

std::string material_name(const YamlCheck& check, const YAML::Node& map, const std::string& key,
                          const std::string& fallback, const SceneDesc& scene,
                          const std::string& what) {
  const std::string name = check.get_text(map, key, fallback, what);
  if (scene.materials.count(name) == 0) {
    std::vector<std::string> names;
    for (const auto& [known, material] : scene.materials) names.push_back(known);
    std::string all;
    for (const auto& known : names) {
      if (!all.empty()) all += ", ";
      all += known;
    }
    check.fail(map[key] ? map[key] : map,
               what + "." + key + ": unknown material '" + name + "' (known: " + all + ")");
  }
  return name;
}

HandleDesc read_handle(const YamlCheck& check, const YAML::Node& node, const SceneDesc& scene,
                       const std::string& what) {
  check.only_keys(node,
                  {"type", "height", "length", "diameter", "standoff", "rose_diameter",
                   "edge_offset", "faces", "material"},
                  what);
  HandleDesc h;
  h.type = check.get_choice(node, "type", "lever", {"lever", "knob"}, what);
  h.height = check.get(node, "height", h.height, 0.2, 2.0, what);
  h.length = check.get(node, "length", h.length, 0.02, 0.4, what);
  h.diameter = check.get(node, "diameter", h.type == "knob" ? 0.055 : 0.02, 0.005, 0.12, what);
  h.standoff = check.get(node, "standoff", h.type == "knob" ? 0.065 : 0.06, 0.01, 0.2, what);
  h.rose_diameter = check.get(node, "rose_diameter", h.rose_diameter, 0.01, 0.15, what);
  h.edge_offset = check.get(node, "edge_offset", h.edge_offset, 0.02, 0.5, what);
  h.faces = check.get_choice(node, "faces", "both", {"front", "back", "both"}, what);
  h.material = material_name(check, node, "material", "metal", scene, what);
  return h;
}

DoorDesc read_door(const YamlCheck& check, const YAML::Node& node, const SceneDesc& scene,
                   const std::string& fallback_id, const std::string& what) {
  check.only_keys(node,
                  {"id", "hinge", "swing", "angle_deg", "thickness", "inset", "gap", "undercut",
                   "material", "double", "second_id", "second_angle_deg", "handle"},
                  what);
  DoorDesc d;
  d.id = check.get_text(node, "id", fallback_id, what);
  d.hinge = check.get_choice(node, "hinge", "left", {"left", "right"}, what);
  d.swing = check.get_choice(node, "swing", "push", {"push", "pull"}, what);
  d.angle_deg = check.get(node, "angle_deg", 0, 0, 110, what);
  d.thickness = check.get(node, "thickness", d.thickness, 0.01, 0.15, what);
  d.inset = check.get(node, "inset", d.inset, -0.2, 0.3, what);
  d.gap = check.get(node, "gap", d.gap, 0, 0.05, what);
  d.undercut = check.get(node, "undercut", d.undercut, 0, 0.1, what);
  d.material = material_name(check, node, "material", "door", scene, what);
  d.is_double = check.get_bool(node, "double", false, what);
  d.second_id = check.get_text(node, "second_id", d.id + "b", what);
  d.second_angle_deg = check.get(node, "second_angle_deg", d.angle_deg, 0, 110, what);
  if (node["handle"]) d.handle = read_handle(check, node["handle"], scene, what + ".handle");
  return d;
}

OpeningDesc read_opening(const YamlCheck& check, const YAML::Node& node, const SceneDesc& scene,
                         const WallDesc& wall, const std::string& what) {
  check.only_keys(node,
                  {"id", "kind", "offset", "width", "height", "sill", "depth", "glass_recess",
                   "casing", "door"},
                  what);
  OpeningDesc op;
  op.id =
      check.get_text(node, "id", wall.id + "_opening" + std::to_string(wall.openings.size()), what);
  op.kind = check.get_choice(node, "kind", "doorway", {"doorway", "window", "niche"}, what);
  op.offset = check.need(node, "offset", 0, kBig, what);
  op.width = check.need(node, "width", 0.05, 10, what);
  op.height = check.get(node, "height", op.kind == "doorway" ? 2.05 : 1.2, 0.05, 10, what);
  op.sill = check.get(node, "sill", op.kind == "doorway" ? 0.0 : 0.9, 0, 10, what);
  op.depth = check.get(node, "depth", 0.06, 0.005, 1, what);
  op.glass_recess = check.get(node, "glass_recess", -1, -1, 1, what);
  if (op.kind == "niche" && op.depth >= wall.thickness)
    check.fail(node, what + ": niche depth " + std::to_string(op.depth) +
                         " m must be less than the wall thickness " +
                         std::to_string(wall.thickness) + " m");
  if (op.kind == "window" && op.glass_recess >= wall.thickness)
    check.fail(node, what + ": glass_recess must be less than the wall thickness");
  if (op.offset + op.width > (wall.end - wall.start).norm() + 1e-9)
    check.fail(node, what + ": the opening ends " + std::to_string(op.offset + op.width) +
                         " m along a wall of length " +
                         std::to_string((wall.end - wall.start).norm()) + " m");
  if (op.sill + op.height > wall.height + 1e-9)
    check.fail(node, what + ": sill + height exceeds the wall height");
  if (const YAML::Node casing = node["casing"]) {
    const std::string w = what + ".casing";
    check.only_keys(casing, {"width", "depth", "material", "both_faces"}, w);
    CasingDesc c;
    c.width = check.get(casing, "width", c.width, 0.005, 0.5, w);
    c.depth = check.get(casing, "depth", c.depth, 0.001, 0.3, w);
    c.material = material_name(check, casing, "material", "frame", scene, w);
    c.both_faces = check.get_bool(casing, "both_faces", true, w);
    op.casing = c;
  }
  if (const YAML::Node door = node["door"]) {
    if (op.kind != "doorway") check.fail(door, what + ": only a doorway can hold a door");
    op.door = read_door(check, door, scene, op.id + "_door", what + ".door");
  }
  return op;
}

WallDesc read_wall(const YamlCheck& check, const YAML::Node& node, const SceneDesc& scene,
                   const std::string& what) {
  check.only_keys(node, {"id", "start", "end", "height", "thickness", "material", "openings"},
                  what);
  WallDesc w;
  w.id = check.get_text(node, "id", what, what);
  if (!node["start"] || !node["end"]) check.fail(node, what + " needs 'start' and 'end' [x, y]");
  w.start = check.vec2(node["start"], what + ".start");
  w.end = check.vec2(node["end"], what + ".end");
  if ((w.end - w.start).norm() < 0.01)
    check.fail(node, what + ": start and end are the same point");
  w.height = check.get(node, "height", w.height, 0.05, 20, what);
  w.thickness = check.get(node, "thickness", w.thickness, 0.005, 2, what);
  w.material = material_name(check, node, "material", "wall", scene, what);
  if (const YAML::Node openings = node["openings"]) {
    check.expect_list(openings, what + ".openings");
    for (std::size_t i = 0; i < openings.size(); ++i)
      w.openings.push_back(read_opening(check, openings[i], scene, w,
                                        what + ".openings[" + std::to_string(i) + "]"));
    std::vector<std::size_t> order(w.openings.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return w.openings[a].offset < w.openings[b].offset;
    });
    for (std::size_t i = 1; i < order.size(); ++i) {
      const OpeningDesc& a = w.openings[order[i - 1]];
      const OpeningDesc& b = w.openings[order[i]];
      if (b.offset < a.offset + a.width)
        check.fail(openings[order[i]], what + ": opening '" + b.id + "' overlaps '" + a.id + "'");
    }
  }
  return w;
}

// Joins pieces with += (GCC 12 reports false -Wrestrict on long `a + b + c` chains).
template <typename... Parts>
std::string cat(const Parts&... parts) {
  std::string text;
  ((text += parts), ...);
  return text;
}

const std::vector<std::string> kPlacementKeys = {
    "wall", "door", "face", "at", "rotate_deg", "center", "rpy_deg", "thickness", "material"};

TagPlacement read_placement(const YamlCheck& check, const YAML::Node& node, const SceneDesc& scene,
                            double default_thickness, const std::string& what) {
  TagPlacement p;
  const int where = (node["wall"] ? 1 : 0) + (node["door"] ? 1 : 0) + (node["center"] ? 1 : 0);
  if (where != 1)
    check.fail(node, cat(what,
                         " needs exactly one of 'wall' (on a wall face), 'door' (on a leaf) or "
                         "'center' (free-standing board)"));
  if (node["center"]) {
    for (const char* key : {"face", "at", "rotate_deg"})
      if (node[key])
        check.fail(node[key], cat(what, ".", key,
                                  " is for tags on a wall or door; a free-standing "
                                  "board takes 'center' and 'rpy_deg'"));
    p.center = check.vec3(node["center"], cat(what, ".center"));
    if (node["rpy_deg"]) p.rpy_deg = check.vec3(node["rpy_deg"], cat(what, ".rpy_deg"));
    p.thickness = check.get(node, "thickness", default_thickness, 0.0005, 0.5, what);
    p.material = material_name(check, node, "material", "paper", scene, what);
    if (scene.materials.at(p.material).glass)
      check.fail(node["material"], cat(what, ": a tag board cannot be glass"));
    return p;
  }
  for (const char* key : {"rpy_deg", "thickness", "material"})
    if (node[key])
      check.fail(node[key], cat(what, ".", key, " is for free-standing boards ('center')"));
  if (node["wall"]) p.wall = check.get_text(node, "wall", "", what);
  if (node["door"]) p.door = check.get_text(node, "door", "", what);
  p.face = check.get_choice(node, "face", "front", {"front", "back"}, what);
  if (!node["at"]) check.fail(node, cat(what, " needs 'at' [along, height] of the patch centre"));
  p.at = check.vec2(node["at"], cat(what, ".at"));
  p.rotate_deg = check.get(node, "rotate_deg", 0, -360, 360, what);
  return p;
}

TagBoardDesc read_tags(const YamlCheck& check, const YAML::Node& node, const SceneDesc& scene,
                       bool board, std::size_t index, const std::string& what) {
  std::vector<std::string> keys = kPlacementKeys;
  for (const char* key : {"family", "size", "margin"}) keys.emplace_back(key);
  for (const char* key :
       board ? std::vector<const char*>{"name", "first_id", "rows", "cols", "spacing"}
             : std::vector<const char*>{"id"})
    keys.emplace_back(key);
  check.only_keys(node, keys, what);
  TagBoardDesc b;
  const std::vector<std::string> families = tag_family_names();
  b.family = check.get_choice(node, "family", "tag36h11", families, what);
  const TagFamily& family = tag_family(b.family);
  const int last_id = static_cast<int>(family.codes.size()) - 1;
  b.size = check.need(node, "size", 0.005, 5, what);
  const double ring = family.ring() * b.size / family.width_at_border;
  if (board) {
    b.name = check.get_text(node, "name", cat("board", std::to_string(index)), what);
    b.first_id = check.get_int(node, "first_id", 0, 0, last_id, what);
    if (!node["rows"] || !node["cols"]) check.fail(node, cat(what, " needs 'rows' and 'cols'"));
    b.rows = check.get_int(node, "rows", 1, 1, 100, what);
    b.cols = check.get_int(node, "cols", 1, 1, 100, what);
    b.spacing = check.get(node, "spacing", 0.3 * b.size, 2 * ring, 5, what);
    if (b.first_id + b.rows * b.cols - 1 > last_id)
      check.fail(node, cat(what, ": ids ", std::to_string(b.first_id), "..",
                           std::to_string(b.first_id + b.rows * b.cols - 1), " go beyond ",
                           b.family, "'s last id ", std::to_string(last_id)));
    b.margin = check.get(node, "margin", std::max(ring, b.spacing), ring, 5, what);
  } else {
    if (!node["id"])
      check.fail(node, cat(what, " needs the tag 'id' (0-", std::to_string(last_id), " in ",
                           b.family, ")"));
    b.first_id = check.get_int(node, "id", 0, 0, last_id, what);
    b.margin = check.get(node, "margin", ring, ring, 5, what);
  }
  b.place = read_placement(check, node, scene, board ? 0.005 : 0.003, what);
  return b;
}

}  // namespace

void read_materials(const YamlCheck& check, const YAML::Node& node, SceneDesc& scene) {
  check.expect_map(node, "materials");
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string name = it->first.Scalar();
    const std::string what = "materials." + name;
    const YAML::Node m = it->second;
    check.only_keys(m, {"base", "color", "reflectivity", "specular", "glass", "texture"}, what);
    Material material;
    if (m["base"]) material = scene.materials.at(material_name(check, m, "base", "", scene, what));
    material.name = name;
    if (m["color"]) {
      material.color = check.vec3(m["color"], what + ".color");
      if (material.color.minCoeff() < 0 || material.color.maxCoeff() > 1)
        check.fail(m["color"], what + ".color must be RGB in [0, 1]");
    }
    material.reflectivity = check.get(m, "reflectivity", material.reflectivity, 0, 1, what);
    material.specular = check.get_bool(m, "specular", material.specular, what);
    material.glass = check.get_bool(m, "glass", material.glass, what);
    const std::string texture = check.get_choice(m, "texture",
                                                 material.texture == Texture::Wood    ? "wood"
                                                 : material.texture == Texture::Noise ? "noise"
                                                                                      : "none",
                                                 {"none", "wood", "noise"}, what);
    material.texture = texture == "wood"    ? Texture::Wood
                       : texture == "noise" ? Texture::Noise
                                            : Texture::None;
    scene.materials[name] = material;
  }
}

void read_scene(const YamlCheck& check, const YAML::Node& node, SceneDesc& scene) {
  check.only_keys(node, {"floor", "light", "walls", "boxes", "occluders", "tags", "tag_boards"},
                  "scene");
  if (const YAML::Node floor = node["floor"]) {
    if (floor.IsScalar()) {
      scene.floor = check.get_bool(node, "floor", true, "scene");
    } else {
      check.only_keys(floor, {"material"}, "scene.floor");
      scene.floor_material = material_name(check, floor, "material", "floor", scene, "scene.floor");
    }
  }
  if (const YAML::Node light = node["light"]) {
    check.only_keys(light, {"direction", "ambient", "diffuse"}, "scene.light");
    if (light["direction"])
      scene.light.direction = check.vec3(light["direction"], "scene.light.direction");
    if (scene.light.direction.norm() < 1e-6)
      check.fail(light, "scene.light.direction must not be zero");
    scene.light.ambient = check.get(light, "ambient", scene.light.ambient, 0, 2, "scene.light");
    scene.light.diffuse = check.get(light, "diffuse", scene.light.diffuse, 0, 2, "scene.light");
  }
  if (const YAML::Node walls = node["walls"]) {
    check.expect_list(walls, "scene.walls");
    for (std::size_t i = 0; i < walls.size(); ++i)
      scene.walls.push_back(
          read_wall(check, walls[i], scene, "scene.walls[" + std::to_string(i) + "]"));
  }
  if (const YAML::Node boxes = node["boxes"]) {
    check.expect_list(boxes, "scene.boxes");
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      const std::string what = "scene.boxes[" + std::to_string(i) + "]";
      const YAML::Node b = boxes[i];
      check.only_keys(b, {"id", "center", "size", "yaw_deg", "material"}, what);
      BoxDesc box;
      box.id = check.get_text(b, "id", "", what);
      if (!b["center"] || !b["size"])
        check.fail(b, what + " needs 'center' [x, y, z] and 'size' [sx, sy, sz]");
      box.center = check.vec3(b["center"], what + ".center");
      box.size = check.vec3(b["size"], what + ".size");
      if (box.size.minCoeff() <= 0) check.fail(b["size"], what + ".size must be positive");
      box.yaw_deg = check.get(b, "yaw_deg", 0, -360, 360, what);
      box.material = material_name(check, b, "material", "clutter", scene, what);
      scene.boxes.push_back(box);
    }
  }
  if (const YAML::Node people = node["occluders"]) {
    check.expect_list(people, "scene.occluders");
    for (std::size_t i = 0; i < people.size(); ++i) {
      const std::string what = "scene.occluders[" + std::to_string(i) + "]";
      const YAML::Node p = people[i];
      check.only_keys(
          p, {"id", "radius", "height", "waypoints", "speed", "start_time", "loop", "material"},
          what);
      OccluderDesc o;
      o.id = check.get_text(p, "id", "occluder" + std::to_string(i), what);
      o.radius = check.get(p, "radius", o.radius, 0.02, 2, what);
      o.height = check.get(p, "height", o.height, 0.1, 3, what);
      if (!p["waypoints"]) check.fail(p, what + " needs 'waypoints' [[x, y], ...]");
      check.expect_list(p["waypoints"], what + ".waypoints");
      for (std::size_t k = 0; k < p["waypoints"].size(); ++k)
        o.waypoints.push_back(
            check.vec2(p["waypoints"][k], what + ".waypoints[" + std::to_string(k) + "]"));
      if (o.waypoints.empty()) check.fail(p["waypoints"], what + ".waypoints is empty");
      o.speed = check.get(p, "speed", o.speed, 0, 10, what);
      o.start_time = check.get(p, "start_time", o.start_time, 0, 1e6, what);
      o.loop = check.get_bool(p, "loop", o.loop, what);
      o.material = material_name(check, p, "material", "person", scene, what);
      scene.occluders.push_back(o);
    }
  }
  for (const bool board : {false, true}) {
    const char* key = board ? "tag_boards" : "tags";
    if (const YAML::Node list = node[key]) {
      check.expect_list(list, cat("scene.", key));
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string what = cat("scene.", key, "[", std::to_string(i), "]");
        scene.tag_boards.push_back(read_tags(check, list[i], scene, board, i, what));
      }
    }
  }
}

}  // namespace lintel::sim
