// 2D box ground truth from YOLO label files (one line `class cx cy w h`, normalised to the
// image size; an empty file means no object; classes.txt names class 0, 1, ...), in the
// layouts the project meets:
//   flat        folder/a.jpg + folder/a.txt (+ folder/classes.txt)
//   DoorDetect  root/images/a.jpg + root/labels/a.txt + root/classes.txt (gt = root or root/images)
//   dataset     frames.csv color files (else left) + labels/<stem>.txt + labels/classes.txt
//               (convert_image_folder, lintel sim)
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace lintel::groundtruth {

struct YoloBox {
  int class_id = 0;
  double cx = 0, cy = 0, w = 0, h = 0;  // normalised 0..1
};

struct LabeledImage {
  std::string key;                                  // name relative to the image folder / dataset
  std::filesystem::path image;                      // full path
  std::optional<std::filesystem::path> label_file;  // nullopt: no label file (no objects)
  std::vector<YoloBox> boxes;
  std::int64_t frame = -1;  // dataset frame number; -1 for image folders
};

struct BoxTruth {
  std::filesystem::path root;
  std::vector<std::string> classes;  // index = class id
  std::vector<LabeledImage> images;  // in name / frame order
  std::vector<std::string> warnings;

  // The image a results `source` names: its key, a path relative to `root`, or a unique
  // file name. nullptr when none.
  const LabeledImage* find(const std::string& source) const;
  std::map<std::string, std::size_t> lookup;  // alias -> index in images
};

bool is_image_file(const std::filesystem::path& file);
// Image files of a folder (not recursive), sorted by name.
std::vector<std::filesystem::path> list_images(const std::filesystem::path& folder);

// The YOLO label file of an image: same stem beside it, or in ../labels when the image sits
// in a folder named `images`. nullopt when there is none.
std::optional<std::filesystem::path> find_label_file(const std::filesystem::path& image);
// classes.txt for images in `image_folder`: beside them, in the parent, or in ../labels.
std::optional<std::filesystem::path> find_classes_file(const std::filesystem::path& image_folder);

// Strict readers; throw EvalError "file:line: ...".
std::vector<YoloBox> read_yolo_labels(const std::filesystem::path& file, std::size_t class_count);
std::vector<std::string> read_class_names(const std::filesystem::path& file);

// An image folder (flat or DoorDetect layout). Throws EvalError when no label file is found.
BoxTruth read_yolo_folder(const std::filesystem::path& folder);
// A dataset folder with labels/ (what convert_image_folder writes).
BoxTruth read_dataset_labels(const std::filesystem::path& dataset_folder);

// Image size in pixels (reads the image with OpenCV); throws EvalError when unreadable.
std::pair<int, int> image_size(const std::filesystem::path& image);

}  // namespace lintel::groundtruth
