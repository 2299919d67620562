// The lintel subcommands. Exit codes: 0 ok, 1 processing errors (some frames failed or
// the run was interrupted), 2 usage or configuration errors.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "graph/registry.hpp"

namespace lintel::cli {

constexpr int kExitOk = 0;
constexpr int kExitProcessing = 1;
constexpr int kExitConfig = 2;

struct PipelineArgs {
  std::string pipeline;  // may be empty when a robot profile names one
  std::string robot;
  std::vector<std::string> sets;  // node.param=value
  std::vector<std::string> vars;  // name=value
};

struct RunArgs {
  PipelineArgs pipeline;
  std::string input;
  std::string output;
  std::string sensor_pose;  // "x,y,z,roll_deg,pitch_deg,yaw_deg"
  bool profile = false;
  bool quiet = false;
  int threads = 0;
  std::optional<std::int64_t> max_in_flight;
  std::string on_error;
  std::optional<double> node_timeout_s;  // --node-timeout: overrides the pipeline's
  // `lintel ros` (docs/ros.md): the source subscribes to a running master and the outputs are
  // published (ros.publisher) instead of written.
  bool live = false;
  double master_timeout_s = 10;
  std::int64_t max_frames = 0;              // live: stop after this many frames; 0 = until SIGINT
  std::vector<std::string> ros_remappings;  // live: "from:=to" arguments (roslaunch passes some)
};

struct SimArgs {
  std::string scenario;
  std::string out;
  std::optional<int> frames;
  std::uint64_t seed = 1;
  bool quiet = false;
  std::string bag;  // also write the dataset as a ROS 1 bag (built with ROS only)
};

struct EvalArgs {
  std::vector<std::string> gt;    // one per run
  std::vector<std::string> pred;  // the same count, or several for one gt; LABEL=FILE labels
  std::vector<std::string> metrics;
  std::string target;  // tracking: ground-truth door id
  int last_frames = 10;
  std::string report_dir;
  double iou = 0.5;
  double box_min_score = 0;
};

struct ConvertArgs {
  std::string kind;  // images | depth | tum | record3d | bag
  std::string input;
  std::string out;
  std::string intrinsics;
  std::string poses;               // depth
  std::string color;               // depth: colour image folder
  std::string color_intrinsics;    // depth
  std::optional<double> max_dt_s;  // tum: association tolerance (default 0.02 s)
  std::string sensor_pose;         // "x,y,z,roll_deg,pitch_deg,yaw_deg"
  std::string world_up;            // "x,y,z"
  std::optional<double> sensor_height_m;
  std::string family;               // bag: auto | cloud | rgbd | image | stereo
  std::vector<std::string> topics;  // bag: name=value (ros.* source parameters)
};

struct CalibrateArgs {
  std::string config;
  std::string output;  // overrides the config's output (or the Monte-Carlo tables' file)
  bool monte_carlo = false;
  int trials = 50;
  std::uint64_t seed = 1;
};

int run(const graph::Registry& registry, const RunArgs& args);
int calibrate(const CalibrateArgs& args);

struct GroundtruthArgs {
  std::string layout;  // door tag layout YAML (docs/groundtruth.md)
  std::string input;   // dataset folder
  std::string out;     // default: INPUT/groundtruth.json
  bool force = false;  // replace a groundtruth.json lintel groundtruth did not write (kept as .bak)
  bool quiet = false;
};
int groundtruth_tags(const GroundtruthArgs& args);
int sim(const SimArgs& args);
int eval(const EvalArgs& args);
int convert(const ConvertArgs& args);
int validate(const graph::Registry& registry, const PipelineArgs& args);
int graph_dot(const graph::Registry& registry, const PipelineArgs& args, const std::string& output);
int nodes(const graph::Registry& registry, bool markdown, const std::string& output);

// The node reference (docs/nodes.md), generated from the node specs.
std::string node_reference_markdown(const graph::Registry& registry);

}  // namespace lintel::cli
