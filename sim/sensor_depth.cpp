// Depth cameras: Kinect v1 class (structured light) and time of flight (L515 class).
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
        } else if (spec.noise) {
          z += rng.normal(spec.tof_sigma);
        }
        if (z < spec.min_range || z > spec.max_range) continue;
        image.z[static_cast<std::size_t>(v) * static_cast<std::size_t>(k.width) +
                static_cast<std::size_t>(u)] = static_cast<float>(z);
      }
    }
  });
  return image;
}

}  // namespace lintel::sim
