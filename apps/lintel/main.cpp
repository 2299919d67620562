// lintel: run, validate and draw door-detection pipelines.
#include <malloc.h>
#include <CLI/CLI.hpp>
#include <iostream>

#include "apps/lintel/commands.hpp"
#include "apps/lintel/commands_batch.hpp"
#include "nodes/register_all.hpp"
#ifdef LINTEL_WITH_ROS
#include "ros/register.hpp"
#endif

namespace {

void add_pipeline_options(CLI::App& command, lintel::cli::PipelineArgs& args, bool required) {
  command.add_option("pipeline", args.pipeline, "pipeline YAML file")->required(required);
  command.add_option("--robot", args.robot,
                     "robot profile: NAME (pipelines/robots/NAME.yaml) or a file path");
  command.add_option("--set", args.sets, "override a parameter: node.param=value (repeatable)")
      ->take_all();
  command.add_option("--var", args.vars, "set a pipeline ${variable}: name=value (repeatable)")
      ->take_all();
}

}  // namespace

namespace {

// Frames allocate the same large buffers over and over (network blobs, depth planes, clouds).
// glibc hands blocks over 128 KiB back to the kernel when they are freed and maps fresh pages
// for the next frame; each page then faults on first touch, which on this kind of VM costs
// ~25 us a page (a 448 x 448 x 3 float blob: 16 ms against 0.3 ms reused, bench notes in
// docs/benchmarks.md "Handle heat-map network"). Serve them from the heap and keep freed
// memory for reuse instead.
void keep_freed_memory() {
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace lintel;
  keep_freed_memory();
  CLI::App app{"lintel: find doors, doorways and handles in robot sensor data"};
  app.set_version_flag("--version", std::string("lintel ") + LINTEL_VERSION);
  app.require_subcommand(1);

  cli::RunArgs run_args;
  CLI::App* run = app.add_subcommand("run", "run a pipeline over a file, a folder or a dataset");
  add_pipeline_options(*run, run_args.pipeline, /*required=*/false);
  run->add_option("-i,--input", run_args.input,
                  "a file, a folder of files, or a dataset folder (docs/formats.md); becomes "
                  "the source's `path` parameter");
  run->add_option("-o,--output", run_args.output, "results file (JSON Lines, docs/formats.md)");
  run->add_option("--sensor-pose", run_args.sensor_pose,
                  "sensor pose in the base frame: x,y,z,roll_deg,pitch_deg,yaw_deg "
                  "(overrides the dataset and the robot profile)");
  run->add_flag("--profile", run_args.profile,
                "print per-node latency and write OUTPUT.profile.json");
  run->add_option("--threads", run_args.threads, "worker threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  run->add_option("--max-in-flight", run_args.max_in_flight,
                  "frames processed at once (default: the pipeline's, 8)")
      ->check(CLI::Range(1, 100000));
  run->add_option("--on-error", run_args.on_error, "skip (default) or abort on a failed frame")
      ->check(CLI::IsMember({"skip", "abort"}));
  run->add_option("--node-timeout", run_args.node_timeout_s,
                  "fail the run when one node takes longer than S seconds on one frame "
                  "(default: the pipeline's node_timeout_s; 0: no limit)")
      ->check(CLI::Range(0.0, 1e9));
  run->add_flag("-q,--quiet", run_args.quiet, "no progress line");

  cli::RunArgs ros_args;
  ros_args.live = true;
  CLI::App* ros = app.add_subcommand(
      "ros", "run a pipeline as a live ROS 1 node: subscribe, detect, publish (docs/ros.md)");
  add_pipeline_options(*ros, ros_args.pipeline, /*required=*/false);
  ros->add_option("--max-frames", ros_args.max_frames,
                  "stop after N frames (default: until SIGINT)")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 40));
  ros->add_option("--master-timeout", ros_args.master_timeout_s,
                  "seconds to wait for the ROS master before giving up (default 10)")
      ->check(CLI::Range(0.0, 1e6));
  ros->add_option("--threads", ros_args.threads, "worker threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  ros->add_flag("--profile", ros_args.profile, "print per-node latency at the end");
  ros->add_flag("-q,--quiet", ros_args.quiet, "no progress line");

  cli::PipelineArgs validate_args;
  CLI::App* validate = app.add_subcommand("validate", "check a pipeline and report every problem");
  add_pipeline_options(*validate, validate_args, true);

  cli::PipelineArgs graph_args;
  std::string graph_output;
  CLI::App* graph = app.add_subcommand("graph", "write the pipeline as Graphviz dot");
  add_pipeline_options(*graph, graph_args, true);
  graph->add_option("-o,--output", graph_output, "dot file (default: stdout)");

  bool markdown = false;
  std::string nodes_output;
  CLI::App* nodes = app.add_subcommand("nodes", "list node types, or write the node reference");
  nodes->add_flag("--markdown", markdown, "the full reference as Markdown (docs/nodes.md)");
  nodes->add_option("-o,--output", nodes_output, "write to this file instead of stdout");

  cli::SimArgs sim_args;
  CLI::App* sim =
      app.add_subcommand("sim", "simulate a scenario into a dataset folder with ground truth");
  sim->add_option("scenario", sim_args.scenario, "scenario YAML (sim/scenarios/)")->required();
  sim->add_option("--out", sim_args.out, "dataset folder to write")->required();
  sim->add_option("--frames", sim_args.frames, "number of frames (default: the scenario's)")
      ->check(CLI::Range(1, 1000000));
  sim->add_option("--seed", sim_args.seed, "noise seed; the same seed gives the same dataset");
  sim->add_flag("-q,--quiet", sim_args.quiet, "no progress line");
  sim->add_option("--bag", sim_args.bag,
                  "also write the dataset as a ROS 1 bag (docs/ros.md; needs a build with ROS 1)");

  cli::EvalArgs eval_args;
  CLI::App* eval =
      app.add_subcommand("eval", "score results against ground truth (the papers' tables)");
  eval->add_option("--gt", eval_args.gt,
                   "dataset folder with groundtruth.json, or an image folder with YOLO labels; "
                   "repeat --gt/--pred to score several runs (e.g. a scenario grid) as one table")
      ->required();
  eval->add_option("--pred", eval_args.pred,
                   "results file (JSON Lines), one per --gt; several for one --gt (or LABEL=FILE) "
                   "compare tracker runs, e.g. --pred bold=b.jsonl")
      ->required();
  eval->add_option("--report", eval_args.report_dir,
                   "write report.md, report.json and SVG plots here");
  eval->add_option("--metrics", eval_args.metrics,
                   "score only these sections: doorways, doors, boxes, tracking, handles "
                   "(default: all that apply except tracking and handles)")
      ->delimiter(',')
      ->check(CLI::IsMember({"doorways", "doors", "boxes", "tracking", "handles"}));
  eval->add_option("--target", eval_args.target,
                   "tracking: ground-truth door id of the target (default: the door nearest the "
                   "first predicted door centre)");
  eval->add_option("--last-frames", eval_args.last_frames,
                   "tracking: average the handle error over this many last frames (default 10)")
      ->check(CLI::Range(1, 1000000));
  eval->add_option("--iou", eval_args.iou, "IoU threshold for image boxes")
      ->check(CLI::Range(0.05, 1.0));
  eval->add_option("--box-min-score", eval_args.box_min_score,
                   "boxes: count boxes scoring >= this for precision / recall / F1 (AP uses "
                   "every box; run the detector with a low threshold to get the full curve)")
      ->check(CLI::Range(0.0, 1.0));

  cli::ConvertArgs convert_args;
  CLI::App* convert = app.add_subcommand(
      "convert",
      "turn recordings into a dataset folder (docs/evaluation.md, \"Converting recordings\")");
  convert
      ->add_option("kind", convert_args.kind,
                   "images (+ YOLO labels), depth (+ poses, + colour), tum (TUM RGB-D layout), "
                   "record3d (Record3D EXR + JPG export) or bag (a ROS 1 bag, docs/ros.md)")
      ->required()
      ->check(CLI::IsMember({"images", "depth", "tum", "record3d", "bag"}));
  convert->add_option("input", convert_args.input, "the folder to convert")->required();
  convert->add_option("--out", convert_args.out, "dataset folder to write")->required();
  convert
      ->add_option("--family", convert_args.family,
                   "bag: the frames to write: auto (default), cloud, rgbd, image or stereo")
      ->check(CLI::IsMember({"auto", "cloud", "rgbd", "image", "stereo"}));
  convert
      ->add_option("--topic", convert_args.topics,
                   "bag: a topic parameter as name=value, e.g. color_topic=/cam/image "
                   "(repeatable; the names of the ros.* sources, docs/ros.md)")
      ->take_all();
  convert->add_option("--intrinsics", convert_args.intrinsics,
                      "YAML with fx, fy, cx, cy, width, height (required for depth and tum)");
  convert->add_option("--poses", convert_args.poses,
                      "CSV frame,t,x,y,z,qx,qy,qz,qw of T_world_camera, optical frame (depth)");
  convert->add_option("--color", convert_args.color,
                      "folder of colour images paired with the depth images by file stem, or by "
                      "name order when no stem matches (depth)");
  convert->add_option("--color-intrinsics", convert_args.color_intrinsics,
                      "YAML of the colour camera (depth; default: the --intrinsics camera, i.e. "
                      "depth registered to colour)");
  convert
      ->add_option("--max-dt", convert_args.max_dt_s,
                   "tum: largest time difference (s) between paired colour, depth and pose "
                   "(default 0.02)")
      ->check(CLI::Range(1e-6, 10.0));
  convert->add_option("--sensor-pose", convert_args.sensor_pose,
                      "T_base_sensor x,y,z,roll_deg,pitch_deg,yaw_deg (depth, tum, record3d; "
                      "default: levelled when the world's up is known)");
  convert->add_option("--world-up", convert_args.world_up,
                      "up direction x,y,z of the recording's world, to level the sensor pose "
                      "from the first frame (depth, tum; record3d knows it from gravity)");
  convert->add_option("--sensor-height", convert_args.sensor_height_m,
                      "camera height (m) above the base origin for a levelled sensor pose "
                      "(default 0)");

  cli::CalibrateArgs calibrate_args;
  CLI::App* calibrate = app.add_subcommand(
      "calibrate", "hand-eye (camera-arm) calibration from AprilTag board views");
  calibrate->add_option("config", calibrate_args.config,
                        "calibration config YAML (docs/calibration.md)");
  calibrate->add_option("-o,--output", calibrate_args.output,
                        "result YAML (overrides the config's output)");
  calibrate->add_flag(
      "--monte-carlo", calibrate_args.monte_carlo,
      "evaluate the solver against OpenCV's methods on synthetic data (docs/accuracy.md)");
  calibrate->add_option("--trials", calibrate_args.trials, "Monte-Carlo trials per row")
      ->check(CLI::Range(1, 100000));
  calibrate->add_option("--seed", calibrate_args.seed, "Monte-Carlo seed");

  cli::GroundtruthArgs groundtruth_args;
  CLI::App* groundtruth =
      app.add_subcommand("groundtruth", "door ground truth from AprilTags into groundtruth.json");
  groundtruth
      ->add_option("layout", groundtruth_args.layout, "door tag layout YAML (docs/groundtruth.md)")
      ->required();
  groundtruth->add_option("--input", groundtruth_args.input, "dataset folder")->required();
  groundtruth->add_option("--out", groundtruth_args.out,
                          "file to write (default: INPUT/groundtruth.json)");
  groundtruth->add_flag(
      "--force", groundtruth_args.force,
      "replace a groundtruth.json not written by lintel groundtruth (kept as .bak)");
  groundtruth->add_flag("-q,--quiet", groundtruth_args.quiet, "no progress line");

  const cli::BatchCommands batch_commands(app);

  // `lintel ros` takes ROS's own "from:=to" arguments (topic remaps; roslaunch adds __name:=
  // and __log:=) beside its options: they go to ros::init, not to the option parser.
  std::vector<char*> args(argv, argv + argc);
  if (argc > 1 && std::string(argv[1]) == "ros") {
    std::vector<char*> kept;
    for (char* arg : args) {
      if (std::string(arg).find(":=") != std::string::npos) {
        ros_args.ros_remappings.emplace_back(arg);
      } else {
        kept.push_back(arg);
      }
    }
    args = kept;
  }
  try {
    app.parse(static_cast<int>(args.size()), args.data());
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? cli::kExitOk : cli::kExitConfig;
  }

  graph::Registry registry;
  register_all(registry);
#ifdef LINTEL_WITH_ROS
  ros1::register_ros(registry);
#endif
  try {
    if (*run) return cli::run(registry, run_args);
    if (*ros) return cli::run(registry, ros_args);
    if (batch_commands.selected()) return batch_commands.run(registry, argc, argv);
    if (*validate) return cli::validate(registry, validate_args);
    if (*graph) return cli::graph_dot(registry, graph_args, graph_output);
    if (*nodes) return cli::nodes(registry, markdown, nodes_output);
    if (*sim) return cli::sim(sim_args);
    if (*eval) return cli::eval(eval_args);
    if (*calibrate) return cli::calibrate(calibrate_args);
    if (*groundtruth) return cli::groundtruth_tags(groundtruth_args);
    if (*convert) return cli::convert(convert_args);
  } catch (const std::exception& e) {
    std::cerr << "lintel: error: " << e.what() << "\n";
    return cli::kExitProcessing;
  }
  return cli::kExitConfig;
}
