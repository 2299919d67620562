// SceneDesc -> primitives + ground truth. Walls are split around their openings into solid
// boxes (segments, sills, lintels, niche backs); casings are trim boxes proud of the wall face;
// each door leaf (with its handles) is built in a hinge frame and rotated about the hinge axis.
#include <algorithm>
#include <cmath>
#include <Eigen/Geometry>
#include <stdexcept>

#include "sim/scene.hpp"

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
    scene_.primitives.push_back(make_box(f.axes(), f.at(mid.x(), mid.y(), mid.z()), hi - lo, mat, obj));
  }

  void wall(const WallDesc& w);
  void door(const WallFrame& f, double thickness, const OpeningDesc& op, DoorwayTruth& doorway);
  void leaf(const WallFrame& f, double thickness, const OpeningDesc& op, const DoorDesc& d,
            const std::string& id, const std::string& hinge, double angle_deg, double x_open_hinge,
            double x_open_latch, double leaf_width, const std::string& other, DoorwayTruth& doorway);
  void handle(const HandleDesc& h, const DoorDesc& d, const Vector3d& spindle, const Vector3d& out,
              const Vector3d& along, int obj, DoorTruth& truth, bool front);

  void finish() {
    for (const BoxDesc& b : desc_.boxes) {
      const Matrix3d axes =
          Eigen::AngleAxisd(b.yaw_deg * kDegToRad, Vector3d::UnitZ()).toRotationMatrix();
      scene_.primitives.push_back(
          make_box(axes, b.center, b.size, material(b.material), b.id.empty() ? -1 : object(b.id)));
    }
    if (desc_.floor)
      scene_.planes.push_back(make_plane(Vector3d::Zero(), Vector3d::UnitZ(),
                                         material(desc_.floor_material), -1));
    for (const OccluderDesc& o : desc_.occluders) {
      scene_.occluders.push_back(o);
      scene_.occluder_materials.push_back(material(o.material));
      scene_.occluder_objects.push_back(object(o.id.empty() ? "occluder" : o.id));
    }
    scene_.light = desc_.light;
  }

 private:
  const SceneDesc& desc_;
  Scene& scene_;
  std::map<std::string, int> index_;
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
  double cursor = 0;
  for (const OpeningDesc& op : openings) {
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
        if (zb > 0) box(f, {a0 - c.width, y0, std::max(0.0, zb - c.width)}, {a1 + c.width, y1, zb}, cm);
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
  const Vector3d centre = H + 0.5 * leaf_width * X + (eta_front - 0.5 * th) * N +
                          0.5 * (zb + zt) * Vector3d::UnitZ();
  scene_.primitives.push_back(
      make_box(axes, centre, {leaf_width, th, zt - zb}, material(d.material), obj));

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
      handle(h, d, H + xi * X + eta_front * N + h.height * Vector3d::UnitZ(), N, X, obj, truth, true);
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
  prims.push_back(make_cylinder(spindle, spindle + 0.012 * out, h.rose_diameter / 2, mat, obj));
  const double r = h.diameter / 2;
  const Vector3d tip = spindle + h.standoff * out;
  DoorTruth::Handle gt;
  gt.type = h.type;
  if (h.type == "knob") {
    prims.push_back(make_cylinder(spindle, spindle + (h.standoff - 0.8 * r) * out, 0.009, mat, obj));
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

}  // namespace

void build_scene(const SceneDesc& desc, Scene& scene) {
  Builder builder(desc, scene);
  for (const WallDesc& w : desc.walls) builder.wall(w);
  builder.finish();
  scene.bvh.build(scene.primitives);
}

}  // namespace lintel::sim
