#include "nodes/io/pcd_load.hpp"

#include <pcl/PCLPointCloud2.h>
#include <pcl/common/io.h>
#include <pcl/common/transforms.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <string_view>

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
// which must decode to exactly POINTS x the bytes of one point. `available`: the bytes of the
// file after the DATA line, where `in` stands.
void check_compressed_block(const std::filesystem::path& file, std::istream& in,
                            std::uintmax_t available, std::size_t point_bytes, std::size_t points) {
  unsigned char sizes[8];
  if (!in.read(reinterpret_cast<char*>(sizes), 8))
    throw graph::NodeError(file.string() + ": truncated PCD file (no binary_compressed block)");
  auto u32 = [&](int at) {
    return static_cast<std::size_t>(sizes[at]) | static_cast<std::size_t>(sizes[at + 1]) << 8 |
           static_cast<std::size_t>(sizes[at + 2]) << 16 |
           static_cast<std::size_t>(sizes[at + 3]) << 24;
  };
  const std::size_t compressed = u32(0), uncompressed = u32(4);
  if (points > 0 && point_bytes > 0xffffffffu / points)
    throw graph::NodeError(file.string() + ": corrupt PCD header (" + std::to_string(points) +
                           " points do not fit in one binary_compressed block)");
  const std::size_t expected = point_bytes * points;
  if (uncompressed != expected)
    throw graph::NodeError(file.string() + ": corrupt PCD file (binary_compressed block holds " +
                           std::to_string(uncompressed) + " bytes, the header's " +
                           std::to_string(points) + " points need " + std::to_string(expected) +
                           ")");
  // The block must fit in the file after its two sizes: its size field is not trusted for an
  // allocation.
  if (available < 8 || compressed > available - 8)
    throw graph::NodeError(file.string() + ": truncated PCD file (binary_compressed block of " +
                           std::to_string(compressed) + " bytes)");
  std::string data(compressed, '\0');
  if (compressed > 0 && !in.read(data.data(), static_cast<std::streamsize>(compressed)))
    throw graph::NodeError(file.string() + ": truncated PCD file (binary_compressed block)");
  if (lzf_decoded_size(data, expected) != static_cast<long long>(expected))
    throw graph::NodeError(file.string() + ": corrupt PCD file (bad binary_compressed data)");
}

// Splits a header line into its words (space or tab separated).
std::vector<std::string> header_words(const std::string& line) {
  std::vector<std::string> words;
  std::istringstream in(line);
  for (std::string word; in >> word;) words.push_back(word);
  return words;
}

// A whole word as an integer (no sign for sizes); nothing may follow the digits.
bool whole_integer(const std::string& word, long long& value) {
  const char* end = word.data() + word.size();
  const auto [ptr, ec] = std::from_chars(word.data(), end, value);
  return ec == std::errc() && ptr == end;
}

bool whole_number(const std::string& word) {
  char* end = nullptr;
  const double value = std::strtod(word.c_str(), &end);
  return !word.empty() && end == word.c_str() + word.size() && std::isfinite(value);
}

// A field name as PCL writes them: letters, digits and '_' (PCL's padding fields are "_").
bool field_name(const std::string& word) {
  return !word.empty() && word.size() <= 64 && std::all_of(word.begin(), word.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
  });
}

// PCL 1.13's PCDReader does not stop at the DATA line: it goes on reading lines as header
// until one is not, skipping empty ones and trimming white space, and it matches keywords by
// prefix. Binary data whose first line starts with "FIELDS" (or SIZE, COUNT, ...) therefore
// redefines the fields after the point buffer was sized (fuzz/fuzz_pcd: heap-buffer-overflow,
// heap-use-after-free inside libpcl_io). Refuses a file whose data PCL would read as header.
// Reads from `in` at the start of the data and leaves it there.
void check_data_is_not_header(const std::filesystem::path& file, std::istream& in) {
  const std::streampos data_start = in.tellg();
  static const std::vector<std::string> kPclKeywords = {"VERSION",   "FIELDS", "COLUMNS", "SIZE",
                                                        "TYPE",      "COUNT",  "WIDTH",   "HEIGHT",
                                                        "VIEWPOINT", "POINTS", "DATA"};
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto first = std::find_if(line.begin(), line.end(), [](char c) {
      return std::isspace(static_cast<unsigned char>(c)) == 0;
    });
    const std::string_view rest =
        std::string_view(line).substr(static_cast<std::size_t>(first - line.begin()));
    // PCL skips a comment and reads on, harmlessly for the data (it starts after DATA); binary
    // data often begins with a '#' byte.
    if (!rest.empty() && rest[0] == '#') continue;
    for (const auto& keyword : kPclKeywords) {
      if (rest.substr(0, keyword.size()) == keyword)
        throw graph::NodeError(file.string() +
                               ": corrupt PCD file (the data after the DATA line starts with '" +
                               keyword + "', which PCL would read as more header)");
    }
    break;
  }
  in.clear();
  in.seekg(data_start);
}

// PCL 1.13's PCDReader trusts its header: a text file renamed to .pcd segfaults it, a
// negative SIZE segfaults its ASCII reader, a repeated SIZE line after WIDTH overflows the
// point buffer it sized from the first, a field name of raw bytes made it read freed memory,
// and a line holding only "\r" made it dereference null (fuzz/fuzz_pcd, tests/robustness
// FuzzFindings.*). So the header is parsed strictly here first, as the PCD v0.7 format
// defines it: every line up to DATA is empty, a comment or one of the keywords, each at most
// once, FIELDS before SIZE/TYPE/COUNT, each line exactly the values its keyword takes, and
// WIDTH x HEIGHT = POINTS. Only then does PCL read the file.
void check_pcd_header(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw graph::NodeError(file.string() + ": cannot open PCD file");
  static const std::set<std::string> kKeywords = {"VERSION", "FIELDS", "SIZE",   "TYPE",
                                                  "COUNT",   "WIDTH",  "HEIGHT", "VIEWPOINT",
                                                  "POINTS",  "DATA"};
  std::set<std::string> seen;
  std::vector<long long> sizes, counts;
  std::vector<std::string> types;
  std::size_t fields = 0;
  long long width = -1, height = 1, points = -1;
  std::string line;
  int line_number = 0;
  auto fail = [&](const std::string& what) {
    throw graph::NodeError(file.string() + ":" + std::to_string(line_number) +
                           ": corrupt PCD header (" + what + ")");
  };
  // SIZE, TYPE and COUNT give one value per field, so they need FIELDS first.
  auto need_one_per_field = [&](const std::string& keyword, std::size_t given) {
    if (fields == 0) fail(keyword + " before FIELDS");
    if (given != fields)
      fail(keyword + " has " + std::to_string(given) + " values for " + std::to_string(fields) +
           " fields");
  };
  // A real header is a few hundred bytes; the limit stops a binary file from being read whole.
  constexpr int kMaxHeaderLines = 64;
  while (line_number < kMaxHeaderLines && std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;  // PCL skips empty lines, but not a lone "\r" (it segfaults)
    if (line.back() == '\r') line.pop_back();
    if (line.empty() || std::isspace(static_cast<unsigned char>(line[0])) != 0)
      fail("a line is blank or starts with white space");
    if (line[0] == '#') continue;
    const auto words = header_words(line);
    const std::string keyword = words.empty() ? "" : words[0];
    if (kKeywords.count(keyword) == 0)
      throw graph::NodeError(file.string() + ":" + std::to_string(line_number) +
                             ": not a PCD file (unexpected header line '" + line.substr(0, 40) +
                             "')");
    if (!seen.insert(keyword).second) fail(keyword + " given twice");
    const std::vector<std::string> values(words.begin() + 1, words.end());
    if (keyword == "VERSION") {
      if (values.size() != 1 || !whole_number(values[0])) fail("VERSION must be one number");
    } else if (keyword == "FIELDS") {
      if (values.empty() || values.size() > 1024 ||
          !std::all_of(values.begin(), values.end(), field_name))
        fail("FIELDS must be 1 to 1024 names of letters, digits and '_'");
      fields = values.size();
    } else if (keyword == "SIZE" || keyword == "COUNT") {
      need_one_per_field(keyword, values.size());
      auto& numbers = keyword == "SIZE" ? sizes : counts;
      for (const auto& word : values) {
        long long v = 0;
        if (!whole_integer(word, v)) fail(keyword + " value '" + word + "' is not an integer");
        if (keyword == "SIZE" && v != 1 && v != 2 && v != 4 && v != 8)
          fail("SIZE " + word + ": a field has 1, 2, 4 or 8 bytes");
        if (keyword == "COUNT" && (v < 1 || v > (1LL << 20)))
          fail("COUNT " + word + ": a field has 1 to 2^20 values");
        numbers.push_back(v);
      }
    } else if (keyword == "TYPE") {
      need_one_per_field(keyword, values.size());
      for (const auto& word : values) {
        if (word != "I" && word != "U" && word != "F") fail("TYPE must be I, U or F");
        types.push_back(word);
      }
    } else if (keyword == "WIDTH" || keyword == "HEIGHT" || keyword == "POINTS") {
      long long v = 0;
      if (values.size() != 1 || !whole_integer(values[0], v) || v < 0 || v > (1LL << 31))
        fail(keyword + " must be one integer from 0 to 2^31");
      (keyword == "WIDTH" ? width : keyword == "HEIGHT" ? height : points) = v;
    } else if (keyword == "VIEWPOINT") {
      if (values.size() != 7 || !std::all_of(values.begin(), values.end(), whole_number))
        fail("VIEWPOINT must be 7 numbers");
    } else if (keyword == "DATA") {
      const std::string encoding = values.size() == 1 ? values[0] : "";
      if (encoding != "ascii" && encoding != "binary" && encoding != "binary_compressed")
        throw graph::NodeError(file.string() + ":" + std::to_string(line_number) +
                               ": unknown PCD DATA encoding '" +
                               (values.empty() ? "" : values[0]).substr(0, 40) + "'");
      for (const char* required : {"FIELDS", "SIZE", "TYPE", "WIDTH", "POINTS"}) {
        if (seen.count(required) == 0)
          throw graph::NodeError(file.string() + ": PCD header has no " + required + " line");
      }
      if (width * height != points)
        fail("WIDTH x HEIGHT = " + std::to_string(width * height) + " but POINTS " +
             std::to_string(points));
      long long point_bytes = 0, point_values = 0;
      for (std::size_t f = 0; f < fields; ++f) {
        if (types[f] == "F" && sizes[f] != 4 && sizes[f] != 8)
          fail("field " + std::to_string(f + 1) + " is TYPE F with SIZE " +
               std::to_string(sizes[f]) + ", floats have 4 or 8 bytes");
        point_bytes += sizes[f] * (counts.empty() ? 1 : counts[f]);
        point_values += counts.empty() ? 1 : counts[f];
      }
      // PCL sizes its point buffer from the header before it looks at the data, so a header
      // promising more than the file can hold is refused here, before that allocation: binary
      // data takes POINTS x the point's bytes, ASCII at least a character per value.
      std::error_code ec;
      const auto file_size = std::filesystem::file_size(file, ec);
      const auto position = in.tellg();
      const auto available =
          ec || position < 0 ? 0 : file_size - static_cast<std::uintmax_t>(position);
      const auto needed = static_cast<std::uintmax_t>(points) *
                          static_cast<std::uintmax_t>(encoding == "ascii"    ? point_values
                                                      : encoding == "binary" ? point_bytes
                                                                             : 0);
      if (needed > available)
        throw graph::NodeError(file.string() + ": truncated PCD file (the header's " +
                               std::to_string(points) + " points need at least " +
                               std::to_string(needed) + " bytes of " + encoding +
                               " data, the file has " + std::to_string(available) + ")");
      check_data_is_not_header(file, in);
      if (encoding == "binary_compressed")
        check_compressed_block(file, in, available, static_cast<std::size_t>(point_bytes),
                               static_cast<std::size_t>(points));
      return;
    }
  }
  throw graph::NodeError(file.string() + ": not a PCD file (no DATA line in the header)");
}

// PCL's conversion copies a field only when its type matches the point type's exactly, so a
// PCD with 8-byte (double) x, y, z would load as zeros. Double fields are narrowed to floats
// here, in place of the blob, before the conversion.
void narrow_doubles(pcl::PCLPointCloud2& blob) {
  const bool any = std::any_of(
      blob.fields.begin(), blob.fields.end(),
      [](const pcl::PCLPointField& f) { return f.datatype == pcl::PCLPointField::FLOAT64; });
  if (!any) return;
  std::vector<pcl::PCLPointField> fields = blob.fields;
  std::uint32_t offset = 0;
  for (auto& f : fields) {
    if (f.datatype == pcl::PCLPointField::FLOAT64) f.datatype = pcl::PCLPointField::FLOAT32;
    f.offset = offset;
    offset += pcl::getFieldSize(f.datatype) * std::max<std::uint32_t>(f.count, 1);
  }
  const std::size_t points = static_cast<std::size_t>(blob.width) * blob.height;
  std::vector<std::uint8_t> data(points * offset);
  for (std::size_t p = 0; p < points; ++p) {
    const std::uint8_t* in = blob.data.data() + p * blob.point_step;
    std::uint8_t* out = data.data() + p * offset;
    for (std::size_t k = 0; k < fields.size(); ++k) {
      const pcl::PCLPointField& from = blob.fields[k];
      const std::uint32_t count = std::max<std::uint32_t>(from.count, 1);
      if (from.datatype == pcl::PCLPointField::FLOAT64) {
        for (std::uint32_t c = 0; c < count; ++c) {
          double value = 0;
          std::memcpy(&value, in + from.offset + 8 * c, 8);
          const float narrowed = static_cast<float>(value);
          std::memcpy(out + fields[k].offset + 4 * c, &narrowed, 4);
        }
      } else {
        std::memcpy(out + fields[k].offset, in + from.offset,
                    pcl::getFieldSize(from.datatype) * count);
      }
    }
  }
  blob.fields = std::move(fields);
  blob.point_step = offset;
  blob.row_step = offset * blob.width;
  blob.data = std::move(data);
}

// `T_sensor_file` (identity: as stored) moves the points into the sensor frame.
template <class PointT>
graph::Packet convert(const pcl::PCLPointCloud2& blob, const Eigen::Isometry3d& T_sensor_file) {
  auto cloud = std::make_shared<pcl::PointCloud<PointT>>();
  // PCL 1.13's fromPCLPointCloud2 takes &points[0] even of an empty cloud (undefined
  // behaviour, found by fuzz/fuzz_pcd): an empty file gives an empty cloud without it.
  if (blob.width == 0 || blob.height == 0) {
    cloud->width = 0;
    cloud->height = 1;
    cloud->is_dense = true;
  } else {
    pcl::fromPCLPointCloud2(blob, *cloud);
    if (!T_sensor_file.isApprox(Eigen::Isometry3d::Identity(), 1e-12))
      pcl::transformPointCloud(*cloud, *cloud, T_sensor_file.matrix().cast<float>());
  }
  cloud->sensor_origin_ = Eigen::Vector4f(0, 0, 0, 1);
  cloud->sensor_orientation_ = Eigen::Quaternionf::Identity();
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

graph::Packet load_pcd(const std::filesystem::path& file, PointType type,
                       Eigen::Isometry3d* viewpoint) {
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
  Eigen::Isometry3d T_sensor_file = Eigen::Isometry3d::Identity();
  if (viewpoint != nullptr) {
    const Eigen::Quaterniond q = orientation.cast<double>();
    if (!origin.head<3>().allFinite() || !q.coeffs().allFinite() || q.norm() < 1e-6)
      throw graph::NodeError(file.string() + ": VIEWPOINT is not a finite pose");
    *viewpoint = Eigen::Isometry3d::Identity();
    viewpoint->linear() = q.normalized().toRotationMatrix();
    viewpoint->translation() = origin.head<3>().cast<double>();
    T_sensor_file = viewpoint->inverse();
  }
  return cloud_from_blob(std::move(blob), type, {file.string(), "PCD file", "file"}, T_sensor_file);
}

graph::Packet cloud_from_blob(pcl::PCLPointCloud2 blob, PointType type, const CloudOrigin& origin,
                              const Eigen::Isometry3d& T_sensor_file) {
  for (const char* axis : {"x", "y", "z"}) {
    if (!has_field(blob, axis))
      throw graph::NodeError(origin.name + ": " + origin.kind + " has no '" + axis +
                             "' field (fields: " + field_names(blob) + ")");
  }
  if (blob.data.size() < static_cast<std::size_t>(blob.width) * blob.height * blob.point_step)
    throw graph::NodeError(origin.name + ": corrupt " + origin.kind +
                           " (less data than WIDTH x HEIGHT points)");
  narrow_doubles(blob);
  switch (type) {
    case PointType::XYZ:
      return convert<pcl::PointXYZ>(blob, T_sensor_file);
    case PointType::XYZI:
      if (!has_field(blob, "intensity"))
        throw graph::NodeError(origin.name + ": point_type xyzi needs an 'intensity' field, the " +
                               origin.holder + " has: " + field_names(blob));
      return convert<pcl::PointXYZI>(blob, T_sensor_file);
    case PointType::XYZRGB:
      if (!has_field(blob, "rgb") && !has_field(blob, "rgba"))
        throw graph::NodeError(origin.name +
                               ": point_type xyzrgb needs an 'rgb' or 'rgba' field, the " +
                               origin.holder + " has: " + field_names(blob));
      return convert<pcl::PointXYZRGB>(blob, T_sensor_file);
  }
  throw std::logic_error("unhandled point type");
}

}  // namespace lintel::io
