// The simulated scene: what a scenario's `scene:` section describes (SceneDesc, read by
// scenario_yaml.cpp) and what it is built into (Scene: primitives in a BVH plus the ground truth
// of every door and doorway). Coordinates are the scene frame: x, y on the floor, z up, metres.
//
// Walls run from `start` to `end`; their front face is on the left of that direction (the
// normal n = z x u, u = (end - start)/|end - start|). Openings are cut at `offset` along the wall
// from `start`. "Left"/"right" hinge sides are as seen by a viewer standing in front of the wall
// (on the n side). A push door opens away from that viewer, a pull door towards them.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sim/bvh.hpp"
#include "sim/geometry.hpp"

namespace lintel::sim {

struct HandleDesc {
  std::string type = "lever";  // lever | knob
  double height = 1.0;         // grasp point above the floor, m (ADA: 0.86-1.22)
  double length = 0.12;        // lever length, m (0.10-0.15 typical)
  double diameter = 0.02;      // lever bar or knob diameter, m (knob default 0.055 if unset)
  double standoff = 0.06;      // door surface to lever axis / knob centre, m
  double rose_diameter = 0.05;
  double edge_offset = 0.065;  // latch edge of the leaf to the handle spindle, m
  std::string faces = "both";  // front | back | both
  std::string material = "metal";
};

struct DoorDesc {
  std::string id;
  std::string hinge = "left";  // left | right, seen from the front
  std::string swing = "push";  // push (away from the front) | pull (towards it)
  double angle_deg = 0;        // 0 closed .. 110
  double thickness = 0.04;
  double inset = 0;        // leaf front face behind the wall front face, m (negative: proud)
  double gap = 0.005;      // clearance at the sides and top, m
  double undercut = 0.01;  // clearance above the floor/sill, m
  std::string material = "door";
  bool is_double = false;  // a second leaf hinged on the other side
  std::string second_id;   // id of the second leaf (default: id + "b")
  double second_angle_deg = 0;
  std::optional<HandleDesc> handle;
};

struct CasingDesc {
  double width = 0.07;   // trim face width beside and above the opening, m
  double depth = 0.015;  // how far the trim stands proud of the wall face, m
  std::string material = "frame";
  bool both_faces = true;
};

struct OpeningDesc {
  std::string id;
  std::string kind = "doorway";  // doorway | window | niche
  double offset = 0, width = 0.9, height = 2.05, sill = 0;
  double depth = 0.06;       // niche only: recess depth from the front face, m
  double glass_recess = -1;  // window only: glass pane this far behind the front face (<0: none)
  std::optional<CasingDesc> casing;
  std::optional<DoorDesc> door;
};

struct WallDesc {
  std::string id;
  Eigen::Vector2d start = Eigen::Vector2d::Zero(), end = Eigen::Vector2d::UnitX();
  double height = 2.5, thickness = 0.12;
  std::string material = "wall";
  std::vector<OpeningDesc> openings;
};

struct BoxDesc {
  std::string id;
  Eigen::Vector3d center = Eigen::Vector3d::Zero(), size = Eigen::Vector3d::Constant(0.5);
  double yaw_deg = 0;
  std::string material = "clutter";
};

struct OccluderDesc {
  std::string id;
  double radius = 0.25, height = 1.75;  // person-sized
  std::vector<Eigen::Vector2d> waypoints;
  double speed = 1.0, start_time = 0;  // m/s, s
  bool loop = true;                    // walk back and forth along the waypoints
  std::string material = "person";
};

// Where a tag patch or board is printed. Exactly one of: on a wall face (`wall`), on a door
// leaf face (`door`), or free-standing (neither: a thin board of `thickness` and `material` is
// built behind the printed face). The patch frame is x = the print's right, y = its up,
// z = out of the printed face, origin at the patch centre.
struct TagPlacement {
  std::string wall, door;
  std::string face = "front";                    // front | back of the wall / leaf
  Eigen::Vector2d at = Eigen::Vector2d::Zero();  // wall: along from start, height; door: from
                                                 // the hinge edge across the leaf, height
  double rotate_deg = 0;  // wall/door: in-plane rotation, counter-clockwise seen from the front
  Eigen::Vector3d center = Eigen::Vector3d::Zero();   // free-standing: patch centre
  Eigen::Vector3d rpy_deg = Eigen::Vector3d::Zero();  // free-standing: R = Rz Ry Rx of the patch
  double thickness = 0.005;
  std::string material = "paper";
};

// A grid of AprilTags on white paper (a single tag is a 1 x 1 board). Tag (row r, column c) has
// id first_id + r * cols + c; row 0 is the bottom row, column 0 the left one (seen from the
// printed side), as in Kalibr's aprilgrid.
struct TagBoardDesc {
  std::string name;  // ground truth: board of each tag ("" for a single tag)
  std::string family = "tag36h11";
  int first_id = 0, rows = 1, cols = 1;
  double size = 0.16;  // outer edge of the black border (AprilTag's tag size), m
  double spacing = 0;  // gap between the border squares of neighbouring tags, m
  double margin = 0;   // white paper beyond the outer tags' border squares, m
  TagPlacement place;
};

struct LightDesc {
  Eigen::Vector3d direction{-0.4, 0.3, -1.0};  // direction the light travels (towards the floor)
  double ambient = 0.35, diffuse = 0.65;
};

struct SceneDesc {
  std::map<std::string, Material> materials;  // defaults (default_materials()) plus the file's
  bool floor = true;
  std::string floor_material = "floor";
  std::vector<WallDesc> walls;
  std::vector<BoxDesc> boxes;
  std::vector<OccluderDesc> occluders;
  std::vector<TagBoardDesc> tag_boards;  // `tags` (1 x 1) and `tag_boards`
  LightDesc light;
};

std::map<std::string, Material> default_materials();

struct DoorTruth {
  struct Handle {
    Eigen::Vector3d position, axis;
    std::string type, side;
  };
  std::string id;
  std::array<Eigen::Vector3d, 4> corners, opening_corners;  // hinge-bottom, latch-bottom, ...
  Eigen::Vector3d center, normal;
  double width = 0, height = 0;
  Eigen::Vector3d hinge_point, hinge_direction;
  std::string hinge_side;
  double angle_deg = 0;
  std::string state;
  std::optional<Handle> handle;
  std::string double_door;  // other leaf, "" for a single door
  int object = -1;
  int handle_object = -1;  // the handle's primitives (both faces); -1 without a handle
};

struct DoorwayTruth {
  std::string id, door;            // door: first leaf in the opening, "" when empty
  Eigen::Vector3d center, normal;  // floor centre; wall normal (simulate() orients it)
  double width = 0, height = 0;
  std::array<Eigen::Vector3d, 4> corners;  // the opening in the wall front face
  std::vector<int> door_objects;           // leaves that fill it
};

// One AprilTag. `corners` are the border square's outer corners in the order the AprilTag
// detector returns them (apriltag.h, detection p[0..3], counter-clockwise in the tag's frame):
// bottom-left, bottom-right, top-right, top-left as the tag is seen from its printed side.
// `pose` is T_scene_tag in the convention of apriltag_pose.h: origin at the tag centre, x right,
// y down, z into the tag (away from a viewer in front of it).
struct TagTruth {
  int id = 0;
  std::string family, board;
  double size = 0;
  std::array<Eigen::Vector3d, 4> corners;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

// A printed patch as the RGB camera sees it: white paper with tag cells, lying on the front face
// (normal `out`) of `surfaces` (primitive indices). Depth and laser ignore it.
struct TagDecal {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // patch centre
  Eigen::Vector3d right = Eigen::Vector3d::UnitX(), up = Eigen::Vector3d::UnitY(),
                  out = Eigen::Vector3d::UnitZ();
  double half_width = 0, half_height = 0;  // white paper, m
  double x0 = 0, y0 = 0;  // patch-frame lower-left corner of tag (0, 0)'s total_width square
  double pitch = 0, cell = 0;
  int rows = 1, cols = 1, total_width = 10;
  std::vector<std::vector<bool>> cells;  // per tag r * cols + c: total_width^2, row 0 at the top
  std::vector<int> surfaces;
  // Paper (true), ink (false) or not on the patch (nullopt) at a point of a surface.
  std::optional<bool> white_at(const Eigen::Vector3d& p) const;
};

std::string door_state(double angle_deg);  // closed < 2 deg, ajar 2-45, open > 45

class Scene {
 public:
  std::vector<Material> materials;
  std::vector<std::string> object_names;
  std::vector<Primitive> primitives;  // finite, static: in the BVH
  std::vector<Primitive> planes;      // infinite (the floor)
  std::vector<DoorTruth> doors;
  std::vector<DoorwayTruth> doorways;
  std::vector<OccluderDesc> occluders;
  std::vector<int> occluder_materials, occluder_objects;
  std::vector<TagTruth> tags;
  std::vector<TagDecal> decals;
  std::vector<std::vector<int>> primitive_decals;  // per static primitive: decals printed on it
  LightDesc light;
  Bvh bvh;

  Scene() = default;
  Scene(const Scene&) = delete;  // the BVH points into `primitives`
  Scene& operator=(const Scene&) = delete;
};

// Builds primitives and ground truth; throws std::invalid_argument for inconsistent geometry
// (the YAML reader checks ranges and locations first).
void build_scene(const SceneDesc& desc, Scene& scene);

// Where an occluder is at time t.
Eigen::Vector2d occluder_position(const OccluderDesc& occluder, double time_s);

// The scene at one instant: static BVH + planes + the occluders where they are at `time_s`.
class World {
 public:
  World(const Scene& scene, double time_s);
  // Nearest hit; glass is skipped unless `see_glass` (depth and laser never see glass).
  Hit cast(const Ray& ray, bool see_glass, double t_max = 1e9) const;
  const Primitive& primitive(int index) const;
  const Material& material(const Hit& hit) const {
    return scene_->materials[static_cast<std::size_t>(primitive(hit.primitive).material)];
  }
  const Scene& scene() const { return *scene_; }

 private:
  const Scene* scene_;
  std::vector<Primitive> dynamic_;
};

}  // namespace lintel::sim
