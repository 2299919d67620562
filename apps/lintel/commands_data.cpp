// Data subcommands: `lintel sim` (simulated datasets with ground truth), `lintel eval`
// (score results against ground truth) and `lintel convert` (recordings -> dataset folders).
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>

#include "apps/lintel/commands.hpp"
#ifdef LINTEL_WITH_ROS
#include "ros/bag_to_dataset.hpp"
#endif
#include "groundtruth/convert.hpp"
#include "groundtruth/eval.hpp"
#include "sim/simulate.hpp"
#ifdef LINTEL_WITH_ROS
#include "ros/bag_writer.hpp"
#endif

namespace lintel::cli {

namespace {

// `lintel sim --bag`: the dataset just written, as a ROS 1 bag (ros/bag_writer.hpp).
int write_sim_bag(const SimArgs& args) {
#ifdef LINTEL_WITH_ROS
  try {
    const ros1::BagWriteSummary summary = ros1::write_dataset_bag(args.out, args.bag);
    std::cout << "lintel sim: bag " << args.bag << ": " << summary.text() << "\n";
    return kExitOk;
  } catch (const ros1::RosError& e) {
    std::cerr << "lintel sim: error: " << e.what() << "\n";
    return kExitProcessing;
  }
#else
  (void)args;
  return kExitConfig;
#endif
}

}  // namespace

int sim(const SimArgs& args) {
#ifndef LINTEL_WITH_ROS
  if (!args.bag.empty()) {
    std::cerr << "lintel sim: error: --bag " << args.bag
              << ": this lintel was built without ROS 1 (CMake did not find Debian's roscpp, "
                 "rosbag, tf2 and cv_bridge; install them, docs/ros.md, and configure again)\n";
    return kExitConfig;
  }
#endif
  sim::SimOptions options;
  options.frames = args.frames;
  options.seed = args.seed;
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  if (!args.quiet) {
    options.on_progress = [tty](int done, int total) {
      if (!tty && done != total && done % 50 != 0) return;
      std::cerr << (tty ? "\r" : "") << "lintel sim: frame " << done << "/" << total
                << (tty ? "   " : "\n") << std::flush;
    };
  }
  try {
    const sim::SimSummary summary = sim::simulate(args.scenario, args.out, options);
    if (!args.quiet && tty) std::cerr << "\n";
    std::cout << "lintel sim: " << summary.scenario << ": " << summary.frames << " frames (";
    for (std::size_t i = 0; i < summary.sensors.size(); ++i)
      std::cout << (i ? ", " : "") << summary.sensors[i];
    std::cout << ") written to " << args.out << "\n";
    return args.bag.empty() ? kExitOk : write_sim_bag(args);
  } catch (const sim::SimError& e) {
    std::cerr << "lintel sim: error: " << e.what() << "\n";
    return kExitConfig;
  }
}

int eval(const EvalArgs& args) {
  groundtruth::EvalOptions options;
  options.report_dir = args.report_dir;
  options.iou_threshold = args.iou;
  options.box_min_score = args.box_min_score;
  options.metrics = args.metrics;
  options.track_target = args.target;
  options.track_last_frames = args.last_frames;
  // Several results for one ground truth compare tracker runs (e.g. re-projection strategies):
  // LABEL=FILE, or the file's stem as label.
  const bool compare = args.gt.size() == 1 && args.pred.size() > 1;
  if (args.gt.size() != args.pred.size() && !compare) {
    std::cerr << "lintel eval: error: " << args.gt.size() << " --gt but " << args.pred.size()
              << " --pred; give one results file per ground truth, in the same order, or one "
                 "ground truth and several results files to compare\n";
    return kExitConfig;
  }
  std::vector<groundtruth::EvalRun> runs;
  for (std::size_t i = 0; i < args.pred.size(); ++i) {
    groundtruth::EvalRun run{args.gt[compare ? 0 : i], args.pred[i], ""};
    const std::size_t eq = run.pred.find('=');
    if (eq != std::string::npos && eq > 0 && run.pred.find('/') > eq) {
      run.label = run.pred.substr(0, eq);
      run.pred.erase(0, eq + 1);
    } else if (compare) {
      run.label = std::filesystem::path(run.pred).stem().string();
    }
    runs.push_back(run);
  }
  try {
    const groundtruth::EvalResult result = groundtruth::evaluate(runs, options);
    constexpr std::size_t kShownWarnings = 5;
    for (std::size_t i = 0; i < std::min(result.warnings.size(), kShownWarnings); ++i)
      std::cerr << "lintel eval: warning: " << result.warnings[i] << "\n";
    if (result.warnings.size() > kShownWarnings)
      std::cerr << "lintel eval: ... and " << result.warnings.size() - kShownWarnings
                << " more warnings\n";
    std::cout << result.markdown;
    if (!args.report_dir.empty())
      std::cerr << "lintel eval: report written to " << args.report_dir << "\n";
    return kExitOk;
  } catch (const groundtruth::EvalError& e) {
    std::cerr << "lintel eval: error: " << e.what() << "\n";
    return kExitConfig;
  }
}

namespace {

// "a,b,c" -> exactly `count` numbers, or nullopt after printing what is wrong with the option.
std::optional<std::vector<double>> parse_numbers(const std::string& text, std::size_t count,
                                                 const std::string& option,
                                                 const std::string& meaning) {
  std::vector<double> values;
  std::stringstream stream(text);
  for (std::string item; std::getline(stream, item, ',');) {
    char* end = nullptr;
    const double value = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(value)) {
      std::cerr << "lintel convert: error: " << option << ": '" << item << "' is not a number\n";
      return std::nullopt;
    }
    values.push_back(value);
  }
  if (values.size() != count) {
    std::cerr << "lintel convert: error: " << option << ": expected " << count << " numbers "
              << meaning << ", got " << values.size() << "\n";
    return std::nullopt;
  }
  return values;
}

// Which options each kind takes; an option given to a kind that ignores it is an error, so a
// misplaced --poses does not silently do nothing.
std::string misplaced_option(const ConvertArgs& args) {
  const std::string& kind = args.kind;
  const bool posed = kind == "depth" || kind == "tum" || kind == "record3d";
  const std::vector<std::pair<bool, std::pair<const char*, bool>>> rules = {
      {!args.poses.empty(), {"--poses", kind == "depth"}},
      {!args.family.empty(), {"--family", kind == "bag"}},
      {!args.topics.empty(), {"--topic", kind == "bag"}},
      {!args.color.empty(), {"--color", kind == "depth"}},
      {!args.color_intrinsics.empty(), {"--color-intrinsics", kind == "depth"}},
      {args.max_dt_s.has_value(), {"--max-dt", kind == "tum" || kind == "bag"}},
      {!args.intrinsics.empty(), {"--intrinsics", kind != "record3d" && kind != "bag"}},
      {!args.sensor_pose.empty(), {"--sensor-pose", posed}},
      {!args.world_up.empty(), {"--world-up", kind == "depth" || kind == "tum"}},
      {args.sensor_height_m.has_value(), {"--sensor-height", posed}},
  };
  for (const auto& [given, option] : rules)
    if (given && !option.second) return option.first;
  return "";
}

void print_list(const std::vector<std::string>& items, const std::string& what) {
  constexpr std::size_t kShown = 10;
  for (std::size_t i = 0; i < std::min(items.size(), kShown); ++i)
    std::cerr << "lintel convert: warning: " << items[i] << what << "\n";
  if (items.size() > kShown)
    std::cerr << "lintel convert: warning: ... and " << items.size() - kShown << " more" << what
              << "\n";
}

}  // namespace

// `lintel convert bag` (docs/ros.md).
int convert_bag(const ConvertArgs& args) {
#ifdef LINTEL_WITH_ROS
  ros1::BagConvertOptions options;
  if (!args.family.empty()) options.family = args.family;
  ros1::Topics& t = options.topics;
  const std::map<std::string, std::string*> names = {
      {"cloud_topic", &t.cloud},           {"color_topic", &t.color},
      {"color_info_topic", &t.color_info}, {"depth_topic", &t.depth},
      {"depth_info_topic", &t.depth_info}, {"left_topic", &t.left},
      {"left_info_topic", &t.left_info},   {"right_topic", &t.right},
      {"right_info_topic", &t.right_info}, {"odom_topic", &t.odom},
      {"base_frame", &t.base_frame},       {"world_frame", &t.world_frame}};
  for (const std::string& topic : args.topics) {
    const auto eq = topic.find('=');
    const auto it = names.find(topic.substr(0, eq));
    if (eq == std::string::npos || it == names.end()) {
      std::string known;
      for (const auto& [name, field] : names) known += " " + name;
      std::cerr << "lintel convert bag: error: --topic " << topic
                << ": expected NAME=VALUE with NAME one of:" << known << "\n";
      return kExitConfig;
    }
    *it->second = topic.substr(eq + 1);
  }
  if (args.max_dt_s) t.max_dt_s = *args.max_dt_s;
  try {
    const ros1::BagConvertReport report = ros1::convert_bag(args.input, args.out, options);
    print_list(report.dropped, " (frame dropped)");
    std::cout << "lintel convert bag: " << report.written << " " << report.family
              << " frames written to " << args.out << " (" << report.stats.summary() << ")\n";
    return kExitOk;
  } catch (const ros1::RosError& e) {
    std::cerr << "lintel convert bag: error: " << e.what() << "\n";
    return kExitProcessing;
  }
#else
  (void)args;
  std::cerr << "lintel convert bag: error: this lintel was built without ROS 1 (docs/ros.md)\n";
  return kExitConfig;
#endif
}

int convert(const ConvertArgs& args) {
  if (const std::string option = misplaced_option(args); !option.empty()) {
    std::cerr << "lintel convert " << args.kind << ": error: " << option
              << " does not apply to this kind (lintel convert --help)\n";
    return kExitConfig;
  }
  if (args.kind == "bag") return convert_bag(args);
  if (args.kind == "depth" && (args.intrinsics.empty() || args.poses.empty())) {
    std::cerr << "lintel convert depth: give --intrinsics FILE and --poses FILE\n";
    return kExitConfig;
  }
  if (args.kind == "tum" && args.intrinsics.empty()) {
    std::cerr << "lintel convert tum: give --intrinsics FILE (docs/evaluation.md, \"TUM RGB-D\", "
                 "has the Freiburg cameras)\n";
    return kExitConfig;
  }
  groundtruth::SensorPoseOptions pose;
  if (!args.sensor_pose.empty()) {
    const auto values =
        parse_numbers(args.sensor_pose, 6, "--sensor-pose", "x,y,z,roll_deg,pitch_deg,yaw_deg");
    if (!values) return kExitConfig;
    pose.sensor_pose = std::array<double, 6>{};
    std::copy(values->begin(), values->end(), pose.sensor_pose->begin());
  }
  if (!args.world_up.empty()) {
    const auto values = parse_numbers(args.world_up, 3, "--world-up", "x,y,z");
    if (!values) return kExitConfig;
    if ((*values)[0] == 0 && (*values)[1] == 0 && (*values)[2] == 0) {
      std::cerr << "lintel convert: error: --world-up must not be 0,0,0\n";
      return kExitConfig;
    }
    pose.world_up = std::array<double, 3>{(*values)[0], (*values)[1], (*values)[2]};
  }
  pose.sensor_height_m = args.sensor_height_m.value_or(0.0);
  try {
    groundtruth::ConversionReport report;
    if (args.kind == "images") {
      report.written = groundtruth::convert_image_folder(args.input, args.out, args.intrinsics);
    } else if (args.kind == "depth") {
      report = groundtruth::convert_depth_folder(
          {args.input, args.intrinsics, args.poses, args.color, args.color_intrinsics}, args.out,
          pose);
    } else if (args.kind == "tum") {
      report = groundtruth::convert_tum(args.input, args.intrinsics, args.max_dt_s.value_or(0.02),
                                        args.out, pose);
    } else {
      report = groundtruth::convert_record3d(args.input, args.out, pose);
    }
    print_list(report.dropped,
               ": no valid depth value (all zero, NaN or beyond 65.535 m); "
               "frame dropped");
    print_list(report.unassociated, "; not converted");
    print_list(report.warnings, "");
    std::cout << "lintel convert: " << report.written << " frames written to " << args.out;
    if (!report.dropped.empty())
      std::cout << "; " << report.dropped.size() << " dropped (no valid depth)";
    if (!report.unassociated.empty())
      std::cout << "; " << report.unassociated.size() << " inputs not associated";
    std::cout << "\n";
    if (!report.min_valid_file.empty()) {
      const auto percent = [](double f) { return std::to_string(std::lround(100 * f)) + "%"; };
      std::cout << "lintel convert: valid depth: mean " << percent(report.mean_valid_fraction)
                << " of the pixels, lowest " << percent(report.min_valid_fraction) << " ("
                << report.min_valid_file << ")\n";
    }
    if (args.kind != "images") std::cout << "lintel convert: " << report.sensor_pose << "\n";
    return kExitOk;
  } catch (const std::runtime_error& e) {
    std::cerr << "lintel convert: error: " << e.what() << "\n";
    return kExitConfig;
  }
}

}  // namespace lintel::cli
