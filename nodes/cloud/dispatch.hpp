// Private helpers for nodes that accept any cloud type (include from .cpp files only; this
// header pulls in PCL). visit_cloud calls a generic lambda with the concrete cloud held by a
// packet; cloud_packet wraps a cloud back into a packet tagged with its concrete type.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "graph/node.hpp"
#include "nodes/common/types.hpp"

namespace lintel::cloud {

// Calls visitor(const pcl::PointCloud<PointT>&) for CloudXYZ, CloudXYZI or CloudXYZRGB;
// throws graph::NodeError for any other packet.
template <class Visitor>
decltype(auto) visit_cloud(const graph::Packet& packet, Visitor&& visitor) {
  if (packet.data == nullptr) throw graph::NodeError("expected a point cloud, got nothing");
  if (packet.type == &graph::port_type<CloudXYZ>())
    return visitor(*std::static_pointer_cast<const CloudXYZ>(packet.data));
  if (packet.type == &graph::port_type<CloudXYZI>())
    return visitor(*std::static_pointer_cast<const CloudXYZI>(packet.data));
  if (packet.type == &graph::port_type<CloudXYZRGB>())
    return visitor(*std::static_pointer_cast<const CloudXYZRGB>(packet.data));
  if (packet.type == &graph::port_type<CloudXYZINormal>())
    throw graph::NodeError(
        "this node does not take clouds with normals (CloudXYZINormal): put it before "
        "cloud.normals, or feed it the cloud that cloud.normals was given");
  throw graph::NodeError("expected a point cloud (CloudXYZ, CloudXYZI or CloudXYZRGB), got " +
                         std::string(packet.type ? packet.type->name : "untyped data"));
}

// As visit_cloud, and also CloudXYZINormal (for nodes that read only coordinates, or that use
// the normals when they are there).
template <class Visitor>
decltype(auto) visit_cloud_or_normals(const graph::Packet& packet, Visitor&& visitor) {
  if (packet.data != nullptr && packet.type == &graph::port_type<CloudXYZINormal>())
    return visitor(*std::static_pointer_cast<const CloudXYZINormal>(packet.data));
  return visit_cloud(packet, std::forward<Visitor>(visitor));
}

template <class PointT>
graph::Packet cloud_packet(std::shared_ptr<pcl::PointCloud<PointT>> cloud) {
  return graph::Packet{std::shared_ptr<const void>(std::move(cloud)),
                       &graph::port_type<pcl::PointCloud<PointT>>()};
}

template <class PointT>
bool is_finite_point(const PointT& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

// The points at `indices` (in that order), unorganised, keeping the header.
template <class PointT>
std::shared_ptr<pcl::PointCloud<PointT>> subset(const pcl::PointCloud<PointT>& cloud,
                                                const std::vector<int>& indices) {
  auto out = std::make_shared<pcl::PointCloud<PointT>>();
  out->header = cloud.header;
  out->reserve(indices.size());
  for (int i : indices) out->push_back(cloud[static_cast<std::size_t>(i)]);
  out->is_dense = true;
  return out;
}

// Indices of the points with finite x, y, z.
template <class PointT>
std::vector<int> finite_indices(const pcl::PointCloud<PointT>& cloud) {
  std::vector<int> out;
  out.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (is_finite_point(cloud[i])) out.push_back(static_cast<int>(i));
  return out;
}

// Coordinates only, same size and organisation (NaN points stay NaN), so indices carry over.
// The heavy PCL algorithms run on this one point type, which keeps template instantiations
// (and compile time) to one per algorithm.
template <class PointT>
std::shared_ptr<CloudXYZ> xyz_copy(const pcl::PointCloud<PointT>& cloud) {
  auto out = std::make_shared<CloudXYZ>();
  out->header = cloud.header;
  out->resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i)
    (*out)[i] = pcl::PointXYZ(cloud[i].x, cloud[i].y, cloud[i].z);
  out->width = cloud.width;
  out->height = cloud.height;
  out->is_dense = cloud.is_dense;
  return out;
}

// An empty cloud of the same point type, keeping the header (frame id, stamp).
template <class PointT>
std::shared_ptr<pcl::PointCloud<PointT>> empty_like(const pcl::PointCloud<PointT>& cloud) {
  auto out = std::make_shared<pcl::PointCloud<PointT>>();
  out->header = cloud.header;
  out->is_dense = true;
  return out;
}

}  // namespace lintel::cloud
