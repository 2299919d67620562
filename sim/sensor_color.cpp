// RGB cameras: pinhole + OpenCV radial-tangential distortion, Lambertian shading from the
// scene's directional light plus ambient, a Blinn-Phong highlight on specular materials,
// procedural textures (wood grain on doors, value noise on walls and floors), see-through
// glass with a tint, Gaussian pixel noise and optional motion blur (mean of renders at poses
// spread over the exposure). No shadows, no inter-reflection, no vignetting (docs/sim.md).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "sim/rng.hpp"
#include "sim/sensors.hpp"

namespace lintel::sim {
namespace {

using Eigen::Vector3d;

double lattice(long x, long y, long z) {
  const std::uint64_t h = splitmix64(static_cast<std::uint64_t>(x) * 73856093ULL ^
                                     static_cast<std::uint64_t>(y) * 19349663ULL ^
                                     static_cast<std::uint64_t>(z) * 83492791ULL);
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

// Smooth 3D value noise in [0, 1).
double value_noise(const Vector3d& p) {
  const double fx = std::floor(p.x()), fy = std::floor(p.y()), fz = std::floor(p.z());
  const long ix = static_cast<long>(fx), iy = static_cast<long>(fy), iz = static_cast<long>(fz);
  const auto smooth = [](double t) { return t * t * (3 - 2 * t); };
  const double tx = smooth(p.x() - fx), ty = smooth(p.y() - fy), tz = smooth(p.z() - fz);
  double result = 0;
  for (int c = 0; c < 8; ++c) {
    const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
    const double w = (dx ? tx : 1 - tx) * (dy ? ty : 1 - ty) * (dz ? tz : 1 - tz);
    result += w * lattice(ix + dx, iy + dy, iz + dz);
  }
  return result;
}

Vector3d albedo(const Material& m, const Vector3d& local) {
  switch (m.texture) {
    case Texture::Wood: {
      // Grain runs along the leaf's height (local z); rings wobble with low-frequency noise.
      const double wobble = value_noise(Vector3d(local.x() * 6, local.y() * 6, local.z() * 0.7));
      const double rings = 0.5 + 0.5 * std::sin(2 * 3.14159265 * (22 * local.x() + 3 * wobble));
      const double fine = value_noise(local * 60);
      return m.color * (0.78 + 0.16 * rings + 0.08 * fine);
    }
    case Texture::Noise:
      return m.color * (0.93 + 0.10 * value_noise(local * 9) + 0.04 * value_noise(local * 70));
    case Texture::None:
      break;
  }
  return m.color;
}

const Vector3d kBackground(0.78, 0.80, 0.84);  // no ceiling is modelled: a neutral grey
// Printed tags: matte laser-printer toner on white paper (linear reflectance).
const Vector3d kPaper(0.85, 0.85, 0.83);
const Vector3d kInk(0.03, 0.03, 0.03);

// The printed colour at a hit, when the hit lies on a tag patch.
std::optional<Vector3d> printed(const World& world, const Ray& ray, const Hit& hit) {
  const Scene& scene = world.scene();
  const auto index = static_cast<std::size_t>(hit.primitive);
  if (index >= scene.primitive_decals.size() || scene.primitive_decals[index].empty())
    return std::nullopt;
  const Vector3d p = ray.origin + hit.t * ray.dir;
  for (const int d : scene.primitive_decals[index]) {
    const TagDecal& decal = scene.decals[static_cast<std::size_t>(d)];
    if (hit.normal.dot(decal.out) < 0.999) continue;
    if (const std::optional<bool> white = decal.white_at(p)) return *white ? kPaper : kInk;
  }
  return std::nullopt;
}

Vector3d shade(const World& world, const Ray& ray) {
  const Hit hit = world.cast(ray, true);
  if (!hit.found()) return kBackground;
  const Material& m = world.material(hit);
  const LightDesc& light = world.scene().light;
  const Vector3d to_light = -light.direction.normalized();
  Vector3d n = hit.normal;
  if (n.dot(ray.dir) > 0) n = -n;
  if (const std::optional<Vector3d> print = printed(world, ray, hit))  // matte: no highlight
    return *print * (light.ambient + light.diffuse * std::max(0.0, n.dot(to_light)));
  const Vector3d half = (to_light - ray.dir).normalized();
  const double highlight = m.specular ? 0.6 * std::pow(std::max(0.0, n.dot(half)), 60.0) : 0.0;
  if (m.glass) {
    const Hit behind = world.cast(ray, false);
    Vector3d beyond = kBackground;
    if (behind.found()) {
      const Material& b = world.material(behind);
      Vector3d nb = behind.normal;
      if (nb.dot(ray.dir) > 0) nb = -nb;
      const std::optional<Vector3d> print = printed(world, ray, behind);
      beyond = (print ? *print : albedo(b, behind.local)) *
               (light.ambient + light.diffuse * std::max(0.0, nb.dot(to_light)));
    }
    return 0.82 * beyond + 0.18 * m.color + Vector3d::Constant(highlight);
  }
  const double diffuse = std::max(0.0, n.dot(to_light));
  return albedo(m, hit.local) * (light.ambient + light.diffuse * diffuse) +
         Vector3d::Constant(highlight);
}

}  // namespace

std::vector<Vector3d> pixel_rays(const Pinhole& k) {
  std::vector<Vector3d> rays(static_cast<std::size_t>(k.width) *
                             static_cast<std::size_t>(k.height));
  const auto coef = [&](std::size_t i) { return i < k.distortion.size() ? k.distortion[i] : 0.0; };
  const double k1 = coef(0), k2 = coef(1), p1 = coef(2), p2 = coef(3), k3 = coef(4);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const double xd = (u - k.cx) / k.fx, yd = (v - k.cy) / k.fy;
      double x = xd, y = yd;
      for (int iteration = 0; iteration < (k.distortion.empty() ? 0 : 20); ++iteration) {
        const double r2 = x * x + y * y;
        const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
        const double dx = 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
        const double dy = p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
        x = (xd - dx) / radial;
        y = (yd - dy) / radial;
      }
      rays[static_cast<std::size_t>(v) * static_cast<std::size_t>(k.width) +
           static_cast<std::size_t>(u)] = Vector3d(x, y, 1).normalized();
    }
  }
  return rays;
}

bool project(const Pinhole& k, const Vector3d& p, Eigen::Vector2d& pixel) {
  if (p.z() <= 1e-9) return false;
  const double x = p.x() / p.z(), y = p.y() / p.z();
  const auto coef = [&](std::size_t i) { return i < k.distortion.size() ? k.distortion[i] : 0.0; };
  const double k1 = coef(0), k2 = coef(1), p1 = coef(2), p2 = coef(3), k3 = coef(4);
  const double r2 = x * x + y * y;
  const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const double xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
  const double yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
  pixel = Eigen::Vector2d(k.fx * xd + k.cx, k.fy * yd + k.cy);
  return true;
}

ColorImage render_color(const World& world, const CameraSpec& spec,
                        const std::vector<Eigen::Isometry3d>& poses, std::uint64_t seed, int frame,
                        std::uint64_t stream) {
  const Pinhole& k = spec.camera;
  const std::vector<Vector3d> rays = pixel_rays(k);
  ColorImage image;
  image.width = k.width;
  image.height = k.height;
  image.rgb.assign(rays.size() * 3, 0);
  tbb::parallel_for(tbb::blocked_range<int>(0, k.height), [&](const tbb::blocked_range<int>& rows) {
    for (int v = rows.begin(); v < rows.end(); ++v) {
      Rng rng(stream_seed(seed, static_cast<std::uint64_t>(frame), stream,
                          static_cast<std::uint64_t>(v)));
      for (int u = 0; u < k.width; ++u) {
        const std::size_t index = static_cast<std::size_t>(v) * static_cast<std::size_t>(k.width) +
                                  static_cast<std::size_t>(u);
        Vector3d sum = Vector3d::Zero();
        for (const Eigen::Isometry3d& T : poses)
          sum += shade(world, Ray{T.translation(), T.linear() * rays[index]});
        const Vector3d linear = sum / static_cast<double>(poses.size());
        for (int c = 0; c < 3; ++c) {
          double value = std::pow(std::clamp(linear[c], 0.0, 1.0), 1.0 / 2.2);  // sRGB-ish gamma
          if (spec.noise) value += rng.normal(spec.noise_sigma);
          image.rgb[index * 3 + static_cast<std::size_t>(c)] =
              static_cast<std::uint8_t>(std::lround(std::clamp(value, 0.0, 1.0) * 255.0));
        }
      }
    }
  });
  return image;
}

std::vector<int> render_object_ids(const World& world, const Pinhole& camera,
                                   const Eigen::Isometry3d& T_scene_camera) {
  const std::vector<Vector3d> rays = pixel_rays(camera);
  std::vector<int> ids(rays.size(), -1);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size()),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i < range.end(); ++i) {
                        const Hit hit = world.cast(
                            Ray{T_scene_camera.translation(), T_scene_camera.linear() * rays[i]},
                            true);
                        if (hit.found()) ids[i] = world.primitive(hit.primitive).object;
                      }
                    });
  return ids;
}

}  // namespace lintel::sim
