// Tilting 2D laser, Hokuyo UTM-30LX class: 270 deg field of view in 0.25 deg steps (1081 beams
// per line), 0.1-30 m, range noise sigma 1 cm (datasheet: +-3 cm below 10 m, so 1 sigma = 1 cm
// is a conservative reading), intensity = reflectivity * cos(incidence) scaled to 0-4000 as in
// the UTM-30's raw intensity output. A tilt unit pitches the scan plane from tilt_min to
// tilt_max (positive = down, rotation about the sensor y axis); one frame is one sweep, taken as
// instantaneous (the PR2 tilting laser of Rusu et al. 2009 sweeps over ~10 s).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "sim/rng.hpp"
#include "sim/sensors.hpp"

namespace lintel::sim {

std::vector<LaserPoint> render_laser(const World& world, const LaserSpec& spec,
                                     const Eigen::Isometry3d& T_scene_sensor, std::uint64_t seed,
                                     int frame, std::vector<int>* hits_per_object) {
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  const int beams = static_cast<int>(std::lround(spec.fov_deg / spec.step_deg)) + 1;
  const int lines = static_cast<int>(std::floor(
                        (spec.tilt_max_deg - spec.tilt_min_deg) / spec.tilt_step_deg + 1e-9)) +
                    1;
  std::vector<std::vector<LaserPoint>> per_line(static_cast<std::size_t>(lines));
  std::vector<std::vector<int>> objects_per_line(static_cast<std::size_t>(lines));
  const Eigen::Matrix3d R = T_scene_sensor.linear();
  const Eigen::Vector3d origin = T_scene_sensor.translation();

  tbb::parallel_for(tbb::blocked_range<int>(0, lines), [&](const tbb::blocked_range<int>& range) {
    for (int i = range.begin(); i < range.end(); ++i) {
      Rng rng(stream_seed(seed, static_cast<std::uint64_t>(frame), kLaserStream,
                          static_cast<std::uint64_t>(i)));
      const double tilt = (spec.tilt_min_deg + i * spec.tilt_step_deg) * kDeg;
      const double ct = std::cos(tilt), st = std::sin(tilt);
      auto& out = per_line[static_cast<std::size_t>(i)];
      out.reserve(static_cast<std::size_t>(beams));
      for (int j = 0; j < beams; ++j) {
        const double alpha = (-spec.fov_deg / 2 + j * spec.step_deg) * kDeg;
        // Ry(tilt) * (cos a, sin a, 0)
        const Eigen::Vector3d dir(ct * std::cos(alpha), std::sin(alpha), -st * std::cos(alpha));
        const Ray ray{origin, R * dir};
        const Hit hit = world.cast(ray, false, spec.max_range + 1.0);
        if (!hit.found()) continue;
        double range_m = hit.t;
        if (spec.noise) range_m += rng.normal(spec.range_sigma);
        if (range_m < spec.min_range || range_m > spec.max_range) continue;
        const double cos_incidence = std::fabs(hit.normal.dot(ray.dir));
        double intensity = spec.intensity_scale * world.material(hit).reflectivity * cos_incidence;
        if (spec.noise) intensity *= 1.0 + rng.normal(spec.intensity_noise);
        intensity = std::clamp(intensity, 0.0, spec.intensity_scale);
        const Eigen::Vector3d p = range_m * dir;
        out.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()),
                       static_cast<float>(p.z()), static_cast<float>(intensity)});
        objects_per_line[static_cast<std::size_t>(i)].push_back(
            world.primitive(hit.primitive).object);
      }
    }
  });
  std::vector<LaserPoint> points;
  for (const auto& line : per_line) points.insert(points.end(), line.begin(), line.end());
  if (hits_per_object != nullptr) {
    for (const auto& line : objects_per_line)
      for (const int object : line) {
        if (object < 0) continue;
        if (static_cast<std::size_t>(object) >= hits_per_object->size())
          hits_per_object->resize(static_cast<std::size_t>(object) + 1, 0);
        ++(*hits_per_object)[static_cast<std::size_t>(object)];
      }
  }
  return points;
}

}  // namespace lintel::sim
