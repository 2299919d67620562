// Straightforward PCL implementation of the wheelchair paper's Algorithm 1 (see
// pcl_baseline.hpp). Each step is the PCL class a reader of the paper would reach for.
#include "nodes/doorway/pcl_baseline.hpp"

#include <pcl/features/normal_3d.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/passthrough.h>
#include <pcl/filters/project_inliers.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/octree/octree_search.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace lintel::doorway {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

// Algorithm 1 lines 9-33 with an octree radius search at every step.
std::vector<StripeGap> march_with_octree(const Cloud::Ptr& stripe, const WallPlane& wall,
                                         double u_begin, double u_end, const DoorwayParams& params,
                                         const BaselineOptions& options) {
  std::vector<StripeGap> gaps;
  if (stripe->empty()) return gaps;
  pcl::octree::OctreePointCloudSearch<pcl::PointXYZ> octree(options.octree_resolution_m);
  octree.setInputCloud(stripe);
  octree.addPointsFromInputCloud();
  pcl::Indices found;
  std::vector<float> sq_distances;
  const int needed = std::max(1, params.min_stripe_points);
  int previous_count = needed;
  double previous_max_u = -std::numeric_limits<double>::infinity();
  bool open = false, bounded = false;
  StripeGap gap;
  const auto steps = static_cast<long>(std::floor((u_end - u_begin) / options.march_step_m));
  for (long k = 0; k <= steps; ++k) {
    const double p = u_begin + static_cast<double>(k) * options.march_step_m;
    const Eigen::Vector3d centre = wall.floor_point(p);
    const pcl::PointXYZ query(static_cast<float>(centre.x()), static_cast<float>(centre.y()),
                              static_cast<float>(params.stripe_height_m));
    const int count = octree.radiusSearch(query, params.delta_m, found, sq_distances);
    double min_u = std::numeric_limits<double>::infinity();
    double max_u = -std::numeric_limits<double>::infinity();
    for (const auto i : found) {
      const double u = wall.along((*stripe)[static_cast<std::size_t>(i)].getVector3fMap());
      min_u = std::min(min_u, u);
      max_u = std::max(max_u, u);
    }
    if (count < needed && previous_count >= needed) {
      open = true;
      bounded = k > 0;
      gap.empty_begin = p;
      gap.left_u = previous_max_u;
    } else if (count >= needed && previous_count < needed && open) {
      gap.empty_end = p;
      gap.right_u = min_u;
      if (bounded) gaps.push_back(gap);
      open = false;
    }
    previous_count = count;
    previous_max_u = max_u;
  }
  return gaps;
}

}  // namespace

Doorways detect_doorways_pcl_baseline(const CloudXYZ& input, const Eigen::Vector2d& viewpoint,
                                      const DoorwayParams& params, const BaselineOptions& options) {
  Doorways doorways;
  const Cloud::ConstPtr alias(&input, [](const Cloud*) {});
  // Everything above the floor (PassThrough also drops NaN points).
  auto above_floor = std::make_shared<Cloud>();
  pcl::PassThrough<pcl::PointXYZ> floor_cut;
  floor_cut.setInputCloud(alias);
  floor_cut.setFilterFieldName("z");
  floor_cut.setFilterLimits(static_cast<float>(params.min_height_m),
                            std::numeric_limits<float>::max());
  floor_cut.filter(*above_floor);
  if (above_floor->empty()) return doorways;
  std::vector<Eigen::Vector3f> points;
  points.reserve(above_floor->size());
  for (const auto& p : *above_floor) points.emplace_back(p.x, p.y, p.z);

  // P: down-sampled, vertical-surface points only.
  auto sampled = std::make_shared<Cloud>();
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(above_floor);
  const auto leaf = static_cast<float>(options.voxel_leaf_m);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.filter(*sampled);
  pcl::PointCloud<pcl::Normal> normals;
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> estimation;
  estimation.setInputCloud(sampled);
  estimation.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  estimation.setRadiusSearch(options.normal_radius_m);
  estimation.compute(normals);
  auto remaining = std::make_shared<pcl::Indices>();
  for (std::size_t i = 0; i < sampled->size(); ++i) {
    const float nz = normals[i].normal_z;
    if (std::isfinite(nz) && std::abs(nz) <= options.max_normal_z)
      remaining->push_back(static_cast<pcl::index_t>(i));
  }
  const double stop_below = params.alpha * static_cast<double>(remaining->size());

  pcl::SACSegmentation<pcl::PointXYZ> segmentation;
  segmentation.setOptimizeCoefficients(true);
  segmentation.setModelType(pcl::SACMODEL_PARALLEL_PLANE);
  segmentation.setMethodType(pcl::SAC_RANSAC);
  segmentation.setAxis(Eigen::Vector3f::UnitZ());
  segmentation.setEpsAngle(10.0 * M_PI / 180.0);
  segmentation.setDistanceThreshold(params.wall_distance_m);
  segmentation.setMaxIterations(params.ransac_iterations * 5);
  segmentation.setInputCloud(sampled);
  for (int wall_index = 0; wall_index < params.max_walls; ++wall_index) {
    if (static_cast<double>(remaining->size()) <= stop_below ||
        static_cast<int>(remaining->size()) < params.min_wall_points)
      break;
    pcl::PointIndices inliers;
    pcl::ModelCoefficients coefficients;
    segmentation.setIndices(remaining);
    segmentation.segment(inliers, coefficients);
    if (static_cast<int>(inliers.indices.size()) < params.min_wall_points) break;
    const auto& c = coefficients.values;
    const double horizontal = std::hypot(c[0], c[1]);
    WallPlane wall;
    wall.normal = Eigen::Vector2d(c[0], c[1]) / horizontal;
    wall.offset = c[3] / horizontal;
    face_towards(wall, viewpoint);

    // P_wall: full-resolution points near the plane, projected onto it; then the stripe.
    pcl::PointIndices::Ptr near_wall(new pcl::PointIndices);
    for (std::size_t i = 0; i < points.size(); ++i)
      if (std::abs(wall.distance(points[i])) <= params.wall_distance_m)
        near_wall->indices.push_back(static_cast<pcl::index_t>(i));
    auto wall_points = std::make_shared<Cloud>();
    pcl::ExtractIndices<pcl::PointXYZ> extract;
    extract.setInputCloud(above_floor);
    extract.setIndices(near_wall);
    extract.filter(*wall_points);
    if (!wall_points->empty()) {
      auto plane = std::make_shared<pcl::ModelCoefficients>();
      plane->values = {static_cast<float>(wall.normal.x()), static_cast<float>(wall.normal.y()),
                       0.0f, static_cast<float>(wall.offset)};
      auto projected = std::make_shared<Cloud>();
      pcl::ProjectInliers<pcl::PointXYZ> project;
      project.setModelType(pcl::SACMODEL_PLANE);
      project.setInputCloud(wall_points);
      project.setModelCoefficients(plane);
      project.filter(*projected);
      double u_min = std::numeric_limits<double>::infinity(), u_max = -u_min;
      for (const auto& p : *projected) {
        u_min = std::min(u_min, wall.along(p.getVector3fMap()));
        u_max = std::max(u_max, wall.along(p.getVector3fMap()));
      }
      auto stripe = std::make_shared<Cloud>();
      pcl::PassThrough<pcl::PointXYZ> stripe_cut;
      stripe_cut.setInputCloud(projected);
      stripe_cut.setFilterFieldName("z");
      stripe_cut.setFilterLimits(static_cast<float>(params.stripe_height_m - params.delta_m),
                                 static_cast<float>(params.stripe_height_m + params.delta_m));
      stripe_cut.filter(*stripe);
      for (const StripeGap& gap : march_with_octree(stripe, wall, u_min, u_max, params, options)) {
        if (gap.width() < params.min_width_m || gap.width() > params.max_width_m) continue;
        const OpeningCounts counts =
            count_opening(points, wall, gap.left_u, gap.right_u, viewpoint, params);
        if (counts.accepted(params.max_opening_points))
          doorways.push_back(make_doorway(wall, gap, counts));
      }
    }
    // The same removal as the fast path (opening.cpp): the fit points near the wall.
    auto rest = std::make_shared<pcl::Indices>();
    const double removal = std::max(params.removal_distance_m, params.wall_distance_m);
    for (const auto i : *remaining)
      if (std::abs(wall.distance((*sampled)[static_cast<std::size_t>(i)].getVector3fMap())) >
          removal)
        rest->push_back(i);
    remaining = rest;
  }
  suppress_duplicates(doorways, 0.3);
  return doorways;
}

}  // namespace lintel::doorway
