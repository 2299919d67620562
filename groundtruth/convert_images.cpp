// convert_image_folder: a folder of photos (optionally YOLO-labelled, flat or DoorDetect layout)
// -> dataset folder with a `color` sensor, so image pipelines and `lintel eval` read it like a
// simulated dataset. Labels stay YOLO text files (normalised), renamed with their frame.
#include <opencv2/imgcodecs.hpp>

#include "groundtruth/box_truth.hpp"
#include "groundtruth/convert.hpp"
#include "groundtruth/convert_common.hpp"
#include "groundtruth/convert_writer.hpp"
#include "groundtruth/eval.hpp"

namespace lintel::groundtruth {
namespace fs = std::filesystem;

int convert_image_folder(const std::string& images_dir, const std::string& out_dir,
                         const std::string& intrinsics_yaml) {
  fs::path folder = images_dir;
  if (!fs::is_directory(folder)) throw ConvertError(images_dir + ": no such folder");
  if (list_images(folder).empty() && fs::is_directory(folder / "images"))
    folder = folder / "images";
  const std::vector<fs::path> images = list_images(folder);
  if (images.empty())
    throw ConvertError(folder.string() + ": holds no image files (.png, .jpg, .bmp, .tif, ...)");

  ConvertCamera camera;
  if (!intrinsics_yaml.empty()) camera = read_convert_intrinsics(intrinsics_yaml);
  if (camera.width == 0) {
    const cv::Mat first = cv::imread(images.front().string(), cv::IMREAD_UNCHANGED);
    if (first.empty()) throw ConvertError(images.front().string() + ": cannot read the image");
    camera.width = first.cols;
    camera.height = first.rows;
    if (intrinsics_yaml.empty()) {
      // No calibration: a ~53 deg horizontal field of view and the principal point in the middle.
      camera.fx = camera.fy = camera.width;
      camera.cx = camera.width / 2.0;
      camera.cy = camera.height / 2.0;
    }
  }

  DatasetWriter out(out_dir,
                    "converted from " + folder.generic_string() + " by lintel convert images");
  out.set_color_sensor(camera.frame.empty() ? "camera_color_optical" : camera.frame, camera);
  const std::optional<fs::path> classes = find_classes_file(folder);
  bool any_labels = false;
  try {
    for (std::size_t i = 0; i < images.size(); ++i) {
      const auto frame = static_cast<std::int64_t>(i);
      out.add({frame, 0.0, {}, images[i], std::nullopt});
      const std::optional<fs::path> label = find_label_file(images[i]);
      if (!label) continue;
      // Check the labels now: a bad line should fail the conversion, not a later evaluation.
      read_yolo_labels(*label, classes ? read_class_names(*classes).size() : 0);
      if (!any_labels) fs::create_directories(out.path() / "labels");
      any_labels = true;
      fs::copy_file(*label, out.path() / "labels" / frame_file_name(frame, ".txt"));
    }
    if (any_labels && classes) fs::copy_file(*classes, out.path() / "labels" / "classes.txt");
  } catch (const EvalError& e) {
    throw ConvertError(e.what());
  } catch (const fs::filesystem_error& e) {
    throw ConvertError(std::string("copying into ") + out.path().string() + ": " + e.what());
  }
  return out.commit({}, folder.string()).written;
}

}  // namespace lintel::groundtruth
