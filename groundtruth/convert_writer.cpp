#include "groundtruth/convert_writer.hpp"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "nodes/common/types.hpp"

namespace lintel::groundtruth {
namespace fs = std::filesystem;

namespace {

// The depth channel of a float EXR as OpenCV decodes it. A one-channel EXR comes back with one
// channel when the channel is named Y, but as three (BGR) when it is named R, G or B (Record3D
// writes R), with the missing channels zero and the data in the channel of its name; a fourth
// channel is alpha. So: the one colour channel that holds data, or any when they all hold the
// same. Different data in several colour channels is a colour image, not depth: refused.
cv::Mat depth_channel(const cv::Mat& image, const fs::path& file) {
  if (image.channels() == 1) return image;
  if (image.channels() != 3 && image.channels() != 4)
    throw ConvertError(file.string() + ": EXR with " + std::to_string(image.channels()) +
                       " channels; depth is one channel in metres");
  std::vector<cv::Mat> channels;
  cv::split(image, channels);
  const auto same = [](const cv::Mat& a, const cv::Mat& b) {
    for (int r = 0; r < a.rows; ++r)
      for (int k = 0; k < a.cols; ++k) {
        const float x = a.at<float>(r, k), y = b.at<float>(r, k);
        if (x != y && !(std::isnan(x) && std::isnan(y))) return false;
      }
    return true;
  };
  std::vector<int> with_data;
  for (int c = 0; c < 3; ++c)
    if (cv::countNonZero(channels[static_cast<std::size_t>(c)]) > 0)  // NaN counts as data
      with_data.push_back(c);
  if (with_data.empty()) return channels[0];
  for (std::size_t i = 1; i < with_data.size(); ++i)
    if (!same(channels[static_cast<std::size_t>(with_data[0])],
              channels[static_cast<std::size_t>(with_data[i])]))
      throw ConvertError(file.string() +
                         ": EXR whose colour channels hold different data (a colour image?); "
                         "depth is one channel in metres");
  return channels[static_cast<std::size_t>(with_data[0])];
}

// Metres -> uint16 millimetres; no return (NaN, <= 0) and beyond 65.535 m become 0.
cv::Mat metres_to_millimetres(const cv::Mat& metres) {
  cv::Mat mm(metres.size(), CV_16UC1);
  for (int r = 0; r < metres.rows; ++r)
    for (int c = 0; c < metres.cols; ++c) {
      const float m = metres.at<float>(r, c);
      mm.at<std::uint16_t>(r, c) = std::isfinite(m) && m > 0 && m * 1000.0 <= 65535.0
                                       ? static_cast<std::uint16_t>(std::lround(m * 1000.0))
                                       : 0;
    }
  return mm;
}

std::string size_text(int width, int height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

std::string csv_pose(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  std::string out;
  for (double v : {T.translation().x(), T.translation().y(), T.translation().z(), q.x(), q.y(),
                   q.z(), q.w()}) {
    out += ',';
    out += format_number(std::abs(v) < 1e-15 ? 0.0 : v);
  }
  return out;
}

constexpr double kRadToDeg = 180.0 / M_PI;

}  // namespace

DepthImage read_depth_image(const fs::path& file) {
  // OpenCV reads EXR only when this is set before its first EXR use.
  ::setenv("OPENCV_IO_ENABLE_OPENEXR", "1", 0);
  cv::Mat image;
  try {
    image = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw ConvertError(file.string() + ": cannot read the depth image: " + e.what());
  }
  if (image.empty()) throw ConvertError(file.string() + ": cannot read the depth image");
  DepthImage depth;
  if (image.type() == CV_16UC1) {
    depth.units = image;
  } else if (image.depth() == CV_32F) {
    depth.units = metres_to_millimetres(depth_channel(image, file));
    depth.from_metres = true;
  } else {
    throw ConvertError(file.string() +
                       ": depth must be a 16-bit single-channel PNG or a 32-bit float EXR");
  }
  depth.valid_fraction =
      static_cast<double>(cv::countNonZero(depth.units)) / static_cast<double>(depth.units.total());
  return depth;
}

CameraPose pose_from_xyz_quaternion(const Eigen::Vector3d& xyz, double qx, double qy, double qz,
                                    double qw, const std::string& where) {
  const Eigen::Quaterniond q(qw, qx, qy, qz);  // Eigen takes w first
  if (std::abs(q.norm() - 1.0) > 1e-3)
    throw ConvertError(where + "quaternion qx qy qz qw is not unit length (norm " +
                       std::to_string(q.norm()) + ")");
  CameraPose T = CameraPose::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = xyz;
  return T;
}

std::array<double, 6> xyz_rpy_deg_from_pose(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  double roll = 0, pitch = 0, yaw = 0;
  if (std::abs(R(2, 0)) < 1.0 - 1e-12) {
    pitch = std::asin(-R(2, 0));
    roll = std::atan2(R(2, 1), R(2, 2));
    yaw = std::atan2(R(1, 0), R(0, 0));
  } else {  // pitch +-90 deg: roll and yaw turn about the same axis; put it all in yaw
    pitch = R(2, 0) < 0 ? M_PI / 2 : -M_PI / 2;
    yaw = std::atan2(-R(0, 1), R(1, 1));
  }
  const Eigen::Vector3d t = T.translation();
  return {t.x(), t.y(), t.z(), roll * kRadToDeg, pitch * kRadToDeg, yaw * kRadToDeg};
}

Eigen::Isometry3d levelled_sensor_pose(const CameraPose& T_world_camera, const Eigen::Vector3d& up,
                                       double height_m) {
  const Eigen::Vector3d z = up.normalized();
  const auto along_floor = [&](const Eigen::Vector3d& v) { return v - v.dot(z) * z; };
  Eigen::Vector3d x = along_floor(T_world_camera.linear().col(2));  // optical z: viewing direction
  if (x.norm() < 1e-6) x = along_floor(-T_world_camera.linear().col(1));  // image up
  x.normalize();
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
  T_world_base.linear().col(0) = x;
  T_world_base.linear().col(1) = z.cross(x);
  T_world_base.linear().col(2) = z;
  T_world_base.translation() = T_world_camera.translation() - height_m * z;
  return T_world_base.inverse() * T_world_camera;
}

DatasetWriter::DatasetWriter(const fs::path& out_dir, std::string description)
    : partial_(out_dir), description_(std::move(description)) {
  std::replace(description_.begin(), description_.end(), '"', '\'');  // it is written quoted
}

void DatasetWriter::set_depth_sensor(const std::string& frame_name, const ConvertCamera& camera,
                                     double default_png_depth_scale) {
  depth_ = Sensor{frame_name, camera};
  png_depth_scale_ = camera.depth_scale.value_or(default_png_depth_scale);
  fs::create_directories(path() / "depth");
}

void DatasetWriter::set_color_sensor(const std::string& frame_name, const ConvertCamera& camera) {
  color_ = Sensor{frame_name, camera};
  color_->camera.depth_scale.reset();  // a depth key; the reader refuses it on a colour sensor
  fs::create_directories(path() / "color");
}

void DatasetWriter::check_size(Sensor& sensor, const cv::Size& size, const fs::path& file,
                               const char* what) {
  ConvertCamera& camera = sensor.camera;
  if (camera.width == 0) {
    camera.width = size.width;
    camera.height = size.height;
  }
  if (size.width != camera.width || size.height != camera.height)
    throw ConvertError(file.string() + ": the " + what + " image is " +
                       size_text(size.width, size.height) + ", its camera is " +
                       size_text(camera.width, camera.height));
}

void DatasetWriter::add(const Frame& frame) {
  if (!rows_.empty() && frame.frame <= rows_.back().frame)
    throw std::logic_error("DatasetWriter::add: frame numbers must increase");
  Row row{frame.frame, frame.t, "", "", frame.T_world_camera};
  if (!frame.depth.empty()) {
    if (!depth_) throw std::logic_error("DatasetWriter::add: depth without a depth sensor");
    const DepthImage depth = read_depth_image(frame.depth);
    check_size(*depth_, depth.units.size(), frame.depth, "depth");
    (depth.from_metres ? any_exr_ : any_png_) = true;
    if (any_exr_ && any_png_)
      throw ConvertError(frame.depth.string() + ": the recording mixes PNG and EXR depth images");
    if (depth.valid_fraction == 0) {
      report_.dropped.push_back(frame.depth.string());
      return;
    }
    row.depth = "depth/" + frame_file_name(frame.frame, ".png");
    const fs::path target = path() / row.depth;
    if (depth.from_metres) {
      if (!cv::imwrite(target.string(), depth.units))
        throw ConvertError(target.string() + ": cannot write");
    } else {
      fs::copy_file(frame.depth, target);
    }
    valid_sum_ += depth.valid_fraction;
    if (report_.min_valid_file.empty() || depth.valid_fraction < report_.min_valid_fraction) {
      report_.min_valid_fraction = depth.valid_fraction;
      report_.min_valid_file = frame.depth.string();
    }
  }
  if (!frame.color.empty()) {
    if (!color_) throw std::logic_error("DatasetWriter::add: colour without a colour sensor");
    if (!fs::is_regular_file(frame.color))
      throw ConvertError(frame.color.string() + ": no such colour image");
    if (!color_checked_) {  // decoding every colour image would double the conversion time
      const cv::Mat first = cv::imread(frame.color.string(), cv::IMREAD_UNCHANGED);
      if (first.empty()) throw ConvertError(frame.color.string() + ": cannot read the image");
      check_size(*color_, first.size(), frame.color, "colour");
      color_checked_ = true;
    }
    row.color = "color/" + frame_file_name(frame.frame, lower_extension(frame.color));
    fs::copy_file(frame.color, path() / row.color);
  }
  rows_.push_back(std::move(row));
  ++report_.written;
}

Eigen::Isometry3d DatasetWriter::choose_sensor_pose(const SensorPoseOptions& options) {
  const ConvertCamera& camera = depth_ ? depth_->camera : color_->camera;
  const CameraPose* first = nullptr;
  for (const Row& row : rows_)
    if (row.T_world_camera) {
      first = &*row.T_world_camera;
      break;
    }
  if (options.sensor_pose) {
    const auto& p = *options.sensor_pose;
    report_.sensor_pose = "as given";
    return pose_from_xyz_rpy_deg({p[0], p[1], p[2], p[3], p[4], p[5]});
  }
  if (camera.pose_given) {
    report_.sensor_pose = "from the intrinsics file";
    return camera.T_base_sensor();
  }
  if (options.world_up && first) {
    const auto& u = *options.world_up;
    const Eigen::Vector3d up(u[0], u[1], u[2]);
    if (!(up.norm() > 0)) throw ConvertError("the world's up direction must not be zero");
    const Eigen::Vector3d view = first->linear().col(2);
    const double pitch_down = std::asin(std::clamp(-view.dot(up.normalized()), -1.0, 1.0));
    report_.sensor_pose = "levelled by gravity from the first frame (camera pitched " +
                          format_number(std::round(pitch_down * kRadToDeg * 10) / 10) +
                          " deg down)";
    return levelled_sensor_pose(*first, up, options.sensor_height_m);
  }
  report_.sensor_pose = "the default";
  if (first)
    report_.sensor_pose +=
        "; the world is tilted by the first frame's pitch and roll (give the world's up "
        "direction or a sensor pose to level it)";
  return camera.T_base_sensor();  // the ConvertCamera default: xyz 0, rpy -90 0 -90
}

ConversionReport DatasetWriter::commit(const SensorPoseOptions& options,
                                       const std::string& source) {
  if (rows_.empty()) {
    if (!report_.dropped.empty())
      throw ConvertError(source + ": none of the " + std::to_string(report_.dropped.size()) +
                         " depth images holds a valid depth value (all zero, NaN or beyond "
                         "65.535 m)");
    throw ConvertError(source + ": no frame to write" +
                       (report_.unassociated.empty()
                            ? std::string()
                            : " (" + std::to_string(report_.unassociated.size()) +
                                  " inputs found no partner, e.g. " + report_.unassociated[0] +
                                  ")"));
  }
  if (depth_) {
    if (any_exr_ && depth_->camera.depth_scale && *depth_->camera.depth_scale != 0.001)
      throw ConvertError("depth_scale " + format_number(*depth_->camera.depth_scale) +
                         " applies to PNG depth; EXR depth is in metres and is written in mm");
    depth_->camera.depth_scale = any_exr_ ? 0.001 : png_depth_scale_;
  }
  // Written as xyz + rpy_deg (to 1e-9 m and deg) and read back, so the odometry uses exactly
  // the pose the dataset states.
  std::array<double, 6> pose = xyz_rpy_deg_from_pose(choose_sensor_pose(options));
  for (double& value : pose) value = std::round(value * 1e9) / 1e9 + 0.0;  // no -0, no 1e-15 noise
  const Eigen::Isometry3d T_base_sensor =
      pose_from_xyz_rpy_deg({pose[0], pose[1], pose[2], pose[3], pose[4], pose[5]});
  std::string sensors;
  using Entry = std::pair<const char*, std::optional<Sensor>*>;
  for (const auto& [name, sensor] : {Entry{"depth", &depth_}, Entry{"color", &color_}}) {
    if (!*sensor) continue;
    ConvertCamera& camera = (*sensor)->camera;
    camera.xyz = {pose[0], pose[1], pose[2]};
    camera.rpy_deg = {pose[3], pose[4], pose[5]};
    sensors += sensor_yaml_entry(name, (*sensor)->frame_name, camera);
  }
  report_.sensor_pose = "T_base_sensor {xyz: [" + format_number(pose[0]) + ", " +
                        format_number(pose[1]) + ", " + format_number(pose[2]) + "], rpy_deg: [" +
                        format_number(pose[3]) + ", " + format_number(pose[4]) + ", " +
                        format_number(pose[5]) + "]}, " + report_.sensor_pose;

  bool odometry = false;
  for (const Row& row : rows_) odometry = odometry || row.T_world_camera.has_value();
  std::string csv = "frame,t,cloud,depth,color,left,right";
  csv += odometry ? ",x,y,z,qx,qy,qz,qw\n" : "\n";
  const Eigen::Isometry3d T_sensor_base = T_base_sensor.inverse();
  std::optional<Eigen::Isometry3d> T_first_world;
  for (const Row& row : rows_) {
    csv += std::to_string(row.frame) + "," + format_number(row.t) + ",," + row.depth + "," +
           row.color + ",,";
    if (row.T_world_camera) {
      const Eigen::Isometry3d T_world_base = *row.T_world_camera * T_sensor_base;
      if (!T_first_world) T_first_world = T_world_base.inverse();
      csv += csv_pose(*T_first_world * T_world_base);
    } else if (odometry) {
      csv += ",,,,,,,";
    }
    csv += "\n";
  }
  {
    std::ofstream file(path() / "frames.csv");
    file << csv;
    if (!file) throw ConvertError((path() / "frames.csv").string() + ": cannot write");
  }
  {
    std::ofstream file(path() / "sensor.yaml");
    file << "format: lintel-dataset\nversion: 1\ndescription: \"" << description_
         << "\"\nsensors:\n"
         << sensors;
    if (!file) throw ConvertError((path() / "sensor.yaml").string() + ": cannot write");
  }
  partial_.commit();
  if (depth_) report_.mean_valid_fraction = valid_sum_ / report_.written;
  return report_;
}

}  // namespace lintel::groundtruth
