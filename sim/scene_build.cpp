// SceneDesc -> primitives + ground truth. Walls are split around their openings into solid
// boxes (segments, sills, lintels, niche backs); casings are trim boxes proud of the wall face;
// each door leaf (with its handles) is built in a hinge frame and rotated about the hinge axis.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/scene.hpp"
#include "sim/tag_family.hpp"

namespace lintel::sim {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

// The wall's local frame: x along the wall from start, y = front normal, z up.
struct WallFrame {
  Vector3d origin, u, n;
  Vector3d at(double x, double y, double z) const {
    return origin + x * u + y * n + z * Vector3d::UnitZ();
  }
  Matrix3d axes() const {
    Matrix3d a;
    a << u, n, Vector3d::UnitZ();
    return a;
  }
};

class Builder {
 public:
  Builder(const SceneDesc& desc, Scene& scene) : desc_(desc), scene_(scene) {
    for (const auto& [name, material] : desc.materials) {
      index_[name] = static_cast<int>(scene.materials.size());
      scene.materials.push_back(material);
      scene.materials.back().name = name;
    }
  }

  int material(const std::string& name) const {
    const auto it = index_.find(name);
    if (it == index_.end()) throw std::invalid_argument("unknown material '" + name + "'");
    return it->second;
  }
  int object(const std::string& name) {
    scene_.object_names.push_back(name);
    return static_cast<int>(scene_.object_names.size()) - 1;
  }
  // Box spanning local [lo, hi] of a wall frame.
  void box(const WallFrame& f, const Vector3d& lo, const Vector3d& hi, int mat, int obj = -1) {
    if ((hi - lo).minCoeff() <= 1e-9) return;
    const Vector3d mid = 0.5 * (lo + hi);
    scene_.primitives.push_back(
        make_box(f.axes(), f.at(mid.x(), mid.y(), mid.z()), hi - lo, mat, obj));
  }

  void wall(const WallDesc& w);
  void door(const WallFrame& f, double thickness, const OpeningDesc& op, DoorwayTruth& doorway);
  void leaf(const WallFrame& f, double thickness, const OpeningDesc& op, const DoorDesc& d,
            const std::string& id, const std::string& hinge, double angle_deg, double x_open_hinge,
            double x_open_latch, double leaf_width, const std::string& other,
            DoorwayTruth& doorway);
  void handle(const HandleDesc& h, const DoorDesc& d, const Vector3d& spindle, const Vector3d& out,
              const Vector3d& along, int obj, DoorTruth& truth, bool front);

  void tag_board(const TagBoardDesc& b);

  void finish() {
    for (const BoxDesc& b : desc_.boxes) {
      const Matrix3d axes =
          Eigen::AngleAxisd(b.yaw_deg * kDegToRad, Vector3d::UnitZ()).toRotationMatrix();
      scene_.primitives.push_back(
          make_box(axes, b.center, b.size, material(b.material), b.id.empty() ? -1 : object(b.id)));
    }
    if (desc_.floor)
      scene_.planes.push_back(
          make_plane(Vector3d::Zero(), Vector3d::UnitZ(), material(desc_.floor_material), -1));
    for (const OccluderDesc& o : desc_.occluders) {
      scene_.occluders.push_back(o);
      scene_.occluder_materials.push_back(material(o.material));
      scene_.occluder_objects.push_back(object(o.id.empty() ? "occluder" : o.id));
    }
    for (const TagBoardDesc& b : desc_.tag_boards) tag_board(b);
    scene_.primitive_decals.assign(scene_.primitives.size(), {});
    for (std::size_t i = 0; i < scene_.decals.size(); ++i)
      for (const int p : scene_.decals[i].surfaces)
        scene_.primitive_decals[static_cast<std::size_t>(p)].push_back(static_cast<int>(i));
    scene_.light = desc_.light;
  }

 private:
  // What tags printed on a wall or a leaf need to know about it.
  struct WallInfo {
    WallFrame f;
    double length = 0, height = 0, half_thickness = 0;
    std::vector<std::array<double, 4>> holes;  // openings: along0, z0, along1, z1
    int first = 0, last = 0;                   // its primitives [first, last)
    bool glass = false;
  };
  struct LeafInfo {
    Vector3d H, X, N;
    double eta_front = 0, thickness = 0, width = 0, zb = 0, zt = 0;
    int primitive = 0;
    bool glass = false;
  };

  const SceneDesc& desc_;
  Scene& scene_;
  std::map<std::string, int> index_;
  std::map<std::string, WallInfo> walls_;
  std::map<std::string, LeafInfo> leaves_;
};

void Builder::wall(const WallDesc& w) {
  const Eigen::Vector2d dir2 = w.end - w.start;
  const double length = dir2.norm();
  if (length < 1e-6) throw std::invalid_argument("wall '" + w.id + "' has zero length");
  WallFrame f;
  f.origin = Vector3d(w.start.x(), w.start.y(), 0);
  f.u = Vector3d(dir2.x(), dir2.y(), 0) / length;
  f.n = Vector3d(-f.u.y(), f.u.x(), 0);
  const double t = w.thickness / 2;
  const double height = w.height;
  const int mat = material(w.material);
  std::vector<OpeningDesc> openings = w.openings;
  std::sort(openings.begin(), openings.end(),
            [](const OpeningDesc& a, const OpeningDesc& b) { return a.offset < b.offset; });
  WallInfo info;
  info.f = f;
  info.length = length;
  info.height = height;
  info.half_thickness = t;
  info.first = static_cast<int>(scene_.primitives.size());
  info.glass = scene_.materials[static_cast<std::size_t>(mat)].glass;
  double cursor = 0;
  for (const OpeningDesc& op : openings) {
    info.holes.push_back({op.offset, op.sill, op.offset + op.width, op.sill + op.height});
    const double a0 = op.offset, a1 = op.offset + op.width;
    const double zb = op.sill, zt = op.sill + op.height;
    if (a0 < cursor - 1e-9 || a1 > length + 1e-9 || zt > height + 1e-9)
      throw std::invalid_argument("opening '" + op.id + "' of wall '" + w.id +
                                  "' overlaps another opening or leaves the wall");
    box(f, {cursor, -t, 0}, {a0, t, height}, mat);
    box(f, {a0, -t, 0}, {a1, t, zb}, mat);
    box(f, {a0, -t, zt}, {a1, t, height}, mat);
    if (op.kind == "niche") box(f, {a0, -t, zb}, {a1, t - op.depth, zt}, mat);
    if (op.kind == "window" && op.glass_recess >= 0)
      box(f, {a0, t - op.glass_recess - 0.006, zb}, {a1, t - op.glass_recess, zt},
          material("glass"));
    if (op.casing) {
      const CasingDesc& c = *op.casing;
      const int cm = material(c.material);
      for (const double side : {1.0, -1.0}) {
        if (side < 0 && !c.both_faces) break;
        const double y0 = side > 0 ? t : -t - c.depth;
        const double y1 = side > 0 ? t + c.depth : -t;
        const double top = std::min(zt + c.width, height);
        box(f, {a0 - c.width, y0, zb}, {a0, y1, top}, cm);
        box(f, {a1, y0, zb}, {a1 + c.width, y1, top}, cm);
        box(f, {a0, y0, zt}, {a1, y1, top}, cm);
        if (zb > 0)
          box(f, {a0 - c.width, y0, std::max(0.0, zb - c.width)}, {a1 + c.width, y1, zb}, cm);
      }
    }
    if (op.kind == "doorway") {
      DoorwayTruth doorway;
      doorway.id = op.id;
      doorway.center = f.at(0.5 * (a0 + a1), t, 0);
      doorway.normal = f.n;
      doorway.width = op.width;
      doorway.height = op.height;
      doorway.corners = {f.at(a0, t, zb), f.at(a1, t, zb), f.at(a1, t, zt), f.at(a0, t, zt)};
      if (op.door) door(f, w.thickness, op, doorway);
      scene_.doorways.push_back(doorway);
    }
    cursor = a1;
  }
  box(f, {cursor, -t, 0}, {length, t, height}, mat);
  // Door leaves and their handles were pushed in between; a tag checks the plane it lies in.
  info.last = static_cast<int>(scene_.primitives.size());
  walls_[w.id] = info;
}

void Builder::door(const WallFrame& f, double thickness, const OpeningDesc& op,
                   DoorwayTruth& doorway) {
  const DoorDesc& d = *op.door;
  const double a0 = op.offset, a1 = op.offset + op.width, g = d.gap;
  // "left" seen from the front is +u (the viewer faces -n, so their left is +u).
  const bool left = d.hinge == "left";
  if (!d.is_double) {
    leaf(f, thickness, op, d, d.id, d.hinge, d.angle_deg, left ? a1 : a0, left ? a0 : a1,
         op.width - 2 * g, "", doorway);
    return;
  }
  const double mid = 0.5 * (a0 + a1);
  const double w = (op.width - 3 * g) / 2;
  const std::string second = d.second_id.empty() ? d.id + "b" : d.second_id;
  leaf(f, thickness, op, d, d.id, d.hinge, d.angle_deg, left ? a1 : a0, mid, w, second, doorway);
  leaf(f, thickness, op, d, second, left ? "right" : "left", d.second_angle_deg, left ? a0 : a1,
       mid, w, d.id, doorway);
  // One leaf open, the other shut (the wheelchair paper's "double door with one door shut"):
  // the passable doorway is the open leaf's half of the opening, not the whole opening,
  // whose centre lies on the shut leaf's edge.
  const bool first_open = door_state(d.angle_deg) == "open";
  const bool second_open = door_state(d.second_angle_deg) == "open";
  if (first_open == second_open) return;
  if (door_state(first_open ? d.second_angle_deg : d.angle_deg) != "closed") return;
  const double h0 = first_open ? (left ? a1 : a0) : (left ? a0 : a1);  // the open half's jamb
  const double t = thickness / 2;
  const double zb = op.sill, zt = op.sill + op.height;
  doorway.center = f.at(0.5 * (h0 + mid), t, 0);
  doorway.width = std::abs(mid - h0);
  doorway.corners = {f.at(std::min(h0, mid), t, zb), f.at(std::max(h0, mid), t, zb),
                     f.at(std::max(h0, mid), t, zt), f.at(std::min(h0, mid), t, zt)};
  doorway.door = first_open ? d.id : second;
}

void Builder::leaf(const WallFrame& f, double thickness, const OpeningDesc& op, const DoorDesc& d,
                   const std::string& id, const std::string& hinge, double angle_deg,
                   double x_open_hinge, double x_open_latch, double leaf_width,
                   const std::string& other, DoorwayTruth& doorway) {
  const double t = thickness / 2;
  const double th = d.thickness;
  const bool push = d.swing == "push";
  const bool left = hinge == "left";
  const Vector3d X0 = left ? -f.u : f.u;  // hinge -> latch, closed
  const double x_hinge = x_open_hinge + (left ? -d.gap : d.gap);
  const double y_front = t - d.inset;
  // The hinge knuckle is on the side the door opens to, so the leaf clears the jamb.
  const Vector3d H = f.at(x_hinge, push ? y_front - th : y_front, 0);
  const double psi = angle_deg * kDegToRad, c = std::cos(psi), s = std::sin(psi);
  const Vector3d X = push ? Vector3d(c * X0 - s * f.n) : Vector3d(c * X0 + s * f.n);
  const Vector3d N = push ? Vector3d(s * X0 + c * f.n) : Vector3d(-s * X0 + c * f.n);
  const double eta_front = push ? th : 0.0;
  const double zb = op.sill + d.undercut, zt = op.sill + op.height - d.gap;
  const int obj = object(id);
  Matrix3d axes;
  axes << X, N, Vector3d::UnitZ();
  const Vector3d centre =
      H + 0.5 * leaf_width * X + (eta_front - 0.5 * th) * N + 0.5 * (zb + zt) * Vector3d::UnitZ();
  scene_.primitives.push_back(
      make_box(axes, centre, {leaf_width, th, zt - zb}, material(d.material), obj));
  leaves_[id] = LeafInfo{H,
                         X,
                         N,
                         eta_front,
                         th,
                         leaf_width,
                         zb,
                         zt,
                         static_cast<int>(scene_.primitives.size()) - 1,
                         scene_.materials[static_cast<std::size_t>(material(d.material))].glass};

  DoorTruth truth;
  truth.id = id;
  const auto P = [&](double xi, double zeta) {
    return Vector3d(H + xi * X + eta_front * N + zeta * Vector3d::UnitZ());
  };
  truth.corners = {P(0, zb), P(leaf_width, zb), P(leaf_width, zt), P(0, zt)};
  const auto O = [&](double x, double z) { return f.at(x, t, z); };
  const double ob = op.sill, ot = op.sill + op.height;
  truth.opening_corners = {O(x_open_hinge, ob), O(x_open_latch, ob), O(x_open_latch, ot),
                           O(x_open_hinge, ot)};
  truth.center = 0.25 * (truth.corners[0] + truth.corners[1] + truth.corners[2] + truth.corners[3]);
  truth.normal = N;
  truth.width = leaf_width;
  truth.height = zt - zb;
  truth.hinge_point = H;
  truth.hinge_direction = Vector3d::UnitZ();
  truth.hinge_side = hinge;
  truth.angle_deg = angle_deg;
  truth.state = door_state(angle_deg);
  truth.double_door = other;
  truth.object = obj;
  if (d.handle) {
    const HandleDesc& h = *d.handle;
    const double xi = leaf_width - h.edge_offset;
    if (h.faces != "back")
      handle(h, d, H + xi * X + eta_front * N + h.height * Vector3d::UnitZ(), N, X, obj, truth,
             true);
    if (h.faces != "front")
      handle(h, d, H + xi * X + (eta_front - th) * N + h.height * Vector3d::UnitZ(), -N, X, obj,
             truth, false);
  }
  if (doorway.door.empty()) doorway.door = id;
  doorway.door_objects.push_back(obj);
  scene_.doors.push_back(truth);
}

// One handle on one face: `spindle` on the door surface, `out` away from the surface, `along`
// hinge -> latch. The lever points from the spindle towards the hinge, as real levers do.
void Builder::handle(const HandleDesc& h, const DoorDesc& d, const Vector3d& spindle,
                     const Vector3d& out, const Vector3d& along, int obj, DoorTruth& truth,
                     bool front) {
  const int mat = material(h.material);
  auto& prims = scene_.primitives;
  // The handle is an object of its own so sensors can count the returns it gets.
  if (truth.handle_object < 0) truth.handle_object = object(truth.id + "/handle");
  obj = truth.handle_object;
  prims.push_back(make_cylinder(spindle, spindle + 0.012 * out, h.rose_diameter / 2, mat, obj));
  const double r = h.diameter / 2;
  const Vector3d tip = spindle + h.standoff * out;
  DoorTruth::Handle gt;
  gt.type = h.type;
  if (h.type == "knob") {
    prims.push_back(
        make_cylinder(spindle, spindle + (h.standoff - 0.8 * r) * out, 0.009, mat, obj));
    prims.push_back(make_sphere(tip, r, mat, obj));
    gt.position = tip;
    gt.axis = out;
  } else {
    prims.push_back(make_cylinder(spindle, tip, r, mat, obj));
    prims.push_back(make_cylinder(tip + r * along, tip - h.length * along, r, mat, obj));
    gt.position = tip - 0.5 * h.length * along;
    gt.axis = -along;
  }
  const bool push = d.swing == "push";
  const std::string front_side = push ? "push" : "pull";
  const std::string back_side = push ? "pull" : "push";
  gt.side = h.faces == "both" ? "both" : (front ? front_side : back_side);
  if (front || !truth.handle) truth.handle = gt;
}

void Builder::tag_board(const TagBoardDesc& b) {
  const TagFamily& family = tag_family(b.family);
  const std::string what =
      b.name.empty() ? "tag " + std::to_string(b.first_id) : "tag board '" + b.name + "'";
  const double cell = b.size / family.width_at_border;
  const double ring = family.ring() * cell;
  if ((b.rows > 1 || b.cols > 1) && b.spacing < 2 * ring - 1e-9)
    throw std::invalid_argument(what + ": spacing " + std::to_string(b.spacing) +
                                " m is less than the two outer rings of cells (" +
                                std::to_string(2 * ring) + " m) that tags need between them");
  if (b.margin < ring - 1e-9)
    throw std::invalid_argument(what + ": margin " + std::to_string(b.margin) +
                                " m is less than the tag's outer ring of cells (" +
                                std::to_string(ring) + " m)");
  const double grid_w = b.cols * b.size + (b.cols - 1) * b.spacing;
  const double grid_h = b.rows * b.size + (b.rows - 1) * b.spacing;
  TagDecal decal;
  decal.half_width = grid_w / 2 + b.margin;
  decal.half_height = grid_h / 2 + b.margin;
  decal.x0 = -grid_w / 2 - ring;
  decal.y0 = -grid_h / 2 - ring;
  // A lone tag's square (total_width cells) is wider than size + spacing; boards are checked above.
  decal.pitch = std::max(b.size + b.spacing, family.total_width * cell);
  decal.cell = cell;
  decal.rows = b.rows;
  decal.cols = b.cols;
  decal.total_width = family.total_width;

  const TagPlacement& p = b.place;
  const auto rotate = [&](double deg) {
    const double c = std::cos(deg * kDegToRad), s = std::sin(deg * kDegToRad);
    const Vector3d right = c * decal.right + s * decal.up;
    decal.up = -s * decal.right + c * decal.up;
    decal.right = right;
  };
  // The patch's four corners, for the checks that it fits on its surface.
  const auto corners = [&] {
    std::array<Vector3d, 4> c;
    for (int i = 0; i < 4; ++i)
      c[static_cast<std::size_t>(i)] = decal.origin +
                                       ((i & 1) ? 1.0 : -1.0) * decal.half_width * decal.right +
                                       ((i & 2) ? 1.0 : -1.0) * decal.half_height * decal.up;
    return c;
  };
  const bool front = p.face == "front";
  if (!p.wall.empty()) {
    const auto it = walls_.find(p.wall);
    if (it == walls_.end()) throw std::invalid_argument(what + ": no wall '" + p.wall + "'");
    const WallInfo& w = it->second;
    if (w.glass) throw std::invalid_argument(what + ": wall '" + p.wall + "' is glass");
    decal.out = front ? w.f.n : Vector3d(-w.f.n);
    decal.up = Vector3d::UnitZ();
    decal.right = decal.up.cross(decal.out);
    decal.origin = w.f.at(p.at.x(), front ? w.half_thickness : -w.half_thickness, p.at.y());
    rotate(p.rotate_deg);
    double a0 = 1e9, a1 = -1e9, z0 = 1e9, z1 = -1e9;
    for (const Vector3d& c : corners()) {
      const double a = (c - w.f.origin).dot(w.f.u);
      a0 = std::min(a0, a);
      a1 = std::max(a1, a);
      z0 = std::min(z0, c.z());
      z1 = std::max(z1, c.z());
    }
    if (a0 < -1e-9 || a1 > w.length + 1e-9 || z0 < -1e-9 || z1 > w.height + 1e-9)
      throw std::invalid_argument(what + " does not fit on wall '" + p.wall + "'");
    for (const auto& h : w.holes)
      if (a1 > h[0] + 1e-9 && a0 < h[2] - 1e-9 && z1 > h[1] + 1e-9 && z0 < h[3] - 1e-9)
        throw std::invalid_argument(what + " overlaps an opening of wall '" + p.wall + "'");
    for (int i = w.first; i < w.last; ++i) decal.surfaces.push_back(i);
  } else if (!p.door.empty()) {
    const auto it = leaves_.find(p.door);
    if (it == leaves_.end()) throw std::invalid_argument(what + ": no door leaf '" + p.door + "'");
    const LeafInfo& l = it->second;
    if (l.glass) throw std::invalid_argument(what + ": door '" + p.door + "' is glass");
    decal.out = front ? l.N : Vector3d(-l.N);
    decal.up = Vector3d::UnitZ();
    decal.right = decal.up.cross(decal.out);
    decal.origin = l.H + p.at.x() * l.X + (front ? l.eta_front : l.eta_front - l.thickness) * l.N +
                   p.at.y() * Vector3d::UnitZ();
    rotate(p.rotate_deg);
    for (const Vector3d& c : corners()) {
      const double xi = (c - l.H).dot(l.X);
      if (xi < -1e-9 || xi > l.width + 1e-9 || c.z() < l.zb - 1e-9 || c.z() > l.zt + 1e-9)
        throw std::invalid_argument(what + " does not fit on door leaf '" + p.door + "'");
    }
    decal.surfaces.push_back(l.primitive);
  } else {
    const Matrix3d R = (Eigen::AngleAxisd(p.rpy_deg.z() * kDegToRad, Vector3d::UnitZ()) *
                        Eigen::AngleAxisd(p.rpy_deg.y() * kDegToRad, Vector3d::UnitY()) *
                        Eigen::AngleAxisd(p.rpy_deg.x() * kDegToRad, Vector3d::UnitX()))
                           .toRotationMatrix();
    decal.right = R.col(0);
    decal.up = R.col(1);
    decal.out = R.col(2);
    decal.origin = p.center;
    const int mat = material(p.material);
    if (scene_.materials[static_cast<std::size_t>(mat)].glass)
      throw std::invalid_argument(what + ": a tag board cannot be glass");
    scene_.primitives.push_back(make_box(R, p.center - 0.5 * p.thickness * decal.out,
                                         {2 * decal.half_width, 2 * decal.half_height, p.thickness},
                                         mat, -1));
    decal.surfaces.push_back(static_cast<int>(scene_.primitives.size()) - 1);
  }

  const auto at = [&](double x, double y) {
    return Vector3d(decal.origin + x * decal.right + y * decal.up);
  };
  for (int r = 0; r < b.rows; ++r) {
    for (int c = 0; c < b.cols; ++c) {
      const int id = b.first_id + r * b.cols + c;
      if (id >= static_cast<int>(family.codes.size()))
        throw std::invalid_argument(what + ": tag id " + std::to_string(id) + " is beyond " +
                                    family.name + "'s " + std::to_string(family.codes.size()) +
                                    " codes");
      decal.cells.push_back(family.cells(id));
      const double pitch = b.size + b.spacing;
      const double bx = -grid_w / 2 + c * pitch, by = -grid_h / 2 + r * pitch, s = b.size;
      TagTruth truth;
      truth.id = id;
      truth.family = family.name;
      truth.board = b.name;
      truth.size = s;
      truth.corners = {at(bx, by), at(bx + s, by), at(bx + s, by + s), at(bx, by + s)};
      truth.pose.translation() = at(bx + s / 2, by + s / 2);
      Matrix3d axes;
      axes << decal.right, -decal.up,
          -decal.out;  // apriltag_pose.h: x right, y down, z into the tag
      truth.pose.linear() = axes;
      scene_.tags.push_back(truth);
    }
  }
  scene_.decals.push_back(decal);
}

}  // namespace

void build_scene(const SceneDesc& desc, Scene& scene) {
  Builder builder(desc, scene);
  for (const WallDesc& w : desc.walls) builder.wall(w);
  builder.finish();
  scene.bvh.build(scene.primitives);
}

}  // namespace lintel::sim
