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

// Walks a binary_compressed block's LZF stream (literal runs and back-references) without
// writing anything and returns the number of bytes it decodes to, or -1 when a run or a
// reference leaves the input or the output. PCL 1.13 trusts the block's sizes and stream: a
// huge declared size makes it allocate and clear that much (fuzz/fuzz_pcd: a 520 MB memset
// for a 180-byte file), a malformed stream overflows its buffer (ASan heap-buffer-overflow).
long long lzf_decoded_size(const std::string& data, std::size_t out_limit) {
  std::size_t ip = 0, op = 0;
  while (ip < data.size()) {
    const unsigned ctrl = static_cast<unsigned char>(data[ip++]);
    if (ctrl < 32) {
      const std::size_t run = ctrl + 1;
      if (ip + run > data.size() || op + run > out_limit) return -1;
      ip += run;
      op += run;
      continue;
    }
    std::size_t length = ctrl >> 5;
    if (length == 7) {
      if (ip >= data.size()) return -1;
      length += static_cast<unsigned char>(data[ip++]);
    }
    if (ip >= data.size()) return -1;
    const std::size_t back = ((ctrl & 0x1fu) << 8) + static_cast<unsigned char>(data[ip++]) + 1;
    length += 2;
    if (back > op || op + length > out_limit) return -1;
    op += length;
  }
  return static_cast<long long>(op);
}

// binary_compressed: [compressed size][uncompressed size] (uint32 LE), then the LZF block,
// which must decode to exactly POINTS x the bytes of one point.
void check_compressed_block(const std::filesystem::path& file, std::istream& in,
                            std::size_t point_bytes, std::size_t points) {
  unsigned char sizes[8];
  if (!in.read(reinterpret_cast<char*>(sizes), 8))
    throw graph::NodeError(file.string() + ": truncated PCD file (no binary_compressed block)");
  auto u32 = [&](int at) {
    return static_cast<std::size_t>(sizes[at]) | static_cast<std::size_t>(sizes[at + 1]) << 8 |
           static_cast<std::size_t>(sizes[at + 2]) << 16 |
           static_cast<std::size_t>(sizes[at + 3]) << 24;
  };
  const std::size_t compressed = u32(0), uncompressed = u32(4);
  const std::size_t expected = point_bytes * points;
  if (uncompressed != expected)
    throw graph::NodeError(file.string() + ": corrupt PCD file (binary_compressed block holds " +
                           std::to_string(uncompressed) + " bytes, the header's " +
                           std::to_string(points) + " points need " + std::to_string(expected) +
                           ")");
  // The block must fit in the file: its size field is not trusted for an allocation.
  std::error_code ec;
  const auto file_size = std::filesystem::file_size(file, ec);
  const auto position = in.tellg();
  if (ec || position < 0 ||
      compressed > file_size - static_cast<std::uintmax_t>(position))
    throw graph::NodeError(file.string() + ": truncated PCD file (binary_compressed block of " +
                           std::to_string(compressed) + " bytes)");
  std::string data(compressed, '\0');
  if (compressed > 0 && !in.read(data.data(), static_cast<std::streamsize>(compressed)))
    throw graph::NodeError(file.string() + ": truncated PCD file (binary_compressed block)");
  if (lzf_decoded_size(data, expected) != static_cast<long long>(expected))
    throw graph::NodeError(file.string() + ": corrupt PCD file (bad binary_compressed data)");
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
  std::vector<long long> sizes, counts;
  long long points = -1;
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
    if (keyword == "SIZE" || keyword == "COUNT") {
      auto& values = keyword == "SIZE" ? sizes : counts;
      values.clear();
      for (long long v = 0; words >> v;) values.push_back(v);
    }
    if (keyword == "POINTS" && !(words >> points)) points = -1;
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
      // Field sizes 1, 2, 4 or 8 bytes, counts 1..2^20, POINTS >= 0: PCL trusts them (a
      // negative SIZE made its ASCII reader segfault, fuzz/fuzz_pcd).
      long long point_bytes = 0;
      bool sane = points >= 0 && points <= (1LL << 31) && !sizes.empty();
      for (std::size_t f = 0; sane && f < sizes.size(); ++f) {
        const long long count = f < counts.size() ? counts[f] : 1;
        sane = (sizes[f] == 1 || sizes[f] == 2 || sizes[f] == 4 || sizes[f] == 8) && count >= 1 &&
               count <= (1LL << 20);
        point_bytes += sizes[f] * count;
      }
      if (!sane)
        throw graph::NodeError(file.string() + ": corrupt PCD header (SIZE/COUNT/POINTS)");
      if (encoding == "binary_compressed")
        check_compressed_block(file, in, static_cast<std::size_t>(point_bytes),
                               static_cast<std::size_t>(points));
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
