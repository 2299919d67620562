// `lintel convert bag` (ros/bag_to_dataset.hpp).
#include "ros/bag_to_dataset.hpp"

#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "groundtruth/convert_common.hpp"
#include "groundtruth/convert_writer.hpp"
#include "nodes/common/types.hpp"

namespace lintel::ros1 {
namespace {

namespace fs = std::filesystem;

Family parse_family(const std::string& name) {
  if (name == "cloud") return Family::Cloud;
  if (name == "rgbd") return Family::Rgbd;
  if (name == "image") return Family::Image;
  if (name == "stereo") return Family::Stereo;
  throw RosError("family must be auto, cloud, rgbd, image or stereo, got '" + name + "'");
}

const char* family_name(Family f) {
  switch (f) {
    case Family::Cloud:
      return "cloud";
    case Family::Rgbd:
      return "rgbd";
    case Family::Image:
      return "image";
    case Family::Stereo:
      return "stereo";
  }
  return "";
}

// The stream for the family asked for; auto tries RGB-D, stereo, cloud, image in turn.
std::unique_ptr<BagFrames> open(const std::string& bag, const BagConvertOptions& options,
                                Family* family) {
  if (options.family != "auto") {
    *family = parse_family(options.family);
    return std::make_unique<BagFrames>(bag, *family, options.topics, "auto");
  }
  std::string why;
  for (const Family f : {Family::Rgbd, Family::Stereo, Family::Cloud, Family::Image}) {
    try {
      auto stream = std::make_unique<BagFrames>(bag, f, options.topics, "auto");
      *family = f;
      return stream;
    } catch (const RosError& e) {
      why += std::string("\n  ") + family_name(f) + ": " + e.what();
    }
  }
  throw RosError(bag + ": no family of frames could be read from the bag (--family):" + why);
}

std::string number(double v) {
  std::ostringstream text;
  text << std::setprecision(17) << v;
  return text.str();
}

std::string pose_yaml(const Eigen::Isometry3d& T) {
  const std::array<double, 6> p = groundtruth::xyz_rpy_deg_from_pose(T);
  return "{xyz: [" + number(p[0]) + ", " + number(p[1]) + ", " + number(p[2]) + "], rpy_deg: [" +
         number(p[3]) + ", " + number(p[4]) + ", " + number(p[5]) + "]}";
}

std::string intrinsics_yaml(const Camera& c) {
  std::ostringstream text;
  text << std::setprecision(17) << "{fx: " << c.fx << ", fy: " << c.fy << ", cx: " << c.cx
       << ", cy: " << c.cy << ", width: " << c.width << ", height: " << c.height << "}";
  return text.str();
}

struct SensorOut {
  std::string name;
  Eigen::Isometry3d T_base_sensor = Eigen::Isometry3d::Identity();
  std::optional<Camera> camera;
  bool depth = false;
  double baseline_m = 0;
};

void write_cloud(const fs::path& file, const graph::Packet& cloud) {
  int status = -1;
  if (cloud.type == &graph::port_type<CloudXYZ>()) {
    status =
        pcl::io::savePCDFileBinary(file.string(), *static_cast<const CloudXYZ*>(cloud.data.get()));
  } else if (cloud.type == &graph::port_type<CloudXYZI>()) {
    status =
        pcl::io::savePCDFileBinary(file.string(), *static_cast<const CloudXYZI*>(cloud.data.get()));
  } else if (cloud.type == &graph::port_type<CloudXYZRGB>()) {
    status = pcl::io::savePCDFileBinary(file.string(),
                                        *static_cast<const CloudXYZRGB*>(cloud.data.get()));
  }
  if (status != 0) throw RosError(file.string() + ": cannot write the cloud");
}

void write_image(const fs::path& file, const cv::Mat& image) {
  if (!cv::imwrite(file.string(), image))
    throw RosError(file.string() + ": cannot write the image");
}

// Depth as the dataset stores it: uint16 millimetres.
cv::Mat depth_mm(const cv::Mat& depth, double scale) {
  if (depth.type() == CV_16UC1 && std::abs(scale - 0.001) < 1e-12) return depth;
  cv::Mat metres, mm;
  depth.convertTo(metres, CV_64F, depth.type() == CV_16UC1 ? scale : 1.0);
  cv::patchNaNs(metres, 0.0);
  metres.convertTo(mm, CV_16U, 1000.0);  // rounds, saturates at 65.535 m
  return mm;
}

}  // namespace

BagConvertReport convert_bag(const std::string& bag, const fs::path& out,
                             const BagConvertOptions& options) {
  Family family = Family::Cloud;
  std::unique_ptr<BagFrames> stream = open(bag, options, &family);
  BagConvertReport report;
  report.family = family_name(family);
  groundtruth::PartialFolder folder(out);
  const fs::path root = folder.path();
  std::vector<SensorOut> sensors;
  std::ostringstream csv;
  csv << "frame,t,cloud,depth,color,left,right,x,y,z,qx,qy,qz,qw\n";
  while (std::optional<RosFrame> frame = stream->next()) {
    if (!frame->error.empty()) {
      report.dropped.push_back(frame->source + ": " + frame->error);
      continue;
    }
    char name[32];
    std::snprintf(name, sizeof name, "%06zu", report.written);
    const std::string stem(name);
    std::array<std::string, 5> files;  // cloud depth color left right
    if (sensors.empty()) {             // the sensors as the first frame gives them
      switch (family) {
        case Family::Cloud:
          sensors.push_back({"cloud", frame->T_base_sensor, std::nullopt, false, 0});
          break;
        case Family::Rgbd:
          sensors.push_back(
              {"depth", frame->depth_camera.T_base_camera, frame->depth_camera, true, 0});
          sensors.push_back(
              {"color", frame->color_camera.T_base_camera, frame->color_camera, false, 0});
          break;
        case Family::Image:
          if (!frame->color_camera.known)
            throw RosError(bag + ": the image topic has no CameraInfo; a dataset needs intrinsics");
          sensors.push_back(
              {"color", frame->color_camera.T_base_camera, frame->color_camera, false, 0});
          break;
        case Family::Stereo: {
          sensors.push_back({"left", frame->left_camera.T_base_camera, frame->left_camera, false,
                             frame->baseline_m});
          Eigen::Isometry3d right = frame->left_camera.T_base_camera;
          right.translate(Eigen::Vector3d(frame->baseline_m, 0, 0));
          sensors.push_back({"right", right, frame->left_camera, false, frame->baseline_m});
          break;
        }
      }
      for (const SensorOut& s : sensors) fs::create_directories(root / s.name);
    }
    switch (family) {
      case Family::Cloud:
        files[0] = "cloud/" + stem + ".pcd";
        write_cloud(root / files[0], frame->cloud);
        break;
      case Family::Rgbd:
        files[1] = "depth/" + stem + ".png";
        files[2] = "color/" + stem + ".png";
        write_image(root / files[1], depth_mm(frame->depth, frame->depth_scale));
        write_image(root / files[2], frame->color);
        break;
      case Family::Image:
        files[2] = "color/" + stem + ".png";
        write_image(root / files[2], frame->color);
        break;
      case Family::Stereo:
        files[3] = "left/" + stem + ".png";
        files[4] = "right/" + stem + ".png";
        write_image(root / files[3], frame->left);
        write_image(root / files[4], frame->right);
        break;
    }
    csv << report.written << ',' << number(frame->t);
    for (const std::string& f : files) csv << ',' << f;
    const Eigen::Isometry3d T = frame->T_world_base.value_or(Eigen::Isometry3d::Identity());
    const Eigen::Quaterniond q(T.rotation());
    for (const double v : {T.translation().x(), T.translation().y(), T.translation().z(), q.x(),
                           q.y(), q.z(), q.w()})
      csv << ',' << number(v);
    csv << '\n';
    ++report.written;
  }
  report.stats = stream->stats();
  if (report.written == 0)
    throw RosError(bag + ": no frame could be converted (" + report.stats.summary() + ")");
  std::ofstream(root / "frames.csv") << csv.str();
  std::ostringstream yaml;
  yaml << "format: lintel-dataset\nversion: 1\ndescription: \"converted from the ROS 1 bag "
       << fs::path(bag).filename().string() << " (" << report.family << " frames)\"\nsensors:\n";
  for (const SensorOut& s : sensors) {
    yaml << "  " << s.name << ":\n    frame: " << s.name
         << "\n    T_base_sensor: " << pose_yaml(s.T_base_sensor) << "\n";
    if (s.camera) yaml << "    intrinsics: " << intrinsics_yaml(*s.camera) << "\n";
    if (s.depth) yaml << "    depth_scale: 0.001\n";
    if (s.baseline_m > 0) yaml << "    baseline_m: " << number(s.baseline_m) << "\n";
  }
  std::ofstream(root / "sensor.yaml") << yaml.str();
  folder.commit();
  return report;
}

}  // namespace lintel::ros1
