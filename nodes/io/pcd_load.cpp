#include "nodes/io/pcd_load.hpp"

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

#include "nodes/common/types.hpp"

namespace lintel::io {
namespace {

bool has_field(const pcl::PCLPointCloud2& blob, const std::string& name) {
  return std::any_of(blob.fields.begin(), blob.fields.end(),
                     [&](const pcl::PCLPointField& field) { return field.name == name; });
}

std::string field_names(const pcl::PCLPointCloud2& blob) {
  std::string names;
  for (const auto& field : blob.fields) names += (names.empty() ? "" : " ") + field.name;
  return names.empty() ? "none" : names;
}

// PCL 1.13's PCDReader crashes (segfault) on files whose header is not a PCD header, e.g.
// a text file renamed to .pcd, so the header is checked here first: every line up to DATA
// must be a comment or a known keyword, and the keywords PCL needs must all be there.
void check_pcd_header(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw graph::NodeError(file.string() + ": cannot open PCD file");
  static const std::set<std::string> kKeywords = {"VERSION", "FIELDS", "SIZE",   "TYPE",
                                                  "COUNT",   "WIDTH",  "HEIGHT", "VIEWPOINT",
                                                  "POINTS",  "DATA"};
  std::set<std::string> seen;
  std::string line;
  int line_number = 0;
  // A real header is a few hundred bytes; the limit stops a binary file from being read whole.
  constexpr int kMaxHeaderLines = 64;
  while (line_number < kMaxHeaderLines && std::getline(in, line)) {
    ++line_number;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (kKeywords.count(keyword) == 0)
      throw graph::NodeError(file.string() + ":" + std::to_string(line_number) +
                             ": not a PCD file (unexpected header line '" + line.substr(0, 40) +
                             "')");
    seen.insert(keyword);
    if (keyword == "DATA") {
      std::string encoding;
      words >> encoding;
      if (encoding != "ascii" && encoding != "binary" && encoding != "binary_compressed")
        throw graph::NodeError(file.string() + ":" + std::to_string(line_number) +
                               ": unknown PCD DATA encoding '" + encoding + "'");
      for (const char* required : {"FIELDS", "SIZE", "TYPE", "WIDTH", "POINTS"}) {
        if (seen.count(required) == 0)
          throw graph::NodeError(file.string() + ": PCD header has no " + required + " line");
      }
      return;
    }
  }
  throw graph::NodeError(file.string() + ": not a PCD file (no DATA line in the header)");
}

template <class PointT>
graph::Packet convert(const pcl::PCLPointCloud2& blob) {
  auto cloud = std::make_shared<pcl::PointCloud<PointT>>();
  // PCL 1.13's fromPCLPointCloud2 takes &points[0] even of an empty cloud (undefined
  // behaviour, found by fuzz/fuzz_pcd): an empty file gives an empty cloud without it.
  if (blob.width == 0 || blob.height == 0) {
    cloud->width = 0;
    cloud->height = 1;
    cloud->is_dense = true;
  } else {
    pcl::fromPCLPointCloud2(blob, *cloud);
  }
  return graph::Packet{std::shared_ptr<const void>(std::move(cloud)),
                       &graph::port_type<pcl::PointCloud<PointT>>()};
}

}  // namespace

PointType parse_point_type(const std::string& name) {
  if (name == "xyz") return PointType::XYZ;
  if (name == "xyzi") return PointType::XYZI;
  if (name == "xyzrgb") return PointType::XYZRGB;
  throw graph::NodeError("point_type must be xyz, xyzi or xyzrgb, got '" + name + "'");
}

const graph::PortType& cloud_port_type(PointType type) {
  switch (type) {
    case PointType::XYZ:
      return graph::port_type<CloudXYZ>();
    case PointType::XYZI:
      return graph::port_type<CloudXYZI>();
    case PointType::XYZRGB:
      return graph::port_type<CloudXYZRGB>();
  }
  return graph::port_type<CloudXYZ>();
}

const graph::PortType* cloud_type_from_point_type_param(const graph::Params& params) {
  return &cloud_port_type(parse_point_type(params.get_string("point_type")));
}

graph::Packet load_pcd(const std::filesystem::path& file, PointType type) {
  check_pcd_header(file);
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int pcd_version = 0;
  // PCDReader checks the header against the file size, so a truncated file fails here
  // rather than yielding garbage points.
  if (reader.read(file.string(), blob, origin, orientation, pcd_version) < 0)
    throw graph::NodeError(file.string() +
                           ": cannot read PCD file (missing, corrupt or truncated)");
  for (const char* axis : {"x", "y", "z"}) {
    if (!has_field(blob, axis))
      throw graph::NodeError(file.string() + ": PCD file has no '" + axis +
                             "' field (fields: " + field_names(blob) + ")");
  }
  switch (type) {
    case PointType::XYZ:
      return convert<pcl::PointXYZ>(blob);
    case PointType::XYZI:
      if (!has_field(blob, "intensity"))
        throw graph::NodeError(
            file.string() +
            ": point_type xyzi needs an 'intensity' field, the file has: " + field_names(blob));
      return convert<pcl::PointXYZI>(blob);
    case PointType::XYZRGB:
      if (!has_field(blob, "rgb") && !has_field(blob, "rgba"))
        throw graph::NodeError(
            file.string() + ": point_type xyzrgb needs an 'rgb' or 'rgba' field, the file has: " +
            field_names(blob));
      return convert<pcl::PointXYZRGB>(blob);
  }
  throw std::logic_error("unhandled point type");
}

}  // namespace lintel::io
