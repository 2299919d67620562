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
  throw graph::NodeError("expected a point cloud (CloudXYZ, CloudXYZI or CloudXYZRGB), got " +
                         std::string(packet.type ? packet.type->name : "untyped data"));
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

// An empty cloud of the same point type, keeping the header (frame id, stamp).
template <class PointT>
std::shared_ptr<pcl::PointCloud<PointT>> empty_like(const pcl::PointCloud<PointT>& cloud) {
  auto out = std::make_shared<pcl::PointCloud<PointT>>();
  out->header = cloud.header;
  out->is_dense = true;
  return out;
}

}  // namespace lintel::cloud
