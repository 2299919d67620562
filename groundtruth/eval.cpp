// evaluate(): reads the ground truth and the results, pairs frames (moving base-frame results
// into the world with the true T_world_base), runs the metrics that apply and assembles the
// Markdown / JSON report (plots in report_plots.cpp).
#include "groundtruth/eval.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <set>

#include "groundtruth/box_eval.hpp"
#include "groundtruth/door_eval.hpp"
#include "groundtruth/doorway_eval.hpp"
#include "groundtruth/handle_eval.hpp"
#include "groundtruth/report.hpp"
#include "groundtruth/report_plots.hpp"
#include "groundtruth/track_eval.hpp"
#include "nodes/io/dataset.hpp"

namespace lintel::groundtruth {
namespace fs = std::filesystem;

namespace {

void check_options(const EvalOptions& o) {
  auto positive = [](double value, const char* name) {
    if (!(value > 0)) throw EvalError(std::string("option ") + name + " must be > 0");
  };
  if (!(o.iou_threshold > 0 && o.iou_threshold <= 1))
    throw EvalError("option iou_threshold must be within (0, 1]");
  positive(o.doorway_center_tolerance_m, "doorway_center_tolerance_m");
  positive(o.doorway_normal_tolerance_deg, "doorway_normal_tolerance_deg");
  positive(o.door_center_tolerance_m, "door_center_tolerance_m");
  positive(o.door_width_tolerance_m, "door_width_tolerance_m");
  positive(o.door_normal_tolerance_deg, "door_normal_tolerance_deg");
  positive(o.handle_vertical_tolerance_m, "handle_vertical_tolerance_m");
  positive(o.handle_lateral_tolerance_m, "handle_lateral_tolerance_m");
  positive(o.handle_search_radius_m, "handle_search_radius_m");
  positive(o.handle_match_radius_m, "handle_match_radius_m");
  positive(o.offset_bin_deg, "offset_bin_deg");
  positive(o.distance_bin_m, "distance_bin_m");
  if (!(o.min_visible >= 0 && o.min_visible <= 1))
    throw EvalError("option min_visible must be within 0..1");
  for (const std::string& m : o.metrics)
    if (m != "doorways" && m != "doors" && m != "boxes" && m != "tracking" && m != "handles")
      throw EvalError("unknown metrics section '" + m +
                      "' (doorways, doors, boxes, tracking or handles)");
  if (o.track_last_frames < 1) throw EvalError("option track_last_frames must be >= 1");
}

std::string list_some(const std::vector<std::int64_t>& frames) {
  std::string out;
  for (std::size_t i = 0; i < frames.size() && i < 10; ++i)
    out += (i ? ", " : "") + std::to_string(frames[i]);
  if (frames.size() > 10) out += ", ...";
  return out;
}

void warn_failed(const Predictions& predictions, std::vector<std::string>& warnings) {
  for (const PredictedFrame& frame : predictions.frames)
    if (frame.error)
      warnings.push_back(predictions.where(frame) + ": frame " + std::to_string(frame.frame) +
                         " failed and counts as a frame with no detections: " + *frame.error);
}

io::Dataset read_dataset_checked(const fs::path& folder) {
  try {
    return io::read_dataset(folder);
  } catch (const io::DatasetError& e) {
    throw EvalError(e.what());
  }
}

// The frames.csv column (sensor) whose file the source names, or "" when it names none.
std::string source_sensor(const io::DatasetFrame& row, const std::string& source) {
  if (source == "frames.csv:" + std::to_string(row.csv_line)) return "?";
  const std::string normal = fs::path(source).lexically_normal().generic_string();
  for (std::size_t i = 0; i < io::kDatasetSensors.size(); ++i) {
    const std::string& file = row.files[i];
    if (file.empty()) continue;
    if (fs::path(file).lexically_normal().generic_string() == normal ||
        fs::path(file).filename().string() == normal)
      return io::kDatasetSensors[i];
  }
  return "";
}

std::string choose_sensor(const GroundTruth& gt, const EvalOptions& options,
                          const std::map<std::string, int>& source_sensors,
                          std::vector<std::string>& warnings) {
  std::set<std::string> known;
  for (const TruthFrame& f : gt.frames)
    for (const auto& [name, pose] : f.T_world_sensor) known.insert(name);
  if (!options.sensor.empty()) {
    if (known.count(options.sensor) == 0)
      throw EvalError(gt.file.string() + ": no frame gives the pose of sensor '" + options.sensor +
                      "' (frames[].sensors)");
    return options.sensor;
  }
  std::string best;
  int votes = 0;
  for (const auto& [name, count] : source_sensors)
    if (known.count(name) && count > votes) best = name, votes = count;
  if (!best.empty()) return best;
  for (const char* name : io::kDatasetSensors)
    if (known.count(name)) return name;
  if (!known.empty()) return *known.begin();
  warnings.push_back(gt.file.string() +
                     ": frames give no sensor poses; viewing distances are from the base origin");
  return "";
}

struct Paired {
  std::vector<PredictedFrame> world;  // results moved into the world frame
  std::vector<EvalFrame> frames;
};

Paired pair_frames(const GroundTruth& gt, const fs::path& folder, const Predictions& predictions,
                   const EvalOptions& options, std::vector<std::string>& warnings) {
  std::optional<io::Dataset> dataset;
  if (io::is_dataset_folder(folder)) dataset = read_dataset_checked(folder);
  std::map<std::string, int> source_sensors;
  Paired paired;
  paired.world.reserve(predictions.frames.size());
  std::set<std::int64_t> scored;
  for (const PredictedFrame& p : predictions.frames) {
    const TruthFrame* truth = gt.find_frame(p.frame);
    if (truth == nullptr) {
      std::string message = predictions.where(p) + ": frame " + std::to_string(p.frame) +
                            " is not in the ground truth " + gt.file.string();
      if (!gt.frames.empty())
        message += " (it has frames " + std::to_string(gt.frames.front().frame) + " to " +
                   std::to_string(gt.frames.back().frame) + ")";
      throw EvalError(message);
    }
    if (dataset && !p.source.empty()) {
      const auto row = std::find_if(dataset->frames.begin(), dataset->frames.end(),
                                    [&](const io::DatasetFrame& r) { return r.frame == p.frame; });
      if (row == dataset->frames.end())
        throw EvalError(predictions.where(p) + ": frame " + std::to_string(p.frame) +
                        " is not in " + (folder / "frames.csv").string());
      const std::string sensor = source_sensor(*row, p.source);
      if (sensor.empty())
        throw EvalError(predictions.where(p) + ": source '" + p.source +
                        "' is not a file of frame " + std::to_string(p.frame) + " in " +
                        (folder / "frames.csv").string() + " (line " +
                        std::to_string(row->csv_line) + ")");
      ++source_sensors[sensor];
    }
    PredictedFrame world = p;
    if (!world.world) move_to_world(world, truth->T_world_base);
    paired.world.push_back(std::move(world));
    scored.insert(p.frame);
  }
  const std::string sensor = choose_sensor(gt, options, source_sensors, warnings);
  for (std::size_t i = 0; i < paired.world.size(); ++i) {
    EvalFrame frame;
    frame.truth = gt.find_frame(paired.world[i].frame);
    frame.results = &paired.world[i];
    const auto it = frame.truth->T_world_sensor.find(sensor);
    frame.viewpoint = it != frame.truth->T_world_sensor.end()
                          ? Eigen::Vector3d(it->second.translation())
                          : Eigen::Vector3d(frame.truth->T_world_base.translation());
    if (it != frame.truth->T_world_sensor.end()) frame.sensor = sensor;
    paired.frames.push_back(frame);
  }
  std::vector<std::int64_t> missing;
  for (const TruthFrame& f : gt.frames)
    if (!scored.count(f.frame)) missing.push_back(f.frame);
  if (!missing.empty())
    warnings.push_back(
        std::to_string(missing.size()) + " of " + std::to_string(gt.frames.size()) +
        " ground-truth frames have no results line and are not scored: " + list_some(missing));
  return paired;
}

// Boxes: pairs results lines with labelled images by `source`.
// sources_checked: the sources were already checked against frames.csv (a dataset with
// groundtruth.json), so a source naming another sensor's file finds the image by frame number.
void score_boxes(const BoxTruth& truth, const Predictions& predictions, const EvalOptions& options,
                 bool sources_checked, EvalResult& result, std::string& markdown) {
  for (const auto& w : truth.warnings) result.warnings.push_back(w);
  std::vector<ScoredImage> images;
  std::map<const LabeledImage*, int> line_of;
  auto by_frame = [&](std::int64_t frame) -> const LabeledImage* {
    for (const LabeledImage& image : truth.images)
      if (image.frame == frame) return &image;
    return nullptr;
  };
  for (const PredictedFrame& p : predictions.frames) {
    const LabeledImage* image = truth.find(p.source);
    if (image == nullptr && sources_checked) {
      image = by_frame(p.frame);
      if (image == nullptr) continue;  // a frame without a colour image: nothing to score
    }
    if (p.source.empty() && image == nullptr)
      throw EvalError(predictions.where(p) +
                      ": source is empty; box results are matched to images by their source");
    if (image == nullptr)
      throw EvalError(predictions.where(p) + ": source '" + p.source + "' is not an image of " +
                      truth.root.string());
    if (image->frame >= 0 && image->frame != p.frame)
      throw EvalError(predictions.where(p) + ": source '" + p.source + "' is frame " +
                      std::to_string(image->frame) + ", not frame " + std::to_string(p.frame));
    const auto [it, inserted] = line_of.emplace(image, p.line);
    if (!inserted)
      throw EvalError(predictions.where(p) + ": image '" + image->key +
                      "' was already scored on line " + std::to_string(it->second));
    images.push_back({image, &p});
  }
  const std::size_t missing = truth.images.size() - images.size();
  if (missing > 0)
    result.warnings.push_back(std::to_string(missing) + " of " +
                              std::to_string(truth.images.size()) +
                              " labelled images have no results line and are not scored");
  const BoxResult boxes = evaluate_boxes(truth, images, options, result.warnings);
  result.json["boxes"] = boxes_json(boxes, options);
  markdown += boxes_markdown(boxes, options);
}

}  // namespace

namespace {

fs::path ground_truth_folder(const std::string& gt_arg) {
  fs::path folder = gt_arg;
  if (!fs::exists(folder)) throw EvalError(gt_arg + ": no such ground-truth file or folder");
  if (fs::is_regular_file(folder)) folder = folder.parent_path();
  return folder;
}

int failed_frames(const Predictions& predictions) {
  int failed = 0;
  for (const auto& f : predictions.frames) failed += f.error ? 1 : 0;
  return failed;
}

void warn_unscored_boxes(const Predictions& predictions, std::vector<std::string>& warnings) {
  int boxes = 0;
  for (const auto& f : predictions.frames) boxes += static_cast<int>(f.boxes.size());
  if (boxes > 0)
    warnings.push_back(std::to_string(boxes) +
                       " predicted boxes are not scored: the ground truth has no 2D labels "
                       "(labels/ folder)");
}

// The 3D metrics of one run whose ground truth is a groundtruth.json.
struct RunScore {
  GroundTruth gt;
  std::optional<DoorwayResult> doorways;
  std::optional<DoorResult> doors;
  std::optional<TrackResult> tracking;
  std::optional<HandleResult> handles;
};

RunScore score_run(const fs::path& folder, const Predictions& predictions,
                   const EvalOptions& options, std::vector<std::string>& warnings) {
  RunScore score;
  score.gt = read_groundtruth(folder / "groundtruth.json");
  const Paired paired = pair_frames(score.gt, folder, predictions, options, warnings);
  if (!score.gt.doorways.empty() && options.wants("doorways"))
    score.doorways = evaluate_doorways(score.gt, paired.frames, options);
  if (!score.gt.doors.empty() && options.wants("doors"))
    score.doors = evaluate_doors(score.gt, paired.frames, options);
  if (options.wants("tracking"))
    score.tracking =
        evaluate_tracking(score.gt, paired.frames, options, predictions.file.string(), warnings);
  if (options.wants("handles")) score.handles = evaluate_handles(score.gt, paired.frames, options);
  if (score.gt.doors.empty() && score.gt.doorways.empty())
    warnings.push_back((folder / "groundtruth.json").string() + ": lists no doors and no doorways");
  return score;
}

// The doorway and door sections (JSON, Markdown, plots); `doors_truth` lists the doors the
// per-door tables are written for.
void add_3d_sections(const std::optional<DoorwayResult>& doorways,
                     const std::optional<DoorResult>& doors, const GroundTruth& doors_truth,
                     const EvalOptions& options, EvalResult& result, std::string& markdown,
                     std::vector<NamedPlot>& plots) {
  if (doorways) {
    result.json["doorways"] = doorways_json(*doorways, options);
    markdown += doorways_markdown(*doorways, options);
    add_doorway_plots(*doorways, options, plots);
  }
  if (doors) {
    result.json["doors"] = doors_json(*doors, doors_truth, options);
    markdown += doors_markdown(*doors, doors_truth, options);
    add_door_plots(*doors, plots);
  }
}

void finish(EvalResult& result, std::string markdown, const std::vector<NamedPlot>& plots,
            const EvalOptions& options) {
  if (!result.warnings.empty()) {
    markdown += "## Warnings\n\n";
    for (const auto& w : result.warnings) markdown += "- " + w + "\n";
    markdown += "\n";
  }
  result.json["warnings"] = result.warnings;
  result.markdown = markdown;
  if (options.report_dir.empty()) return;
  std::string report = markdown;
  if (!plots.empty()) {
    report += "## Plots\n\n";
    for (const NamedPlot& p : plots) report += "![" + p.title + "](" + p.file + ")\n\n";
  }
  for (const NamedPlot& p : plots) write_file_atomically(options.report_dir, p.file, p.svg);
  write_file_atomically(options.report_dir, "report.json", result.json.dump(2) + "\n");
  write_file_atomically(options.report_dir, "report.md", report);
}

// Several (ground truth, results) pairs, e.g. one per scenario of a paper's grid, scored as
// one set of tables: rows per scenario, totals over all of them.
EvalResult evaluate_suite(const std::vector<EvalRun>& runs, const EvalOptions& options) {
  EvalResult result;
  result.json = {{"format", "lintel-eval"}, {"version", 1}, {"runs", nlohmann::json::array()}};
  std::optional<DoorwayResult> doorways;
  std::optional<DoorResult> doors;
  GroundTruth all_doors;              // every run's doors, ids prefixed with the scenario
  std::vector<TrackResult> tracking;  // one per run, labelled with the scenario
  std::optional<HandleResult> handles;
  int lines = 0, failed = 0;
  for (const EvalRun& run : runs) {
    const fs::path folder = ground_truth_folder(run.gt);
    if (!fs::is_regular_file(folder / "groundtruth.json"))
      throw EvalError(run.gt +
                      ": scoring several runs together needs a groundtruth.json in each "
                      "ground truth (image labels are scored one run at a time)");
    const Predictions predictions = read_predictions(run.pred);
    warn_failed(predictions, result.warnings);
    if (options.wants("boxes")) warn_unscored_boxes(predictions, result.warnings);
    RunScore score = score_run(folder, predictions, options, result.warnings);
    const std::string scenario =
        score.gt.scenario.empty() ? folder.filename().string() : score.gt.scenario;
    lines += static_cast<int>(predictions.frames.size());
    failed += failed_frames(predictions);
    result.json["runs"].push_back({{"ground_truth", run.gt},
                                   {"results", run.pred},
                                   {"scenario", scenario},
                                   {"frames",
                                    {{"ground_truth", score.gt.frames.size()},
                                     {"results", predictions.frames.size()},
                                     {"failed", failed_frames(predictions)}}}});
    if (score.tracking) {
      score.tracking->label = scenario;
      tracking.push_back(std::move(*score.tracking));
    }
    if (score.handles) {
      if (!handles) handles.emplace();
      merge_handles(*handles, *score.handles);
    }
    if (score.doorways) {
      if (doorways)
        merge_doorways(*doorways, *score.doorways);
      else
        doorways = std::move(score.doorways);
    }
    if (score.doors) {
      const std::string prefix = scenario + "/";
      if (!doors) doors.emplace();
      merge_doors(*doors, std::move(*score.doors), prefix);
      for (TruthDoor door : score.gt.doors) {
        door.id = prefix + door.id;
        all_doors.doors.push_back(std::move(door));
      }
    }
  }
  std::string markdown = "# lintel eval\n\n" + std::to_string(runs.size()) + " runs, " +
                         std::to_string(lines) + " results lines (" + std::to_string(failed) +
                         " failed):\n\n";
  for (const EvalRun& run : runs) markdown += "- `" + run.gt + "` ← `" + run.pred + "`\n";
  markdown += "\n";
  std::vector<NamedPlot> plots;
  add_3d_sections(doorways, doors, all_doors, options, result, markdown, plots);
  if (handles) {
    result.json["handles"] = handles_json(*handles, options);
    markdown += handles_markdown(*handles, options);
  }
  if (options.wants("tracking")) result.json["tracking"] = nlohmann::json::array();
  for (const TrackResult& t : tracking) {
    result.json["tracking"].push_back(tracking_json(t));
    markdown += tracking_markdown(t);
    add_tracking_plots(t, plots);
  }
  finish(result, markdown, plots, options);
  return result;
}

// Labelled runs (e.g. one per re-projection strategy on the same dataset): the tracking
// metric of each and the comparison table of thesis Fig. 3.24. Only tracking is scored.
EvalResult evaluate_labelled(const std::vector<EvalRun>& runs, const EvalOptions& options) {
  EvalResult result;
  result.json = {{"format", "lintel-eval"}, {"version", 1}, {"runs", nlohmann::json::array()}};
  EvalOptions tracking_only = options;
  tracking_only.metrics = {"tracking"};
  std::vector<TrackResult> tracks;
  std::set<std::string> labels;
  for (const EvalRun& run : runs) {
    if (run.label.empty())
      throw EvalError(run.pred + ": give every results file a label (LABEL=FILE) or none");
    if (!labels.insert(run.label).second)
      throw EvalError("label '" + run.label + "' is given twice (" + run.pred + ")");
    const fs::path folder = ground_truth_folder(run.gt);
    if (!fs::is_regular_file(folder / "groundtruth.json"))
      throw EvalError(run.gt + ": comparing labelled runs needs a groundtruth.json");
    const Predictions predictions = read_predictions(run.pred);
    std::vector<std::string> warnings;
    warn_failed(predictions, warnings);
    RunScore score = score_run(folder, predictions, tracking_only, warnings);
    for (const std::string& w : warnings) result.warnings.push_back(run.label + ": " + w);
    score.tracking->label = run.label;
    result.json["runs"].push_back({{"label", run.label},
                                   {"ground_truth", run.gt},
                                   {"results", run.pred},
                                   {"frames",
                                    {{"ground_truth", score.gt.frames.size()},
                                     {"results", predictions.frames.size()},
                                     {"failed", failed_frames(predictions)}}},
                                   {"tracking", tracking_json(*score.tracking)}});
    tracks.push_back(std::move(*score.tracking));
  }
  std::string markdown =
      "# lintel eval\n\n" + std::to_string(runs.size()) + " labelled runs compared (tracking):\n\n";
  for (const EvalRun& run : runs)
    markdown += "- " + run.label + ": `" + run.gt + "` ← `" + run.pred + "`\n";
  markdown += "\n";
  markdown += tracking_comparison_markdown(tracks);
  result.json["tracking_comparison"] = tracking_comparison_json(tracks);
  std::vector<NamedPlot> plots;
  for (const TrackResult& t : tracks) {
    markdown += tracking_markdown(t);
    add_tracking_plots(t, plots);
  }
  finish(result, markdown, plots, options);
  return result;
}

}  // namespace

bool EvalOptions::wants(const std::string& section) const {
  const bool named = std::find(metrics.begin(), metrics.end(), section) != metrics.end();
  if (section == "tracking" || section == "handles") return named;  // only when asked for
  return metrics.empty() || named;
}

EvalResult evaluate(const std::vector<EvalRun>& runs, const EvalOptions& options) {
  check_options(options);
  if (runs.empty()) throw EvalError("nothing to score: give a ground truth and a results file");
  if (std::any_of(runs.begin(), runs.end(), [](const EvalRun& r) { return !r.label.empty(); }))
    return evaluate_labelled(runs, options);
  if (runs.size() > 1) return evaluate_suite(runs, options);
  return evaluate(runs.front().gt, runs.front().pred, options);
}

EvalResult evaluate(const std::string& gt_arg, const std::string& pred,
                    const EvalOptions& options) {
  check_options(options);
  const fs::path folder = ground_truth_folder(gt_arg);
  const Predictions predictions = read_predictions(pred);

  EvalResult result;
  result.json = {
      {"format", "lintel-eval"}, {"version", 1}, {"ground_truth", gt_arg}, {"results", pred}};
  warn_failed(predictions, result.warnings);
  const int failed = failed_frames(predictions);
  std::string markdown = "# lintel eval\n\nGround truth `" + gt_arg + "`, results `" + pred + "`: ";
  markdown += std::to_string(predictions.frames.size()) + " results lines (" +
              std::to_string(failed) + " failed).\n\n";
  std::vector<NamedPlot> plots;

  const bool has_labels = fs::is_directory(folder / "labels") && io::is_dataset_folder(folder);
  if (fs::is_regular_file(folder / "groundtruth.json")) {
    const RunScore score = score_run(folder, predictions, options, result.warnings);
    result.json["frames"] = {{"ground_truth", score.gt.frames.size()},
                             {"results", predictions.frames.size()},
                             {"failed", failed}};
    result.json["scenario"] = score.gt.scenario;
    add_3d_sections(score.doorways, score.doors, score.gt, options, result, markdown, plots);
    if (score.handles) {
      result.json["handles"] = handles_json(*score.handles, options);
      markdown += handles_markdown(*score.handles, options);
    }
    if (score.tracking) {
      result.json["tracking"] = tracking_json(*score.tracking);
      markdown += tracking_markdown(*score.tracking);
      add_tracking_plots(*score.tracking, plots);
    }
    if (has_labels && options.wants("boxes")) {
      score_boxes(read_dataset_labels(folder), predictions, options, true, result, markdown);
    } else if (options.wants("boxes")) {
      warn_unscored_boxes(predictions, result.warnings);
    }
  } else if (has_labels) {
    score_boxes(read_dataset_labels(folder), predictions, options, false, result, markdown);
  } else if (io::is_dataset_folder(folder)) {
    throw EvalError(
        folder.string() +
        ": dataset folder without groundtruth.json or labels/: nothing to score against");
  } else {
    score_boxes(read_yolo_folder(folder), predictions, options, false, result, markdown);
  }
  finish(result, markdown, plots, options);
  return result;
}

}  // namespace lintel::groundtruth
