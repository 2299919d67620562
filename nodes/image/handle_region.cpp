#include "nodes/image/handle_region.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace lintel::image {
namespace {

// x of the (extended) segment at row y.
double x_at(const Segment2D& s, double y) {
  const double dy = s.b.y() - s.a.y();
  if (std::abs(dy) < 1e-9) return 0.5 * (s.a.x() + s.b.x());
  return s.a.x() + (s.b.x() - s.a.x()) * (y - s.a.y()) / dy;
}

// Door coordinates of pixel (x, y): u 0 at the left edge, 1 at the right; v 0 at the bottom,
// 1 at the top of the detected edges (interpolated across the door).
struct DoorFrame2D {
  const DoorCandidate2D& door;
  void uv(double x, double y, double& u, double& v) const {
    const double xl = x_at(door.left, y), xr = x_at(door.right, y);
    u = xr - xl > 1e-9 ? (x - xl) / (xr - xl) : -1.0;
    const double bottom = door.left.b.y() + u * (door.right.b.y() - door.left.b.y());
    const double top = door.left.a.y() + u * (door.right.a.y() - door.left.a.y());
    v = bottom - top > 1e-9 ? (bottom - y) / (bottom - top) : -1.0;
  }
};

struct Candidate {
  HandleBlob blob;
  int bottom = 0;
};

}  // namespace

std::optional<HandleBlob> find_handle_blob(const cv::Mat& image, const DoorCandidate2D& door,
                                           const HandleOptions& options) {
  const std::vector<cv::Point> polygon = {
      cv::Point(cvRound(door.left.a.x()), cvRound(door.left.a.y())),
      cv::Point(cvRound(door.right.a.x()), cvRound(door.right.a.y())),
      cv::Point(cvRound(door.right.b.x()), cvRound(door.right.b.y())),
      cv::Point(cvRound(door.left.b.x()), cvRound(door.left.b.y()))};
  const cv::Rect roi = cv::boundingRect(polygon) & cv::Rect(0, 0, image.cols, image.rows);
  if (roi.width < 8 || roi.height < 8) return std::nullopt;
  const cv::Mat pixels = image(roi);
  cv::Mat region = cv::Mat::zeros(roi.size(), CV_8UC1);
  std::vector<cv::Point> shifted;
  for (const cv::Point& p : polygon) shifted.push_back(p - roi.tl());
  cv::fillConvexPoly(region, shifted, cv::Scalar(255));
  const int region_area = cv::countNonZero(region);
  if (region_area < 64) return std::nullopt;

  // Poster D: μ and σ of the door region, door surface = pixels within μ ± kσ (per channel).
  cv::Scalar mean, stddev;
  cv::meanStdDev(pixels, mean, stddev, region);
  cv::Scalar low, high;
  for (int c = 0; c < 4; ++c) {
    const double band = options.sigma_k * std::max(stddev[c], options.min_sigma);
    low[c] = mean[c] - band;
    high[c] = mean[c] + band;
  }
  cv::Mat surface;
  cv::inRange(pixels, low, high, surface);
  surface &= region;
  // Texture speckle is door too: close small gaps (a kernel ~1 % of the door width).
  const int kernel = std::max(3, (roi.width / 100) | 1);
  cv::morphologyEx(surface, surface, cv::MORPH_CLOSE,
                   cv::getStructuringElement(cv::MORPH_RECT, cv::Size(kernel, kernel)));
  // The grown region: the largest connected piece of surface.
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(surface, labels, stats, centroids, 8, CV_32S);
  if (count < 2) return std::nullopt;
  int grown = 1;
  for (int l = 2; l < count; ++l)
    if (stats.at<int>(l, cv::CC_STAT_AREA) > stats.at<int>(grown, cv::CC_STAT_AREA)) grown = l;
  if (stats.at<int>(grown, cv::CC_STAT_AREA) < region_area / 4) return std::nullopt;

  // Not door, within the latch-side search band.
  const DoorFrame2D frame{door};
  const bool search_left = options.hinge_side != "left";  // latch on the image's left
  const bool search_right = options.hinge_side != "right";
  cv::Mat search = cv::Mat::zeros(roi.size(), CV_8UC1);
  const double m = options.edge_margin_frac, inner = options.latch_inner_frac;
  for (int y = 0; y < roi.height; ++y) {
    const std::int32_t* label_row = labels.ptr<std::int32_t>(y);
    const std::uint8_t* region_row = region.ptr<std::uint8_t>(y);
    std::uint8_t* out = search.ptr<std::uint8_t>(y);
    for (int x = 0; x < roi.width; ++x) {
      if (!region_row[x] || label_row[x] == grown) continue;
      double u = 0, v = 0;
      frame.uv(x + roi.x, y + roi.y, u, v);
      if (v <= options.band_bottom_frac || v >= options.band_top_frac) continue;
      const bool left_side = u > m && u < inner, right_side = u < 1 - m && u > 1 - inner;
      if ((search_left && left_side) || (search_right && right_side)) out[x] = 255;
    }
  }
  const int blobs = cv::connectedComponentsWithStats(search, labels, stats, centroids, 8, CV_32S);
  const double min_area = options.min_area_frac * region_area;
  const double max_area = options.max_area_frac * region_area;
  std::optional<Candidate> best[2];  // [left, right]
  for (int l = 1; l < blobs; ++l) {
    const int area = stats.at<int>(l, cv::CC_STAT_AREA);
    if (area < min_area || area > max_area || area < 4) continue;
    const cv::Rect box(stats.at<int>(l, cv::CC_STAT_LEFT), stats.at<int>(l, cv::CC_STAT_TOP),
                       stats.at<int>(l, cv::CC_STAT_WIDTH), stats.at<int>(l, cv::CC_STAT_HEIGHT));
    // Touching the band's top or bottom: a long vertical structure, not a handle.
    double u = 0, v_top = 0, v_bottom = 0;
    frame.uv(box.x + roi.x + box.width / 2.0, box.y + roi.y, u, v_top);
    frame.uv(box.x + roi.x + box.width / 2.0, box.y + roi.y + box.height, u, v_bottom);
    const double band_step = 2.0 / std::max(1, roi.height);
    if (v_top >= options.band_top_frac - band_step ||
        v_bottom <= options.band_bottom_frac + band_step)
      continue;
    Candidate candidate;
    candidate.blob.box = box + roi.tl();
    candidate.blob.centroid =
        cv::Point2d(centroids.at<double>(l, 0) + roi.x, centroids.at<double>(l, 1) + roi.y);
    candidate.blob.area = area;
    candidate.blob.mask = (labels(box) == l);
    const cv::Scalar blob_mean = cv::mean(pixels(box), candidate.blob.mask);
    double contrast = 0;
    for (int c = 0; c < pixels.channels(); ++c)
      contrast = std::max(
          contrast, std::abs(blob_mean[c] - mean[c]) / std::max(stddev[c], options.min_sigma));
    candidate.blob.score = std::min(1.0, contrast / 3.0);
    double centre_u = 0, centre_v = 0;
    frame.uv(candidate.blob.centroid.x, candidate.blob.centroid.y, centre_u, centre_v);
    candidate.blob.on_right = centre_u > 0.5;
    candidate.bottom = box.y + box.height;
    std::optional<Candidate>& side = best[candidate.blob.on_right ? 1 : 0];
    // Poster: the first non-door region counting from the bottom.
    if (!side || candidate.bottom > side->bottom) side = std::move(candidate);
  }
  if (best[0] && best[1]) {
    // Both sides searched (hinge unknown): the clearer colour contrast wins.
    return best[0]->blob.score >= best[1]->blob.score ? best[0]->blob : best[1]->blob;
  }
  if (best[0]) return best[0]->blob;
  if (best[1]) return best[1]->blob;
  return std::nullopt;
}

std::optional<Eigen::Vector3d> handle_position(const HandleBlob& blob, const cv::Mat& points,
                                               const Camera& camera, const Door* door) {
  std::optional<Eigen::Vector3d> plane_point, plane_normal;  // camera frame, normal to camera
  const Eigen::Isometry3d T_camera_base = camera.T_base_camera.inverse();
  if (door) {
    plane_point = T_camera_base * door->center;
    plane_normal = T_camera_base.linear() * door->normal;
    if (plane_normal->dot(*plane_point) > 0) *plane_normal = -*plane_normal;
  }
  // The image places the handle (the box centre: a lever's middle lies between its rose and
  // its tip); stereo gives its depth. A handle stands proud of its leaf, so with the door known
  // only points 1-12 cm in front of the leaf count (the rest is leaf seen through the blob).
  const Eigen::Vector3d ray =
      back_project(camera,
                   Eigen::Vector2d(blob.box.x + blob.box.width / 2.0 - 0.5,
                                   blob.box.y + blob.box.height / 2.0 - 0.5),
                   1.0);
  if (!points.empty() && points.type() == CV_32FC3) {
    std::vector<float> depths;
    for (int y = 0; y < blob.box.height; ++y) {
      for (int x = 0; x < blob.box.width; ++x) {
        if (blob.mask.at<std::uint8_t>(y, x) == 0) continue;
        const cv::Vec3f p = points.at<cv::Vec3f>(blob.box.y + y, blob.box.x + x);
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) continue;
        if (plane_point) {
          const double proud = plane_normal->dot(Eigen::Vector3d(p[0], p[1], p[2]) - *plane_point);
          if (proud < 0.01 || proud > 0.12) continue;
        }
        depths.push_back(p[2]);
      }
    }
    if (depths.size() >= 5) {
      std::nth_element(depths.begin(),
                       depths.begin() + static_cast<std::ptrdiff_t>(depths.size() / 2),
                       depths.end());
      return camera.T_base_camera *
             Eigen::Vector3d(ray * static_cast<double>(depths[depths.size() / 2]));
    }
  }
  // No stereo depth on the handle (a thin lever is often unmatched): the ray meets the leaf.
  if (!plane_point) return std::nullopt;
  const double along = plane_normal->dot(ray);
  if (std::abs(along) < 1e-6) return std::nullopt;
  const double depth = plane_normal->dot(*plane_point) / along;
  if (depth <= 0) return std::nullopt;
  return camera.T_base_camera * Eigen::Vector3d(ray * depth);
}

Eigen::Vector3d handle_axis(const HandleBlob& blob, const Door* door) {
  const Eigen::Vector3d normal = door ? door->normal : Eigen::Vector3d::UnitX();
  if (blob.box.width < 1.8 * blob.box.height) return normal;  // knob: along the normal
  Eigen::Vector3d along = Eigen::Vector3d::UnitZ().cross(normal);
  if (along.norm() < 1e-9) return Eigen::Vector3d::UnitY();
  return along.normalized();
}

}  // namespace lintel::image
