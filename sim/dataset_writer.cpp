#include "sim/dataset_writer.hpp"

#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "sim/error.hpp"

namespace lintel::sim {
namespace {

void check_written(bool ok, const std::filesystem::path& file) {
  if (!ok) throw SimError(file.string() + ": cannot write (disk full or no permission?)");
}

std::string number(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

std::string list(const std::vector<double>& values) {
  std::string text = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) text += ", ";
    text += number(values[i]);
  }
  return text + "]";
}

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c == '\n' ? ' ' : c;
  }
  return out + "\"";
}

}  // namespace

std::uint16_t depth_to_mm(float z) {
  if (!(z > 0)) return 0;
  const long mm = std::lround(static_cast<double>(z) * 1000.0);
  return static_cast<std::uint16_t>(std::clamp(mm, 0L, 65535L));
}

void write_depth_cloud(const std::filesystem::path& file, const DepthImage& depth,
                       const Pinhole& k) {
  pcl::PointCloud<pcl::PointXYZ> cloud(static_cast<std::uint32_t>(depth.width),
                                       static_cast<std::uint32_t>(depth.height));
  cloud.is_dense = false;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < depth.height; ++v) {
    for (int u = 0; u < depth.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(depth.width) +
                            static_cast<std::size_t>(u);
      pcl::PointXYZ& p = cloud.at(u, v);
      const std::uint16_t mm = depth_to_mm(depth.z[i]);
      if (mm == 0) {
        p.x = p.y = p.z = nan;
        continue;
      }
      const double z = mm / 1000.0;
      p.x = static_cast<float>((u - k.cx) / k.fx * z);
      p.y = static_cast<float>((v - k.cy) / k.fy * z);
      p.z = static_cast<float>(z);
    }
  }
  check_written(pcl::io::savePCDFileBinary(file.string(), cloud) == 0, file);
}

void write_laser_cloud(const std::filesystem::path& file, const std::vector<LaserPoint>& points) {
  pcl::PointCloud<pcl::PointXYZI> cloud;
  for (const LaserPoint& q : points) {
    pcl::PointXYZI p;
    p.x = q.x;
    p.y = q.y;
    p.z = q.z;
    p.intensity = q.intensity;
    cloud.push_back(p);
  }
  if (cloud.empty()) {  // PCL refuses to write an empty cloud; one NaN point means "nothing"
    pcl::PointXYZI p;
    p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
    p.intensity = 0;
    cloud.push_back(p);
    cloud.is_dense = false;
  }
  check_written(pcl::io::savePCDFileBinary(file.string(), cloud) == 0, file);
}

void write_depth_png(const std::filesystem::path& file, const DepthImage& depth) {
  cv::Mat image(depth.height, depth.width, CV_16UC1);
  for (int v = 0; v < depth.height; ++v)
    for (int u = 0; u < depth.width; ++u)
      image.at<std::uint16_t>(v, u) =
          depth_to_mm(depth.z[static_cast<std::size_t>(v) * static_cast<std::size_t>(depth.width) +
                              static_cast<std::size_t>(u)]);
  check_written(cv::imwrite(file.string(), image), file);
}

void write_color_png(const std::filesystem::path& file, const ColorImage& rgb) {
  cv::Mat image(rgb.height, rgb.width, CV_8UC3);
  for (int v = 0; v < rgb.height; ++v) {
    for (int u = 0; u < rgb.width; ++u) {
      const std::size_t i = (static_cast<std::size_t>(v) * static_cast<std::size_t>(rgb.width) +
                             static_cast<std::size_t>(u)) *
                            3;
      image.at<cv::Vec3b>(v, u) = cv::Vec3b(rgb.rgb[i + 2], rgb.rgb[i + 1], rgb.rgb[i]);  // BGR
    }
  }
  check_written(cv::imwrite(file.string(), image), file);
}

void write_depth_preview_png(const std::filesystem::path& file, const DepthImage& depth,
                             double max_m) {
  cv::Mat gray(depth.height, depth.width, CV_8UC1);
  cv::Mat missing(depth.height, depth.width, CV_8UC1);
  for (int v = 0; v < depth.height; ++v) {
    for (int u = 0; u < depth.width; ++u) {
      const float z = depth.z[static_cast<std::size_t>(v) * static_cast<std::size_t>(depth.width) +
                              static_cast<std::size_t>(u)];
      gray.at<std::uint8_t>(v, u) =
          static_cast<std::uint8_t>(std::lround(std::clamp(z / max_m, 0.0, 1.0) * 255.0));
      missing.at<std::uint8_t>(v, u) = z > 0 ? 0 : 255;
    }
  }
  cv::Mat colour;
  cv::applyColorMap(gray, colour, cv::COLORMAP_TURBO);
  colour.setTo(cv::Scalar(0, 0, 0), missing);
  check_written(cv::imwrite(file.string(), colour), file);
}

std::string sensor_yaml(const std::string& description, const std::vector<SensorEntry>& sensors) {
  std::string text =
      "format: lintel-dataset\nversion: 1\ndescription: " + quoted(description) + "\nsensors:\n";
  for (const SensorEntry& s : sensors) {
    text += "  " + s.name + ":\n";
    text += "    frame: " + s.frame + "\n";
    text += "    T_base_sensor: {xyz: " + list(s.mount.xyz) +
            ", rpy_deg: " + list(s.mount.rpy_deg) + "}\n";
    if (s.on_arm) text += "    mount: arm\n";
    if (s.camera != nullptr) {
      const Pinhole& k = *s.camera;
      text += "    intrinsics: {fx: " + number(k.fx) + ", fy: " + number(k.fy) +
              ", cx: " + number(k.cx) + ", cy: " + number(k.cy) +
              ", width: " + std::to_string(k.width) + ", height: " + std::to_string(k.height) +
              "}\n";
      if (!k.distortion.empty() && s.name != "cloud")
        text += "    distortion: " + list(k.distortion) + "\n";
    }
    if (s.depth_scale) text += "    depth_scale: 0.001\n";
    if (s.baseline_m > 0) text += "    baseline_m: " + number(s.baseline_m) + "\n";
  }
  return text;
}

}  // namespace lintel::sim
