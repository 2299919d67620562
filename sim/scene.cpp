// Default materials, occluder motion and the per-instant World.
#include <algorithm>
#include <cmath>

#include "sim/scene.hpp"

namespace lintel::sim {

std::map<std::string, Material> default_materials() {
  std::map<std::string, Material> m;
  const auto add = [&](const std::string& name, Eigen::Vector3d color, double reflectivity,
                       bool specular, bool glass, Texture texture) {
    m[name] = Material{name, color, reflectivity, specular, glass, texture};
  };
  // Reflectivities are plausible near-IR (905 nm) diffuse reflectances: white paint ~0.8,
  // wood ~0.5, brushed steel high but specular, dark clothing ~0.3.
  add("wall", {0.88, 0.87, 0.84}, 0.80, false, false, Texture::Noise);
  add("white_wall", {0.93, 0.93, 0.92}, 0.85, false, false, Texture::None);
  add("door", {0.55, 0.36, 0.20}, 0.50, false, false, Texture::Wood);
  add("white_door", {0.90, 0.90, 0.88}, 0.80, false, false, Texture::None);
  add("frame", {0.80, 0.78, 0.74}, 0.70, false, false, Texture::None);
  add("metal", {0.72, 0.72, 0.74}, 0.95, true, false, Texture::None);
  add("brass", {0.78, 0.62, 0.30}, 0.90, true, false, Texture::None);
  add("black_plastic", {0.08, 0.08, 0.08}, 0.10, false, false, Texture::None);
  add("glass", {0.70, 0.85, 0.90}, 0.05, true, true, Texture::None);
  add("floor", {0.45, 0.43, 0.40}, 0.40, false, false, Texture::Noise);
  add("person", {0.25, 0.30, 0.45}, 0.35, false, false, Texture::Noise);
  add("clutter", {0.30, 0.50, 0.35}, 0.55, false, false, Texture::None);
  add("paper", {0.90, 0.90, 0.88}, 0.80, false, false, Texture::None);  // tag board backing
  return m;
}

std::string door_state(double angle_deg) {
  if (angle_deg < 2.0) return "closed";
  if (angle_deg <= 45.0) return "ajar";
  return "open";
}

std::optional<bool> TagDecal::white_at(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d d = p - origin;
  if (std::fabs(d.dot(out)) > 1e-4) return std::nullopt;  // another face of the surface
  const double x = d.dot(right), y = d.dot(up);
  if (std::fabs(x) > half_width || std::fabs(y) > half_height) return std::nullopt;
  const double span = total_width * cell;
  const double fx = (x - x0) / pitch, fy = (y - y0) / pitch;
  const double c = std::floor(fx), r = std::floor(fy);
  if (c < 0 || r < 0 || c >= cols || r >= rows) return true;
  const double lx = x - x0 - c * pitch, ly = y - y0 - r * pitch;  // inside the tag's square
  if (lx >= span || ly >= span) return true;                      // the paper between tags
  const int column = std::min(total_width - 1, static_cast<int>(lx / cell));
  const int row = total_width - 1 - std::min(total_width - 1, static_cast<int>(ly / cell));
  const auto& tag = cells[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) +
                          static_cast<std::size_t>(c)];
  return static_cast<bool>(tag[static_cast<std::size_t>(row * total_width + column)]);
}

Eigen::Vector2d occluder_position(const OccluderDesc& occluder, double time_s) {
  const auto& points = occluder.waypoints;
  if (points.size() == 1) return points.front();
  double total = 0;
  for (std::size_t i = 1; i < points.size(); ++i) total += (points[i] - points[i - 1]).norm();
  double s = std::max(0.0, time_s - occluder.start_time) * occluder.speed;
  if (total <= 0) return points.front();
  if (occluder.loop) {
    s = std::fmod(s, 2 * total);
    if (s > total) s = 2 * total - s;  // walk back
  } else {
    s = std::min(s, total);
  }
  for (std::size_t i = 1; i < points.size(); ++i) {
    const double length = (points[i] - points[i - 1]).norm();
    if (s <= length && length > 0)
      return points[i - 1] + (s / length) * (points[i] - points[i - 1]);
    s -= length;
  }
  return points.back();
}

World::World(const Scene& scene, double time_s) : scene_(&scene) {
  for (std::size_t i = 0; i < scene.occluders.size(); ++i) {
    const OccluderDesc& person = scene.occluders[i];
    const Eigen::Vector2d xy = occluder_position(person, time_s);
    const double head_radius = std::min(0.11, person.radius);
    const double body_top = person.height - 2 * head_radius;
    const int material = scene.occluder_materials[i];
    const int object = scene.occluder_objects[i];
    dynamic_.push_back(make_cylinder({xy.x(), xy.y(), 0.0}, {xy.x(), xy.y(), body_top},
                                     person.radius, material, object));
    dynamic_.push_back(
        make_sphere({xy.x(), xy.y(), body_top + head_radius}, head_radius, material, object));
  }
}

const Primitive& World::primitive(int index) const {
  const auto i = static_cast<std::size_t>(index);
  const std::size_t n_static = scene_->primitives.size();
  const std::size_t n_planes = scene_->planes.size();
  if (i < n_static) return scene_->primitives[i];
  if (i < n_static + n_planes) return scene_->planes[i - n_static];
  return dynamic_[i - n_static - n_planes];
}

Hit World::cast(const Ray& ray, bool see_glass, double t_max) const {
  Hit hit;
  hit.t = t_max;
  const auto& materials = scene_->materials;
  const auto visible = [&](const Primitive& p) {
    return see_glass || !materials[static_cast<std::size_t>(p.material)].glass;
  };
  scene_->bvh.cast(ray, hit, [&](int index) {
    return visible(scene_->primitives[static_cast<std::size_t>(index)]);
  });
  const int n_static = static_cast<int>(scene_->primitives.size());
  const int n_planes = static_cast<int>(scene_->planes.size());
  for (int i = 0; i < n_planes; ++i) {
    const Primitive& p = scene_->planes[static_cast<std::size_t>(i)];
    if (visible(p) && intersect(p, ray, hit)) hit.primitive = n_static + i;
  }
  for (int i = 0; i < static_cast<int>(dynamic_.size()); ++i) {
    const Primitive& p = dynamic_[static_cast<std::size_t>(i)];
    if (visible(p) && intersect(p, ray, hit)) hit.primitive = n_static + n_planes + i;
  }
  return hit;
}

}  // namespace lintel::sim
