// Reading the calibration config and its inputs (see config.hpp).
#include "calibration/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "calibration/robot_poses.hpp"

namespace lintel::calibration {
namespace fs = std::filesystem;
namespace {

void check_keys(const YAML::Node& node, const std::set<std::string>& known,
                const std::string& where) {
  for (const auto& entry : node) {
    const auto key = entry.first.as<std::string>();
    if (known.count(key)) continue;
    std::string list;
    for (const auto& k : known) {
      if (!list.empty()) list += ", ";
      list += k;
    }
    throw CalibrationError(where + ": unknown key '" + key + "' (known: " + list + ")");
  }
}

std::string resolve(const fs::path& base, const std::string& path) {
  if (path.empty() || fs::path(path).is_absolute()) return path;
  return (base / path).lexically_normal().string();
}

CameraIntrinsics parse_intrinsics(const YAML::Node& node, const YAML::Node& distortion) {
  CameraIntrinsics K;
  K.fx = node["fx"].as<double>();
  K.fy = node["fy"].as<double>();
  K.cx = node["cx"].as<double>();
  K.cy = node["cy"].as<double>();
  K.width = node["width"].as<int>();
  K.height = node["height"].as<int>();
  if (distortion) {
    const auto d = distortion.as<std::vector<double>>();
    if (d.size() > 5)
      throw CalibrationError("distortion has more than 5 coefficients (k1 k2 p1 p2 k3)");
    std::copy(d.begin(), d.end(), K.distortion.begin());
  }
  return K;
}

void parse_solver(const YAML::Node& node, SolverOptions& s, const std::string& where) {
  check_keys(
      node,
      {"initial_method", "refine_intrinsics", "robot_rotation_sigma_deg",
       "robot_translation_sigma_mm", "pixel_sigma", "loss", "loss_scale_px", "outlier_view_factor",
       "outlier_correction_sigmas", "drop_outlier_views", "max_iterations", "min_axis_spread_deg"},
      where + ": solver");
  if (node["initial_method"]) {
    const auto method = node["initial_method"].as<std::string>();
    s.best_initial = method == "best";
    if (!s.best_initial) s.initial_method = parse_method(method);
  }
  if (node["refine_intrinsics"]) s.refine_intrinsics = node["refine_intrinsics"].as<bool>();
  if (node["robot_rotation_sigma_deg"])
    s.robot_rotation_sigma_deg = node["robot_rotation_sigma_deg"].as<double>();
  if (node["robot_translation_sigma_mm"])
    s.robot_translation_sigma_mm = node["robot_translation_sigma_mm"].as<double>();
  if (node["pixel_sigma"]) s.pixel_sigma = node["pixel_sigma"].as<double>();
  if (node["loss"]) s.loss = parse_loss(node["loss"].as<std::string>());
  if (node["loss_scale_px"]) s.loss_scale_px = node["loss_scale_px"].as<double>();
  if (node["outlier_view_factor"]) s.outlier_view_factor = node["outlier_view_factor"].as<double>();
  if (node["outlier_correction_sigmas"])
    s.outlier_correction_sigmas = node["outlier_correction_sigmas"].as<double>();
  if (node["drop_outlier_views"]) s.drop_outlier_views = node["drop_outlier_views"].as<bool>();
  if (node["max_iterations"]) s.max_iterations = node["max_iterations"].as<int>();
  if (node["min_axis_spread_deg"]) s.min_axis_spread_deg = node["min_axis_spread_deg"].as<double>();
  if (s.robot_rotation_sigma_deg < 0 || s.robot_translation_sigma_mm < 0 || s.pixel_sigma < 0 ||
      s.loss_scale_px <= 0)
    throw CalibrationError(
        where + ": solver sigmas must not be negative and loss_scale_px must be positive");
}

}  // namespace

CalibrationConfig load_config(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw CalibrationError("cannot read config " + path + ": " + e.what());
  }
  const fs::path base = fs::path(path).parent_path();
  CalibrationConfig config;
  try {
    check_keys(root,
               {"board", "dataset", "camera", "images", "corners", "robot_poses", "intrinsics",
                "mode", "output", "detector", "solver"},
               path);
    if (!root["board"])
      throw CalibrationError(path + ": missing `board` (a layout file or mapping)");
    if (root["board"].IsMap())
      config.board = parse_board_yaml(YAML::Dump(root["board"]), path + ": board");
    else
      config.board = load_board_yaml(resolve(base, root["board"].as<std::string>()));
    if (root["dataset"]) config.dataset = resolve(base, root["dataset"].as<std::string>());
    if (root["camera"]) config.camera = root["camera"].as<std::string>();
    if (root["images"]) config.images = resolve(base, root["images"].as<std::string>());
    if (root["corners"]) config.corners = resolve(base, root["corners"].as<std::string>());
    if (root["robot_poses"])
      config.robot_poses = resolve(base, root["robot_poses"].as<std::string>());
    if (root["intrinsics"]) {
      config.intrinsics = parse_intrinsics(root["intrinsics"], root["intrinsics"]["distortion"]);
      config.has_intrinsics = true;
    }
    if (root["mode"]) config.mode = parse_mode(root["mode"].as<std::string>());
    if (!root["output"])
      throw CalibrationError(path + ": missing `output` (the result YAML to write)");
    config.output = resolve(base, root["output"].as<std::string>());
    if (const YAML::Node d = root["detector"]) {
      check_keys(d,
                 {"family", "decimation", "blur", "threads", "refine_edges", "max_hamming",
                  "border_margin_px", "subpixel"},
                 path + ": detector");
      if (d["family"]) config.detector.family = d["family"].as<std::string>();
      if (d["decimation"]) config.detector.decimation = d["decimation"].as<double>();
      if (d["blur"]) config.detector.blur = d["blur"].as<double>();
      if (d["threads"]) config.detector.threads = d["threads"].as<int>();
      if (d["refine_edges"]) config.detector.refine_edges = d["refine_edges"].as<bool>();
      if (d["subpixel"]) config.detector.subpixel = d["subpixel"].as<bool>();
      if (d["border_margin_px"])
        config.detector.border_margin_px = d["border_margin_px"].as<double>();
      if (d["max_hamming"]) config.detector.max_hamming = d["max_hamming"].as<int>();
    }
    if (root["solver"]) parse_solver(root["solver"], config.solver, path);
  } catch (const YAML::Exception& e) {
    throw CalibrationError(path + ": " + e.what());
  }
  if (config.detector.family.empty() || config.detector.family == "tag36h11")
    config.detector.family = config.board.family;
  const int sources = !config.dataset.empty() + !config.images.empty() + !config.corners.empty();
  if (sources == 0) throw CalibrationError(path + ": give one of `dataset`, `images` or `corners`");
  if (!config.images.empty() && !config.corners.empty())
    throw CalibrationError(path + ": give `images` or `corners`, not both");
  if (config.dataset.empty() && !config.has_intrinsics)
    throw CalibrationError(path + ": `intrinsics` are required without a `dataset`");
  if (config.dataset.empty() && config.robot_poses.empty())
    throw CalibrationError(path + ": `robot_poses` is required without a `dataset`");
  return config;
}

CameraIntrinsics load_dataset_intrinsics(const std::string& dataset, const std::string& camera) {
  const std::string file = (fs::path(dataset) / "sensor.yaml").string();
  try {
    const YAML::Node sensor = YAML::LoadFile(file)["sensors"][camera];
    if (!sensor || !sensor["intrinsics"])
      throw CalibrationError(file + ": no sensor '" + camera + "' with intrinsics");
    return parse_intrinsics(sensor["intrinsics"], sensor["distortion"]);
  } catch (const YAML::Exception& e) {
    throw CalibrationError(file + ": " + e.what());
  }
}

std::vector<ViewCorners> load_corners_yaml(const std::string& path, const BoardLayout& board) {
  std::vector<ViewCorners> views;
  try {
    const YAML::Node list = YAML::LoadFile(path)["views"];
    if (!list || !list.IsSequence()) throw CalibrationError(path + ": expected `views: [...]`");
    for (std::size_t i = 0; i < list.size(); ++i) {
      ViewCorners view;
      view.name = list[i]["name"] ? list[i]["name"].as<std::string>() : "view " + std::to_string(i);
      for (const YAML::Node& tag : list[i]["corners"]) {
        const int id = tag["id"].as<int>();
        const auto corners = board.tag_corners(id);
        if (!corners)
          throw CalibrationError(path + ": view " + view.name + ": tag " + std::to_string(id) +
                                 " is not on the board");
        const auto pixels = tag["pixels"].as<std::vector<std::vector<double>>>();
        if (pixels.size() != 4)
          throw CalibrationError(path + ": tag " + std::to_string(id) + " needs 4 pixels");
        for (int k = 0; k < 4; ++k) {
          if (pixels[k].size() != 2) throw CalibrationError(path + ": a pixel is [u, v]");
          view.pixels.emplace_back(pixels[k][0], pixels[k][1]);
          view.board_points.push_back((*corners)[k]);
        }
      }
      views.push_back(std::move(view));
    }
  } catch (const YAML::Exception& e) {
    throw CalibrationError(path + ": " + e.what());
  }
  return views;
}

std::vector<std::string> list_images(const std::string& folder) {
  if (!fs::is_directory(folder))
    throw CalibrationError("image folder " + folder + " does not exist");
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(folder)) {
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tif" ||
        ext == ".tiff")
      files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw CalibrationError("image folder " + folder + " holds no images");
  return files;
}

CalibrationInput load_input(const CalibrationConfig& config, const Progress& progress) {
  CalibrationInput input;
  input.mode = config.mode;
  input.intrinsics = config.has_intrinsics ? config.intrinsics
                                           : load_dataset_intrinsics(config.dataset, config.camera);
  const std::string poses = !config.robot_poses.empty()
                                ? config.robot_poses
                                : (fs::path(config.dataset) / "robot_poses.csv").string();
  input.T_base_ee = load_robot_poses(poses);
  if (progress)
    progress("read " + std::to_string(input.T_base_ee.size()) + " robot poses from " + poses);
  if (!config.corners.empty()) {
    input.views = load_corners_yaml(config.corners, config.board);
    if (progress) progress("read corners of " + std::to_string(input.views.size()) + " views");
  } else {
    const std::string folder = !config.images.empty()
                                   ? config.images
                                   : (fs::path(config.dataset) / config.camera).string();
    const auto files = list_images(folder);
    input.views = detect_board_images(files, config.board, config.detector);
    std::size_t corners = 0;
    for (const auto& view : input.views) corners += view.pixels.size();
    if (progress)
      progress("detected " + std::to_string(corners / 4) + " tags in " +
               std::to_string(files.size()) + " images");
  }
  return input;
}

}  // namespace lintel::calibration
