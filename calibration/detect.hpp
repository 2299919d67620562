// AprilTag detection of board corners (groundtruth::TagDetector over libapriltag 3.3). Corners
// are returned in OpenCV's pixel convention: libapriltag puts pixel centres at +0.5.
#pragma once

#include <string>

#include "calibration/board.hpp"
#include "calibration/types.hpp"

namespace cv {
class Mat;
}

namespace lintel::calibration {

struct DetectorParams {
  std::string family = "tag36h11";  // overridden by the board's family when empty
  double decimation = 1.0;          // quad_decimate
  double blur = 0.0;                // quad_sigma
  int threads = 1;
  bool refine_edges = true;
  bool subpixel = false;  // sub-pixel border edges (groundtruth/tag_subpixel.hpp)
  int max_hamming = 1;    // bits corrected; decisions with more are dropped
  // Tags with a corner closer than this to the image edge are dropped (their quads are cut).
  double border_margin_px = 4.0;
};

// Corners of every board tag found in `image` (grey or colour). Tags not on the board are
// ignored; a tag seen twice keeps the detection with the higher decision margin.
ViewCorners detect_board(const cv::Mat& image, const BoardLayout& board,
                         const DetectorParams& params, const std::string& name);

// Reads and detects every image; throws CalibrationError for an unreadable image.
std::vector<ViewCorners> detect_board_images(const std::vector<std::string>& image_paths,
                                             const BoardLayout& board,
                                             const DetectorParams& params);

}  // namespace lintel::calibration
