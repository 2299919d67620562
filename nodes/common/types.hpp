// Data types that travel between lintel nodes, and their port-type tags.
//
// Clouds are PCL clouds (forward-declared here so headers stay light; include
// <pcl/point_cloud.h> and <pcl/point_types.h> in .cpp files that touch points).
// Poses are Eigen isometries named T_<to>_<from>.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "graph/types.hpp"

namespace pcl {
struct PointXYZ;
struct PointXYZI;
struct PointXYZRGB;
struct PointXYZINormal;
template <typename PointT>
class PointCloud;
}  // namespace pcl

namespace lintel {

using CloudXYZ = pcl::PointCloud<pcl::PointXYZ>;
using CloudXYZI = pcl::PointCloud<pcl::PointXYZI>;
using CloudXYZRGB = pcl::PointCloud<pcl::PointXYZRGB>;
// Points with unit normals and curvature (cloud.normals): intensity is copied from XYZI inputs
// and 0 otherwise; points without an estimable normal carry NaN normal_x/y/z and curvature.
// It joins the "Cloud" family so the generic cloud nodes (fit_plane, clusters, hull, ...) chain
// after cloud.normals without a conversion node. Nodes that dispatch with visit_cloud (crop_box,
// voxel_downsample, transform, the JSONL sink) reject it at run time with a message, because
// transform would have to rotate the normals too; nodes that handle it use
// visit_cloud_or_normals (nodes/cloud/dispatch.hpp).
using CloudXYZINormal = pcl::PointCloud<pcl::PointXYZINormal>;

// Family tag "Cloud": a port declared with it accepts CloudXYZ, CloudXYZI, CloudXYZRGB or
// CloudXYZINormal.
struct AnyCloud {};

// A rigid transform, e.g. T_base_sensor maps sensor-frame points into the base frame.
struct Pose {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
};

// [x, y, z, roll_deg, pitch_deg, yaw_deg] (extrinsic X-Y-Z, i.e. R = Rz(yaw) Ry(pitch) Rx(roll)).
Eigen::Isometry3d pose_from_xyz_rpy_deg(const std::vector<double>& xyz_rpy_deg);

}  // namespace lintel

LINTEL_DECLARE_PORT_TYPE(lintel::AnyCloud);
LINTEL_DECLARE_PORT_TYPE(lintel::CloudXYZ);
LINTEL_DECLARE_PORT_TYPE(lintel::CloudXYZI);
LINTEL_DECLARE_PORT_TYPE(lintel::CloudXYZRGB);
LINTEL_DECLARE_PORT_TYPE(lintel::CloudXYZINormal);
LINTEL_DECLARE_PORT_TYPE(lintel::Pose);
