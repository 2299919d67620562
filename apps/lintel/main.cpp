// lintel: run, validate and draw door-detection pipelines.
#include <CLI/CLI.hpp>
#include <iostream>

#include "apps/lintel/commands.hpp"
#include "nodes/register_all.hpp"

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

int main(int argc, char** argv) {
  using namespace lintel;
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
  run->add_flag("-q,--quiet", run_args.quiet, "no progress line");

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

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? cli::kExitOk : cli::kExitConfig;
  }

  graph::Registry registry;
  register_all(registry);
  try {
    if (*run) return cli::run(registry, run_args);
    if (*validate) return cli::validate(registry, validate_args);
    if (*graph) return cli::graph_dot(registry, graph_args, graph_output);
    if (*nodes) return cli::nodes(registry, markdown, nodes_output);
  } catch (const std::exception& e) {
    std::cerr << "lintel: error: " << e.what() << "\n";
    return cli::kExitProcessing;
  }
  return cli::kExitConfig;
}
