// Loading PCD files into the cloud type a pipeline asked for (shared by io.pcd_source and
// io.dataset_source). No PCL here: the loaded cloud travels as a graph::Packet.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

#include "graph/node.hpp"

namespace pcl {
struct PCLPointCloud2;
}

namespace lintel::io {

enum class PointType { XYZ, XYZI, XYZRGB };

inline const std::vector<std::string> kPointTypeChoices = {"xyz", "xyzi", "xyzrgb"};

PointType parse_point_type(const std::string& name);
// The port type of a cloud of `type` (CloudXYZ, CloudXYZI or CloudXYZRGB).
const graph::PortType& cloud_port_type(PointType type);
// For SpecBuilder::output(port, type_from_params): reads the `point_type` parameter.
const graph::PortType* cloud_type_from_point_type_param(const graph::Params& params);

// Reads `file` (via pcl::PCLPointCloud2, so the fields can be checked first) and converts
// it to `type`. Organised clouds keep width x height and their NaN points. Throws
// graph::NodeError naming the file for an unreadable or corrupt file, or when the file
// lacks a field the type needs (listing the fields it has).
// With `viewpoint` given, the file's VIEWPOINT (PCL's sensor origin and orientation in the
// frame the points are stored in) is returned there as T_file_sensor, and the points are moved
// into that sensor frame, so that T_file_sensor * point gives the stored point back. A file
// without a VIEWPOINT line (or with the identity) is returned as stored.
graph::Packet load_pcd(const std::filesystem::path& file, PointType type,
                       Eigen::Isometry3d* viewpoint = nullptr);

// Where a cloud came from, for errors: "<name>: <kind> has no 'x' field", "... the <holder>
// has: ...", e.g. {"/data/scan.pcd", "PCD file", "file"} or {"/points", "PointCloud2", "message"}.
struct CloudOrigin {
  std::string name, kind, holder;
};

// The conversion load_pcd uses, for clouds that arrive in PCL's blob form from elsewhere (ROS
// PointCloud2): checks the fields `type` needs, narrows double fields to float, converts, and
// moves the points by T_sensor_file. Throws graph::NodeError naming `origin`.
graph::Packet cloud_from_blob(
    pcl::PCLPointCloud2 blob, PointType type, const CloudOrigin& origin,
    const Eigen::Isometry3d& T_sensor_file = Eigen::Isometry3d::Identity());

}  // namespace lintel::io
