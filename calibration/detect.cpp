// Board corner detection with libapriltag 3.3 (apriltag_detector_detect on a grey image).
#include "calibration/detect.hpp"

#include <apriltag/apriltag.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagCircle21h7.h>
#include <apriltag/tagStandard41h12.h>
#include <apriltag/tagStandard52h13.h>

#include <map>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace lintel::calibration {
namespace {

struct Family {
  apriltag_family_t* (*create)();
  void (*destroy)(apriltag_family_t*);
};

Family find_family(const std::string& name) {
  static const std::map<std::string, Family> families = {
      {"tag36h11", {tag36h11_create, tag36h11_destroy}},
      {"tag25h9", {tag25h9_create, tag25h9_destroy}},
      {"tag16h5", {tag16h5_create, tag16h5_destroy}},
      {"tagCircle21h7", {tagCircle21h7_create, tagCircle21h7_destroy}},
      {"tagStandard41h12", {tagStandard41h12_create, tagStandard41h12_destroy}},
      {"tagStandard52h13", {tagStandard52h13_create, tagStandard52h13_destroy}}};
  const auto it = families.find(name);
  if (it == families.end())
    throw CalibrationError("tag family '" + name + "' is not one of tag36h11, tag25h9, tag16h5, "
                           "tagCircle21h7, tagStandard41h12, tagStandard52h13");
  return it->second;
}

// libapriltag's pixel centres are at +0.5 (image_u8 sampling), OpenCV's at 0.
constexpr double kApriltagToOpenCv = -0.5;

}  // namespace

ViewCorners detect_board(const cv::Mat& image, const BoardLayout& board, const DetectorParams& params,
                         const std::string& name) {
  cv::Mat grey;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 4) cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
  else grey = image;
  if (grey.depth() != CV_8U) grey.convertTo(grey, CV_8U);
  if (!grey.isContinuous()) grey = grey.clone();

  const Family family = find_family(params.family.empty() ? board.family : params.family);
  apriltag_family_t* tf = family.create();
  apriltag_detector_t* detector = apriltag_detector_create();
  apriltag_detector_add_family_bits(detector, tf, params.max_hamming);
  detector->quad_decimate = static_cast<float>(params.decimation);
  detector->quad_sigma = static_cast<float>(params.blur);
  detector->nthreads = params.threads;
  detector->refine_edges = params.refine_edges;

  image_u8_t frame{grey.cols, grey.rows, static_cast<int32_t>(grey.step[0]), grey.data};
  zarray_t* detections = apriltag_detector_detect(detector, &frame);

  // Keep the strongest detection per id.
  std::map<int, std::pair<float, std::array<Eigen::Vector2d, 4>>> best;
  for (int i = 0; i < zarray_size(detections); ++i) {
    apriltag_detection_t* det = nullptr;
    zarray_get(detections, i, &det);
    if (!board.contains(det->id) || det->hamming > params.max_hamming) continue;
    std::array<Eigen::Vector2d, 4> corners;
    for (int k = 0; k < 4; ++k)
      corners[k] = {det->p[k][0] + kApriltagToOpenCv, det->p[k][1] + kApriltagToOpenCv};
    bool inside = true;
    for (const auto& c : corners)
      inside = inside && c.x() >= params.border_margin_px && c.y() >= params.border_margin_px &&
               c.x() <= grey.cols - 1 - params.border_margin_px && c.y() <= grey.rows - 1 - params.border_margin_px;
    if (!inside) continue;
    const auto it = best.find(det->id);
    if (it == best.end() || it->second.first < det->decision_margin)
      best[det->id] = {det->decision_margin, corners};
  }
  apriltag_detections_destroy(detections);
  apriltag_detector_destroy(detector);
  family.destroy(tf);

  ViewCorners view;
  view.name = name;
  for (const auto& [id, entry] : best) {
    const auto points = *board.tag_corners(id);
    for (int k = 0; k < 4; ++k) {
      view.pixels.push_back(entry.second[k]);
      view.board_points.push_back(points[k]);
    }
  }
  return view;
}

std::vector<ViewCorners> detect_board_images(const std::vector<std::string>& image_paths,
                                             const BoardLayout& board, const DetectorParams& params) {
  std::vector<ViewCorners> views;
  for (const std::string& path : image_paths) {
    const cv::Mat image = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (image.empty()) throw CalibrationError("cannot read image " + path);
    views.push_back(detect_board(image, board, params, path));
  }
  return views;
}

}  // namespace lintel::calibration
