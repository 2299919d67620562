// Point extraction for the doorway detector (see cloud_points.hpp). One pass over the cloud;
// the subsample for the RANSAC wall fit is taken on the organised grid when there is one, so
// it stays spread over the image (the paper down-samples with an octree, section III).
#include "nodes/doorway/cloud_points.hpp"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>

namespace lintel::doorway {
namespace {

template <class PointT>
DetectionPoints collect(const pcl::PointCloud<PointT>& cloud, double min_height_m, int stride) {
  DetectionPoints out;
  out.points.reserve(cloud.size());
  const auto s = static_cast<std::size_t>(std::max(1, stride));
  const bool organised = cloud.height > 1 && cloud.width > 0;
  const std::size_t width = organised ? cloud.width : 1;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const PointT& p = cloud[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    if (p.z < min_height_m) continue;
    const bool sampled =
        organised ? ((i / width) % s == 0 && (i % width) % s == 0) : i % (s * s) == 0;
    if (sampled) out.fit_points.push_back(static_cast<int>(out.points.size()));
    out.points.emplace_back(p.x, p.y, p.z);
  }
  return out;
}

}  // namespace

DetectionPoints collect_points(const CloudXYZ& cloud, double min_height_m, int stride) {
  return collect(cloud, min_height_m, stride);
}
DetectionPoints collect_points(const CloudXYZI& cloud, double min_height_m, int stride) {
  return collect(cloud, min_height_m, stride);
}
DetectionPoints collect_points(const CloudXYZRGB& cloud, double min_height_m, int stride) {
  return collect(cloud, min_height_m, stride);
}

}  // namespace lintel::doorway
