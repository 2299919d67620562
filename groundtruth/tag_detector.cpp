#include "groundtruth/tag_detector.hpp"

#include "groundtruth/tag_subpixel.hpp"

#include <apriltag/apriltag.h>
#include <apriltag/apriltag_pose.h>
#include <apriltag/common/image_u8.h>
#include <apriltag/common/matd.h>
#include <apriltag/common/zarray.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h10.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagCircle21h7.h>
#include <apriltag/tagCircle49h12.h>
#include <apriltag/tagCustom48h12.h>
#include <apriltag/tagStandard41h12.h>
#include <apriltag/tagStandard52h13.h>

#include <cmath>
#include <cstdlib>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace lintel::groundtruth {
namespace {

struct FamilyFunctions {
  const char* name;
  apriltag_family_t* (*create)();
  void (*destroy)(apriltag_family_t*);
};

constexpr FamilyFunctions kFamilies[] = {
    {"tag36h11", tag36h11_create, tag36h11_destroy},
    {"tagStandard41h12", tagStandard41h12_create, tagStandard41h12_destroy},
    {"tag25h9", tag25h9_create, tag25h9_destroy},
    {"tag16h5", tag16h5_create, tag16h5_destroy},
    {"tagCircle21h7", tagCircle21h7_create, tagCircle21h7_destroy},
    {"tagStandard52h13", tagStandard52h13_create, tagStandard52h13_destroy},
    {"tag36h10", tag36h10_create, tag36h10_destroy},
    {"tagCircle49h12", tagCircle49h12_create, tagCircle49h12_destroy},
    {"tagCustom48h12", tagCustom48h12_create, tagCustom48h12_destroy},
};

const FamilyFunctions& family_functions(const std::string& name) {
  for (const auto& f : kFamilies)
    if (name == f.name) return f;
  std::string known;
  for (const auto& f : kFamilies) {
    if (!known.empty()) known += ", ";
    known += f.name;
  }
  throw TagError("unknown AprilTag family '" + name + "'; known: " + known);
}

// libapriltag's matd_* functions are not exported by the Debian build; a matd_t is one
// calloc'd block (header + data), so it is created and freed here the same way.
matd_t* new_matd(unsigned rows, unsigned cols) {
  auto* m = static_cast<matd_t*>(std::calloc(1, sizeof(matd_t) + sizeof(double) * rows * cols));
  m->nrows = rows;
  m->ncols = cols;
  return m;
}

Eigen::Matrix3d to_matrix3(const matd_t* m) {
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = m->data[i * 3 + j];
  return r;
}

double rms_error(const Eigen::Isometry3d& T_camera_tag, double size_m,
                 const std::array<Eigen::Vector2d, 4>& ideal, const TagCamera& camera) {
  const auto object = tag_object_corners(size_m);
  double sum = 0;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d p = T_camera_tag * object[static_cast<std::size_t>(i)];
    const Eigen::Vector2d q(camera.fx * p.x() / p.z() + camera.cx,
                            camera.fy * p.y() / p.z() + camera.cy);
    sum += (q - ideal[static_cast<std::size_t>(i)]).squaredNorm();
  }
  return std::sqrt(sum / 4);
}

}  // namespace

std::array<Eigen::Vector2d, 4> TagDetection::raw_corners() const {
  std::array<Eigen::Vector2d, 4> raw;
  for (std::size_t i = 0; i < 4; ++i) raw[i] = corners[i] + Eigen::Vector2d(0.5, 0.5);
  return raw;
}

const std::vector<std::string>& tag_families() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& f : kFamilies) n.emplace_back(f.name);
    return n;
  }();
  return names;
}

struct TagDetector::Impl {
  const FamilyFunctions* functions = nullptr;
  apriltag_family_t* family = nullptr;
  apriltag_detector_t* detector = nullptr;
};

TagDetector::TagDetector(const TagDetectorParams& params)
    : params_(params), impl_(std::make_unique<Impl>()) {
  if (params.decimation < 1.0) throw TagError("tag detector: decimation must be >= 1");
  if (params.threads < 1) throw TagError("tag detector: threads must be >= 1");
  if (params.max_hamming < 0 || params.max_hamming > 3)
    throw TagError("tag detector: max_hamming must be 0-3");
  impl_->functions = &family_functions(params.family);
  impl_->family = impl_->functions->create();
  impl_->detector = apriltag_detector_create();
  apriltag_detector_add_family_bits(impl_->detector, impl_->family, params.max_hamming);
  impl_->detector->quad_decimate = static_cast<float>(params.decimation);
  impl_->detector->quad_sigma = static_cast<float>(params.blur);
  impl_->detector->nthreads = params.threads;
  impl_->detector->refine_edges = params.refine_edges;
}

TagDetector::~TagDetector() {
  if (impl_->detector != nullptr) apriltag_detector_destroy(impl_->detector);
  if (impl_->family != nullptr) impl_->functions->destroy(impl_->family);
}

std::vector<TagDetection> TagDetector::detect(const GrayView& image) const {
  if (image.data == nullptr || image.width <= 0 || image.height <= 0 || image.stride < image.width)
    throw TagError("tag detector: empty or malformed image");
  image_u8_t im{image.width, image.height, image.stride, const_cast<std::uint8_t*>(image.data)};
  zarray_t* found = apriltag_detector_detect(impl_->detector, &im);
  std::vector<TagDetection> out;
  out.reserve(static_cast<std::size_t>(zarray_size(found)));
  for (int i = 0; i < zarray_size(found); ++i) {
    apriltag_detection_t* det = nullptr;
    zarray_get(found, i, &det);
    TagDetection d;
    d.id = det->id;
    d.family = params_.family;
    d.hamming = det->hamming;
    d.decision_margin = det->decision_margin;
    for (std::size_t k = 0; k < 4; ++k)
      d.corners[k] = Eigen::Vector2d(det->p[k][0] - 0.5, det->p[k][1] - 0.5);
    d.center = Eigen::Vector2d(det->c[0] - 0.5, det->c[1] - 0.5);
    if (params_.subpixel)
      refine_tag_corners(image, d.corners, det->family->width_at_border, params_.srgb);
    out.push_back(d);
  }
  apriltag_detections_destroy(found);
  return out;
}

std::array<Eigen::Vector3d, 4> tag_object_corners(double size_m) {
  const double h = size_m / 2;
  return {Eigen::Vector3d(-h, h, 0), Eigen::Vector3d(h, h, 0), Eigen::Vector3d(h, -h, 0),
          Eigen::Vector3d(-h, -h, 0)};
}

std::array<Eigen::Vector2d, 4> undistort_corners(const std::array<Eigen::Vector2d, 4>& corners,
                                                 const TagCamera& camera) {
  bool any = false;
  for (const double k : camera.distortion) any = any || k != 0.0;
  if (!any) return corners;
  std::vector<cv::Point2d> in, out;
  for (const auto& c : corners) in.emplace_back(c.x(), c.y());
  const cv::Matx33d K(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  cv::undistortPoints(in, out, K, camera.distortion, cv::noArray(), K,
                      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 50, 1e-10));
  std::array<Eigen::Vector2d, 4> result;
  for (std::size_t i = 0; i < 4; ++i) result[i] = Eigen::Vector2d(out[i].x, out[i].y);
  return result;
}

Eigen::Vector2d project_point(const TagCamera& camera, const Eigen::Vector3d& p) {
  const double x = p.x() / p.z(), y = p.y() / p.z();
  if (camera.distortion.empty()) return {camera.fx * x + camera.cx, camera.fy * y + camera.cy};
  std::vector<cv::Point3d> object{{x, y, 1.0}};
  std::vector<cv::Point2d> image;
  const cv::Matx33d K(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  cv::projectPoints(object, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, camera.distortion, image);
  return {image[0].x, image[0].y};
}

std::optional<TagPose> estimate_pose(const TagDetection& detection, double size_m,
                                     const TagCamera& camera) {
  if (!(size_m > 0)) throw TagError("tag pose: size must be > 0");
  const auto ideal = undistort_corners(detection.corners, camera);

  // A detection for estimate_tag_pose in libapriltag's own convention (+0.5 px), with the
  // homography rebuilt from the undistorted corners: H maps the ideal corners (-1, 1), (1, 1),
  // (1, -1), (-1, -1) to p[0..3].
  std::vector<cv::Point2f> from{{-1, 1}, {1, 1}, {1, -1}, {-1, -1}}, to;
  for (const auto& c : ideal)
    to.emplace_back(static_cast<float>(c.x() + 0.5), static_cast<float>(c.y() + 0.5));
  const cv::Mat H = cv::getPerspectiveTransform(from, to);
  apriltag_detection_t det{};
  det.id = detection.id;
  det.H = new_matd(3, 3);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) det.H->data[i * 3 + j] = H.at<double>(i, j);
  for (std::size_t k = 0; k < 4; ++k) {
    det.p[k][0] = ideal[k].x() + 0.5;
    det.p[k][1] = ideal[k].y() + 0.5;
  }
  apriltag_detection_info_t info{&det,      size_m,          camera.fx,
                                 camera.fy, camera.cx + 0.5, camera.cy + 0.5};
  apriltag_pose_t pose{nullptr, nullptr};
  estimate_tag_pose(&info, &pose);
  std::free(det.H);

  TagPose result;
  bool proper = pose.R != nullptr && pose.t != nullptr;
  if (proper) {
    const Eigen::Matrix3d R = to_matrix3(pose.R);
    const Eigen::Vector3d t(pose.t->data[0], pose.t->data[1], pose.t->data[2]);
    proper = R.determinant() > 0.5 && t.z() > 0 && R.allFinite() && t.allFinite();
    result.T_camera_tag.linear() = R;
    result.T_camera_tag.translation() = t;
  }
  std::free(pose.R);
  std::free(pose.t);

  if (!proper) {  // det(R) = -1 (a reflection) or no pose: IPPE for planar squares instead
    std::vector<cv::Point3d> object;
    for (const auto& c : tag_object_corners(size_m)) object.emplace_back(c.x(), c.y(), c.z());
    std::vector<cv::Point2d> image;
    for (const auto& c : ideal) image.emplace_back(c.x(), c.y());
    const cv::Matx33d K(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
    cv::Vec3d rvec, tvec;
    if (!cv::solvePnP(object, image, K, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_IPPE_SQUARE))
      return std::nullopt;
    cv::Matx33d R;
    cv::Rodrigues(rvec, R);
    Eigen::Matrix3d Re;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) Re(i, j) = R(i, j);
    result.T_camera_tag.linear() = Re;
    result.T_camera_tag.translation() = Eigen::Vector3d(tvec[0], tvec[1], tvec[2]);
    result.from_fallback = true;
    if (tvec[2] <= 0) return std::nullopt;
  }
  result.reprojection_rms_px = rms_error(result.T_camera_tag, size_m, ideal, camera);
  return result;
}

}  // namespace lintel::groundtruth
