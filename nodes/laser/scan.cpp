// Conversion of a cloud packet to the laser family's PCL-free Scan.
#include "nodes/laser/scan.hpp"

#include <cmath>

#include "nodes/cloud/dispatch.hpp"

namespace lintel::laser {

Scan scan_from_packet(const graph::Packet& packet, const Eigen::Vector3f& viewpoint) {
  Scan scan;
  scan.viewpoint = viewpoint;
  cloud::visit_cloud(packet, [&](const auto& cloud) {
    using PointT = typename std::decay_t<decltype(cloud)>::PointType;
    scan.points.reserve(cloud.size());
    constexpr bool kIntensity = std::is_same_v<PointT, pcl::PointXYZI>;
    if constexpr (kIntensity) scan.intensity.reserve(cloud.size());
    for (const PointT& p : cloud) {
      if (!cloud::is_finite_point(p)) continue;
      scan.points.emplace_back(p.x, p.y, p.z);
      if constexpr (kIntensity)
        scan.intensity.push_back(std::isfinite(p.intensity) ? p.intensity : 0.f);
    }
  });
  // A laser without an intensity channel writes zeros: treat a constant channel as missing.
  bool varies = false;
  for (std::size_t i = 1; i < scan.intensity.size() && !varies; ++i)
    varies = scan.intensity[i] != scan.intensity[0];
  if (!varies) scan.intensity.clear();
  return scan;
}

}  // namespace lintel::laser
