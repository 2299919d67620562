#include "groundtruth/box_truth.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>

#include "groundtruth/eval.hpp"
#include "nodes/io/dataset.hpp"

namespace lintel::groundtruth {
namespace fs = std::filesystem;

namespace {

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

std::string trim(const std::string& text) {
  const auto begin = text.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  return text.substr(begin, text.find_last_not_of(" \t\r") - begin + 1);
}

// Results name an image by its key, by a path relative to the folder given, or by its file
// name; a file name shared by two images finds neither (only the full key does).
void index_images(BoxTruth& truth, const fs::path& given) {
  std::map<std::string, std::set<std::size_t>> owners;
  for (std::size_t i = 0; i < truth.images.size(); ++i) {
    const LabeledImage& image = truth.images[i];
    owners[image.image.lexically_relative(given).generic_string()].insert(i);
    owners[image.image.filename().string()].insert(i);
  }
  for (const auto& [alias, images] : owners)
    if (images.size() == 1 && !alias.empty()) truth.lookup[alias] = *images.begin();
  for (std::size_t i = 0; i < truth.images.size(); ++i) truth.lookup[truth.images[i].key] = i;
}

void read_classes(BoxTruth& truth, const std::optional<fs::path>& file) {
  if (file) {
    truth.classes = read_class_names(*file);
    return;
  }
  truth.warnings.push_back(truth.root.string() +
                           ": no classes.txt found; classes are named by their numbers");
}

}  // namespace

const LabeledImage* BoxTruth::find(const std::string& source) const {
  const auto it = lookup.find(fs::path(source).lexically_normal().generic_string());
  return it == lookup.end() ? nullptr : &images[it->second];
}

bool is_image_file(const fs::path& file) {
  static const std::vector<std::string> extensions = {".png",  ".jpg", ".jpeg", ".bmp",  ".tif",
                                                      ".tiff", ".pgm", ".ppm",  ".webp", ".exr"};
  const std::string ext = lower(file.extension().string());
  return std::find(extensions.begin(), extensions.end(), ext) != extensions.end();
}

std::vector<fs::path> list_images(const fs::path& folder) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.is_regular_file() && is_image_file(entry.path())) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::optional<fs::path> find_label_file(const fs::path& image) {
  fs::path beside = image;
  beside.replace_extension(".txt");
  if (fs::is_regular_file(beside)) return beside;
  const fs::path folder = image.parent_path();
  if (folder.filename() == "images") {
    const fs::path sibling = folder.parent_path() / "labels" / beside.filename();
    if (fs::is_regular_file(sibling)) return sibling;
  }
  return std::nullopt;
}

std::optional<fs::path> find_classes_file(const fs::path& image_folder) {
  for (const fs::path& candidate :
       {image_folder / "classes.txt", image_folder.parent_path() / "classes.txt",
        image_folder.parent_path() / "labels" / "classes.txt"})
    if (fs::is_regular_file(candidate)) return candidate;
  return std::nullopt;
}

std::vector<std::string> read_class_names(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw EvalError(file.string() + ": cannot open the class names file");
  std::vector<std::string> names;
  std::string line;
  while (std::getline(in, line)) names.push_back(trim(line));
  while (!names.empty() && names.back().empty()) names.pop_back();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i].empty())
      throw EvalError(file.string() + ":" + std::to_string(i + 1) + ": empty class name");
  if (names.empty()) throw EvalError(file.string() + ": names no classes");
  return names;
}

std::vector<YoloBox> read_yolo_labels(const fs::path& file, std::size_t class_count) {
  std::ifstream in(file);
  if (!in) throw EvalError(file.string() + ": cannot open the label file");
  std::vector<YoloBox> boxes;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string where = file.string() + ":" + std::to_string(number) + ": ";
    std::istringstream cells(line);
    std::vector<std::string> words;
    for (std::string word; cells >> word;) words.push_back(word);
    if (words.empty()) continue;
    if (words.size() != 5)
      throw EvalError(where + "expected 5 values 'class cx cy w h', found " +
                      std::to_string(words.size()));
    YoloBox box;
    const auto [end, ec] =
        std::from_chars(words[0].data(), words[0].data() + words[0].size(), box.class_id);
    if (ec != std::errc() || end != words[0].data() + words[0].size() || box.class_id < 0)
      throw EvalError(where + "class '" + words[0] + "' is not a class number");
    if (class_count > 0 && static_cast<std::size_t>(box.class_id) >= class_count)
      throw EvalError(where + "class " + words[0] + " is not in classes.txt (" +
                      std::to_string(class_count) + " classes)");
    double* values[4] = {&box.cx, &box.cy, &box.w, &box.h};
    for (int k = 0; k < 4; ++k) {
      const std::string& w = words[k + 1];
      const auto [e, err] = std::from_chars(w.data(), w.data() + w.size(), *values[k]);
      if (err != std::errc() || e != w.data() + w.size() || *values[k] < -1e-6 ||
          *values[k] > 1 + 1e-6)
        throw EvalError(where + "'" + w + "' is not a number in 0..1 (YOLO labels are normalised)");
    }
    boxes.push_back(box);
  }
  return boxes;
}

BoxTruth read_yolo_folder(const fs::path& given) {
  if (!fs::is_directory(given)) throw EvalError(given.string() + ": no such folder");
  fs::path folder = given;
  if (list_images(folder).empty() && fs::is_directory(given / "images")) folder = given / "images";
  BoxTruth truth;
  truth.root = folder;
  read_classes(truth, find_classes_file(folder));
  int labelled = 0, unlabelled = 0;
  for (const fs::path& image : list_images(folder)) {
    LabeledImage entry;
    entry.key = image.filename().string();
    entry.image = image;
    entry.label_file = find_label_file(image);
    if (entry.label_file) {
      entry.boxes = read_yolo_labels(*entry.label_file, truth.classes.size());
      ++labelled;
    } else {
      ++unlabelled;
    }
    truth.images.push_back(std::move(entry));
  }
  if (truth.images.empty()) throw EvalError(folder.string() + ": holds no image files");
  if (labelled == 0)
    throw EvalError(folder.string() +
                    ": no YOLO label files (same-stem .txt beside the images or in ../labels)");
  if (unlabelled > 0)
    truth.warnings.push_back(folder.string() + ": " + std::to_string(unlabelled) +
                             " image(s) have no label file and count as having no objects");
  index_images(truth, given);
  return truth;
}

BoxTruth read_dataset_labels(const fs::path& dataset_folder) {
  io::Dataset dataset;
  try {
    dataset = io::read_dataset(dataset_folder);
  } catch (const io::DatasetError& e) {
    throw EvalError(e.what());
  }
  const fs::path labels = dataset_folder / "labels";
  if (!fs::is_directory(labels))
    throw EvalError(dataset_folder.string() +
                    ": has neither groundtruth.json nor a labels/ folder");
  BoxTruth truth;
  truth.root = dataset_folder;
  read_classes(truth, fs::is_regular_file(labels / "classes.txt")
                          ? std::optional<fs::path>(labels / "classes.txt")
                          : std::nullopt);
  // The labelled camera: color, else the left image of a stereo pair (what lintel sim labels).
  const bool has_color =
      std::any_of(dataset.frames.begin(), dataset.frames.end(),
                  [](const io::DatasetFrame& f) { return !f.file("color").empty(); });
  const std::string camera = has_color ? "color" : "left";
  for (const io::DatasetFrame& frame : dataset.frames) {
    const std::string& color = frame.file(camera);
    if (color.empty()) continue;
    LabeledImage entry;
    entry.key = fs::path(color).lexically_normal().generic_string();
    entry.image = dataset_folder / color;
    entry.frame = frame.frame;
    const fs::path label = labels / (fs::path(color).stem().string() + ".txt");
    if (fs::is_regular_file(label)) {
      entry.label_file = label;
      entry.boxes = read_yolo_labels(label, truth.classes.size());
    }
    truth.images.push_back(std::move(entry));
  }
  if (truth.images.empty())
    throw EvalError((dataset_folder / "frames.csv").string() +
                    ": lists no color (or left) images to score boxes on");
  index_images(truth, dataset_folder);
  return truth;
}

std::pair<int, int> image_size(const fs::path& image) {
  const cv::Mat mat = cv::imread(image.string(), cv::IMREAD_UNCHANGED);
  if (mat.empty()) throw EvalError(image.string() + ": cannot read the image");
  return {mat.cols, mat.rows};
}

}  // namespace lintel::groundtruth
