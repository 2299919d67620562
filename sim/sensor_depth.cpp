// Depth cameras: Kinect v1 class (structured light), time of flight (L515 class) and phone
// LiDAR (iPhone / iPad Pro class; sources in sensors.hpp).
// Noise model: Nguyen, Izadi & Lovell 2012 (axial eq. 1 with the theta > 60 deg term, lateral
// 0.8 px); disparity quantisation to 1/8 px with b = 7.5 cm (Khoshelham & Elberink 2012).
// Nguyen et al. measured sigma(z) on real Kinect output, i.e. including quantisation, so the
// Gaussian drawn before quantising is reduced by the quantisation variance step^2/12 (Sheppard's
// correction) and the total spread matches the published formula.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "nodes/common/types.hpp"
#include "sim/rng.hpp"
#include "sim/sensors.hpp"

namespace lintel::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Axial sigma of a Kinect v1 at depth z (m) and incidence cos(theta), Nguyen 2012 eq. 1.
double kinect_axial_sigma(const DepthSpec& spec, double z, double cos_theta) {
  double sigma = spec.axial_a + spec.axial_b * (z - spec.axial_z0) * (z - spec.axial_z0);
  if (cos_theta < 0.5) {  // theta > 60 deg: the angle term (acos only where it is needed)
    const double theta = std::acos(cos_theta);
    const double rest = kPi / 2 - theta;
    sigma += 0.0001 / std::sqrt(z) * theta * theta / std::max(rest * rest, 1e-6);
  }
  return sigma;
}

double lidar_sigma(const DepthSpec& spec, double z) {
  return spec.lidar_a + spec.lidar_b * z;
}

// The phone LiDAR's correlated error and smeared edges, applied to the exact-plus-independent-
// noise image: a unit-variance field on a lidar_grid x lidar_grid lattice, bilinear between
// the dots, scaled by sqrt(correlated) sigma(z); then every pixel whose 3x3 neighbourhood
// spans more than edge_step takes that neighbourhood's mean with probability edge_mix.
void lidar_artefacts(const DepthSpec& spec, DepthImage& image, std::uint64_t seed, int frame) {
  const int w = image.width, h = image.height, g = spec.lidar_grid;
  Rng rng(stream_seed(seed, static_cast<std::uint64_t>(frame), kDepthStream,
                      static_cast<std::uint64_t>(h) + 1));
  std::vector<double> dots(static_cast<std::size_t>((g + 1) * (g + 1)));
  for (double& d : dots) d = rng.normal(1.0);
  const double shared = std::sqrt(spec.lidar_correlated);
  auto at = [&](int u, int v) -> float& {
    return image
        .z[static_cast<std::size_t>(v) * static_cast<std::size_t>(w) + static_cast<std::size_t>(u)];
  };
  for (int v = 0; v < h; ++v) {
    const double gy = (v + 0.5) / h * g;
    const int y0 = std::min(static_cast<int>(gy), g - 1);
    const double fy = gy - y0;
    for (int u = 0; u < w; ++u) {
      float& z = at(u, v);
      if (z <= 0) continue;
      const double gx = (u + 0.5) / w * g;
      const int x0 = std::min(static_cast<int>(gx), g - 1);
      const double fx = gx - x0;
      auto dot = [&](int x, int y) { return dots[static_cast<std::size_t>(y * (g + 1) + x)]; };
      const double field = (1 - fy) * ((1 - fx) * dot(x0, y0) + fx * dot(x0 + 1, y0)) +
                           fy * ((1 - fx) * dot(x0, y0 + 1) + fx * dot(x0 + 1, y0 + 1));
      z = static_cast<float>(std::max(0.001, z + shared * lidar_sigma(spec, z) * field));
    }
  }
  const DepthImage before = image;
  for (int v = 1; v + 1 < h; ++v) {
    for (int u = 1; u + 1 < w; ++u) {
      if (before.z[static_cast<std::size_t>(v * w + u)] <= 0) continue;
      float lo = 1e9f, hi = 0;
      double sum = 0;
      int n = 0;
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) {
          const float z = before.z[static_cast<std::size_t>((v + dv) * w + u + du)];
          if (z <= 0) continue;
          lo = std::min(lo, z);
          hi = std::max(hi, z);
          sum += z;
          ++n;
        }
      if (hi - lo > spec.edge_step && rng.uniform() < spec.edge_mix)
        at(u, v) = static_cast<float>(sum / n);
    }
  }
}

}  // namespace

Eigen::Isometry3d Mount::T_base_sensor() const {
  return pose_from_xyz_rpy_deg({xyz[0], xyz[1], xyz[2], rpy_deg[0], rpy_deg[1], rpy_deg[2]});
}

DepthImage render_depth(const World& world, const DepthSpec& spec,
                        const Eigen::Isometry3d& T_scene_sensor, std::uint64_t seed, int frame) {
  const Pinhole& k = spec.camera;
  DepthImage image;
  image.width = k.width;
  image.height = k.height;
  image.z.assign(static_cast<std::size_t>(k.width) * static_cast<std::size_t>(k.height), 0.0f);
  const Eigen::Matrix3d R = T_scene_sensor.linear();
  const Eigen::Vector3d origin = T_scene_sensor.translation();
  const bool kinect = spec.model == "kinect";
  const bool lidar = spec.model == "lidar";
  const double cos_grazing = std::cos(spec.grazing_deg * kPi / 180.0);
  const double bf = spec.baseline * k.fx;  // disparity (px) = bf / z

  tbb::parallel_for(tbb::blocked_range<int>(0, k.height), [&](const tbb::blocked_range<int>& rows) {
    for (int v = rows.begin(); v < rows.end(); ++v) {
      Rng rng(stream_seed(seed, static_cast<std::uint64_t>(frame), kDepthStream,
                          static_cast<std::uint64_t>(v)));
      for (int u = 0; u < k.width; ++u) {
        double pu = u, pv = v;
        if (spec.noise) {  // lateral noise: the ray leaves from a jittered pixel position
          pu += rng.normal(spec.lateral_px);
          pv += rng.normal(spec.lateral_px);
        }
        const Eigen::Vector3d d_optical =
            Eigen::Vector3d((pu - k.cx) / k.fx, (pv - k.cy) / k.fy, 1.0).normalized();
        const Ray ray{origin, R * d_optical};
        const Hit hit = world.cast(ray, false, spec.max_range / d_optical.z() + 1.0);
        if (!hit.found()) continue;
        const double cos_incidence = std::fabs(hit.normal.dot(ray.dir));
        if (cos_incidence < cos_grazing) continue;  // grazing incidence: the pattern is lost
        if (spec.noise && world.material(hit).specular && rng.uniform() < spec.specular_dropout)
          continue;
        double z = hit.t * d_optical.z();
        if (spec.noise && kinect) {
          const double sigma = kinect_axial_sigma(spec, z, std::min(1.0, cos_incidence));
          const double step_z = z * z / bf * spec.disparity_step_px;
          const double sigma_pre =
              std::sqrt(std::max(sigma * sigma - step_z * step_z / 12.0, 0.25 * sigma * sigma));
          z += rng.normal(sigma_pre);
          if (z <= 0) continue;
          const double disparity =
              std::round(bf / z / spec.disparity_step_px) * spec.disparity_step_px;
          if (disparity <= 0) continue;
          z = bf / disparity;
        } else if (spec.noise && lidar) {
          z += rng.normal(std::sqrt(1.0 - spec.lidar_correlated) * lidar_sigma(spec, z));
        } else if (spec.noise) {
          z += rng.normal(spec.tof_sigma);
        }
        if (z < spec.min_range || z > spec.max_range) continue;
        image.z[static_cast<std::size_t>(v) * static_cast<std::size_t>(k.width) +
                static_cast<std::size_t>(u)] = static_cast<float>(z);
      }
    }
  });
  if (lidar && spec.noise) lidar_artefacts(spec, image, seed, frame);
  return image;
}

}  // namespace lintel::sim
