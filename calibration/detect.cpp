// Board corner detection: groundtruth::TagDetector (libapriltag 3.3, OpenCV pixel convention),
// filtered to the board's ids and away from the image border.
#include "calibration/detect.hpp"

#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "groundtruth/tag_detector.hpp"

namespace lintel::calibration {

ViewCorners detect_board(const cv::Mat& image, const BoardLayout& board,
                         const DetectorParams& params, const std::string& name) {
  cv::Mat grey;
  if (image.channels() == 3)
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 4)
    cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
  else
    grey = image;
  if (grey.depth() != CV_8U) grey.convertTo(grey, CV_8U);
  if (!grey.isContinuous()) grey = grey.clone();

  groundtruth::TagDetectorParams tag_params;
  tag_params.family = params.family.empty() ? board.family : params.family;
  tag_params.decimation = params.decimation;
  tag_params.blur = params.blur;
  tag_params.threads = params.threads;
  tag_params.refine_edges = params.refine_edges;
  tag_params.max_hamming = params.max_hamming;
  tag_params.subpixel = params.subpixel;
  std::vector<groundtruth::TagDetection> detections;
  try {
    const groundtruth::TagDetector detector(tag_params);
    detections = detector.detect({grey.data, grey.cols, grey.rows, static_cast<int>(grey.step[0])});
  } catch (const groundtruth::TagError& e) {
    throw CalibrationError(e.what());
  }

  // Keep the strongest detection per id; corners are in the OpenCV convention already.
  std::map<int, std::pair<double, std::array<Eigen::Vector2d, 4>>> best;
  for (const groundtruth::TagDetection& det : detections) {
    if (!board.contains(det.id)) continue;
    bool inside = true;
    for (const auto& c : det.corners)
      inside = inside && c.x() >= params.border_margin_px && c.y() >= params.border_margin_px &&
               c.x() <= grey.cols - 1 - params.border_margin_px &&
               c.y() <= grey.rows - 1 - params.border_margin_px;
    if (!inside) continue;
    const auto it = best.find(det.id);
    if (it == best.end() || it->second.first < det.decision_margin)
      best[det.id] = {det.decision_margin, det.corners};
  }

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
                                             const BoardLayout& board,
                                             const DetectorParams& params) {
  std::vector<ViewCorners> views;
  for (const std::string& path : image_paths) {
    const cv::Mat image = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (image.empty()) throw CalibrationError("cannot read image " + path);
    views.push_back(detect_board(image, board, params, path));
  }
  return views;
}

}  // namespace lintel::calibration
