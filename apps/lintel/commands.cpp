#include "apps/lintel/commands.hpp"

#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "graph/executor.hpp"
#include "graph/report.hpp"
#ifdef LINTEL_WITH_ROS
#include "ros/frames.hpp"
#include "ros/publisher.hpp"
#include "ros/register.hpp"
#endif

namespace lintel::cli {
namespace {

namespace fs = std::filesystem;

// Where `--robot NAME` is looked for: beside the pipeline, then ./pipelines/robots, then
// the source tree this binary was built from.
std::string find_robot_profile(const std::string& robot, const std::string& pipeline,
                               graph::Diagnostics& diagnostics) {
  if (robot.empty()) return {};
  if (robot.find('/') != std::string::npos || fs::path(robot).extension() == ".yaml") return robot;
  std::vector<fs::path> candidates;
  if (!pipeline.empty()) candidates.push_back(fs::path(pipeline).parent_path() / "robots");
  candidates.push_back(fs::path("pipelines") / "robots");
  candidates.push_back(fs::path(LINTEL_SOURCE_DIR) / "pipelines" / "robots");
  for (const auto& folder : candidates) {
    const fs::path file = folder / (robot + ".yaml");
    if (fs::exists(file)) return file.string();
  }
  std::string searched;
  for (const auto& folder : candidates) searched += " " + folder.string();
  diagnostics.error(graph::Loc{"--robot", 0, 0},
                    "no robot profile '" + robot + ".yaml' in:" + searched);
  return {};
}

std::vector<double> parse_pose(const std::string& text, graph::Diagnostics& diagnostics) {
  std::vector<double> values;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    try {
      std::size_t used = 0;
      values.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      diagnostics.error(graph::Loc{"--sensor-pose", 0, 0}, "'" + item + "' is not a number");
      return {};
    }
  }
  if (values.size() != 6)
    diagnostics.error(graph::Loc{"--sensor-pose", 0, 0},
                      "expected 6 numbers x,y,z,roll_deg,pitch_deg,yaw_deg, got " +
                          std::to_string(values.size()));
  return values;
}

struct Prepared {
  graph::Diagnostics diagnostics;
  std::optional<graph::Plan> plan;
  std::string pipeline;
};

// Loads and validates, with the application's own values (input, output, pose) applied
// as overrides so that mistakes in them are reported like any other.
// Where the source reads: files as the pipeline says, a ROS 1 bag, or a live master.
enum class RosInput { None, Bag, Live };

Prepared prepare(const graph::Registry& registry, const PipelineArgs& args,
                 std::vector<graph::Override> app_overrides, const std::string& output = {},
                 RosInput ros_input = RosInput::None) {
  Prepared out;
  graph::LoadOptions options;
  options.outputs_sink_type = ros_input == RosInput::Live ? "ros.publisher" : "io.jsonl_sink";
  if (!output.empty()) {
    const graph::Loc loc{"--output", 0, 0};
    options.outputs_params.push_back({"path", YAML::Node(output), loc, loc});
    // --output x.bag: results and markers into a bag (io.rosbag_sink), next to a copy of the
    // input bag's messages when the input is a bag, for replay in RViz (docs/ros.md).
    if (fs::path(output).extension() == ".bag") {
      options.outputs_sink_type = "io.rosbag_sink";
      if (ros_input == RosInput::Bag) {
        for (const graph::Override& o : app_overrides)
          if (o.node.empty() && o.param == "path")
            options.outputs_params.push_back({"input_bag", o.value, loc, loc});
      }
    }
  }
  options.robot_profile = find_robot_profile(args.robot, args.pipeline, out.diagnostics);
  out.pipeline = args.pipeline;
  if (out.pipeline.empty() && !options.robot_profile.empty())
    out.pipeline = graph::profile_pipeline(options.robot_profile, out.diagnostics);
  if (out.pipeline.empty()) {
    out.diagnostics.error(graph::Loc{"lintel", 0, 0},
                          "no pipeline given (and no robot profile naming one)");
    return out;
  }
  for (const auto& var : args.vars) {
    const auto eq = var.find('=');
    if (eq == std::string::npos || eq == 0) {
      out.diagnostics.error(graph::Loc{"--var " + var, 0, 0}, "expected --var name=value");
      continue;
    }
    options.vars[var.substr(0, eq)] = var.substr(eq + 1);
  }
  for (const auto& set : args.sets)
    if (auto o = graph::parse_set(set, out.diagnostics)) options.overrides.push_back(*o);
  options.builtin_vars["input"] = ".";
  for (auto& o : app_overrides) {
    if (o.node.empty() && o.param == "path" && o.value.IsScalar())
      options.builtin_vars["input"] = o.value.Scalar();
    options.overrides.push_back(std::move(o));
  }
  if (!fs::exists(out.pipeline)) {
    out.diagnostics.error(graph::Loc{out.pipeline, 0, 0}, "pipeline file not found");
    return out;
  }
  graph::PipelineDoc doc = graph::load_pipeline(out.pipeline, options, out.diagnostics);
  if (ros_input != RosInput::None && !out.diagnostics.has_errors()) {
#ifdef LINTEL_WITH_ROS
    if (!ros1::use_ros_source(doc, registry, ros_input == RosInput::Live, out.diagnostics))
      return out;
#else
    out.diagnostics.error(graph::Loc{"lintel", 0, 0},
                          "this lintel was built without ROS 1, so it reads no bags and runs no "
                          "live node: install Debian's ROS 1 packages (bash scripts/setup.sh "
                          "installs them) and rebuild (docs/ros.md)");
    return out;
#endif
  }
  out.plan = graph::validate(doc, registry, out.diagnostics);
  return out;
}

void print_diagnostics(const graph::Diagnostics& diagnostics) {
  std::cerr << diagnostics.format();
}

std::atomic<graph::Executor*> g_running{nullptr};

extern "C" void on_interrupt(int) {
  if (graph::Executor* executor = g_running.load()) executor->request_stop();
#ifdef LINTEL_WITH_ROS
  ros1::request_live_stop();  // a live source waiting for a message returns at once
#endif
}

std::string progress_line(const graph::Progress& p) {
  char text[200];
  const double rate = p.elapsed_s > 0 ? static_cast<double>(p.done) / p.elapsed_s : 0.0;
  if (p.total && *p.total > 0) {
    const double eta =
        rate > 0 ? static_cast<double>(*p.total - std::min(*p.total, p.done)) / rate : 0;
    std::snprintf(text, sizeof text,
                  "frames %zu/%zu (%3.0f%%)  %.1f frames/s  ETA %.0f s  %zu failed", p.done,
                  *p.total, 100.0 * static_cast<double>(p.done) / static_cast<double>(*p.total),
                  rate, eta, p.failed);
  } else {
    std::snprintf(text, sizeof text, "frames %zu  %.1f frames/s  %zu failed", p.done, rate,
                  p.failed);
  }
  return text;
}

// A short look at what was written: the first lines of the results file.
void print_results_preview(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::size_t lines = 0;
  while (std::getline(in, line)) {
    if (lines < 5) std::cout << (line.size() > 200 ? line.substr(0, 197) + "..." : line) << "\n";
    ++lines;
  }
  if (lines > 5) std::cout << "... (" << lines - 5 << " more lines)\n";
}

}  // namespace

bool is_bag(const std::string& input) {
  return fs::path(input).extension() == ".bag";
}

// `lintel ros`: ROS is initialised (and the master found) before the graph subscribes.
class LiveSession {
 public:
  LiveSession(const RunArgs& args) {
    if (!args.live) return;
#ifdef LINTEL_WITH_ROS
    std::string error;
    if (!ros1::init_ros("lintel", args.ros_remappings, args.master_timeout_s, &error)) {
      error_ = error;
      return;
    }
    ros1::set_live_frame_limit(args.max_frames);
    started_ = true;
#else
    error_ = "this lintel was built without ROS 1 (docs/ros.md)";
#endif
  }
  ~LiveSession() {
#ifdef LINTEL_WITH_ROS
    if (started_) ros1::shutdown_ros();
#endif
  }
  const std::string& error() const {
    return error_;
  }

 private:
  std::string error_;
  bool started_ = false;
};

int run(const graph::Registry& registry, const RunArgs& args) {
  graph::Diagnostics early;
  std::vector<graph::Override> app;
  if (!args.input.empty())
    app.push_back({"", "path", YAML::Node(args.input), graph::Loc{"--input", 0, 0}});
  const RosInput ros_input =
      args.live ? RosInput::Live : (is_bag(args.input) ? RosInput::Bag : RosInput::None);
  const LiveSession live(args);
  if (!live.error().empty()) {
    std::cerr << "lintel: error: " << live.error() << "\n";
    return kExitConfig;
  }
  PipelineArgs pipeline_args = args.pipeline;
#ifdef LINTEL_WITH_ROS
  if (args.live) {  // ROS private parameters ~set and ~var, before the command line's
    try {
      std::vector<std::string> sets = ros1::private_param_strings("set");
      std::vector<std::string> vars = ros1::private_param_strings("var");
      sets.insert(sets.end(), pipeline_args.sets.begin(), pipeline_args.sets.end());
      vars.insert(vars.end(), pipeline_args.vars.begin(), pipeline_args.vars.end());
      pipeline_args.sets = std::move(sets);
      pipeline_args.vars = std::move(vars);
    } catch (const ros1::RosError& e) {
      std::cerr << "lintel: error: " << e.what() << "\n";
      return kExitConfig;
    }
  }
#endif
  if (!args.sensor_pose.empty()) {
    YAML::Node list(YAML::NodeType::Sequence);
    for (double v : parse_pose(args.sensor_pose, early)) list.push_back(v);
    app.push_back({"", "sensor_pose", list, graph::Loc{"--sensor-pose", 0, 0}});
  }
  Prepared prepared = prepare(registry, pipeline_args, std::move(app), args.output, ros_input);
  for (const auto& d : early.items()) prepared.diagnostics.error(d.loc, d.message);
  print_diagnostics(prepared.diagnostics);
  if (!prepared.plan || prepared.diagnostics.has_errors()) return kExitConfig;
  const graph::Plan& plan = *prepared.plan;
  const bool has_results = std::any_of(plan.nodes.begin(), plan.nodes.end(),
                                       [](const auto& n) { return n.id == "results"; });
  if (has_results && args.output.empty() && !args.live) {
    std::cerr << "lintel: error: " << prepared.pipeline
              << " has outputs: give the results file with --output FILE\n";
    return kExitConfig;
  }
  if (!has_results && !args.output.empty()) {
    std::cerr << "lintel: error: " << prepared.pipeline
              << " has no 'outputs:' section, so --output has nothing to write\n";
    return kExitConfig;
  }

  graph::RunOptions options;
  options.threads = args.threads;
  options.profile = args.profile;
  options.max_in_flight = args.max_in_flight;
  if (!args.on_error.empty())
    options.on_error = args.on_error == "abort" ? graph::OnError::Abort : graph::OnError::Skip;
  options.node_timeout_s = args.node_timeout_s;
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  if (!args.quiet) {
    options.progress_interval_s = tty ? 0.5 : 10.0;
    options.on_progress = [tty](const graph::Progress& p) {
      std::cerr << (tty ? "\r" : "") << progress_line(p) << (tty ? "   " : "\n") << std::flush;
    };
  }

  std::unique_ptr<graph::Executor> executor;
  try {
    executor = std::make_unique<graph::Executor>(plan, options);
  } catch (const graph::ConfigError& e) {
    print_diagnostics(e.diagnostics());
    return kExitConfig;
  }
  g_running.store(executor.get());
  auto previous = std::signal(SIGINT, on_interrupt);
  const graph::RunReport report = executor->run();
  std::signal(SIGINT, previous);
  g_running.store(nullptr);
  if (!args.quiet && tty) std::cerr << "\n";

  const std::size_t shown = std::min<std::size_t>(report.failures.size(), 20);
  for (std::size_t i = 0; i < shown; ++i) {
    const auto& f = report.failures[i];
    std::cerr << "lintel: frame " << f.frame << (f.source.empty() ? "" : " (" + f.source + ")")
              << ": node '" << f.node << "': " << f.message << "\n";
  }
  if (report.failures.size() > shown)
    std::cerr << "lintel: ... and " << report.failures.size() - shown << " more failures\n";
  for (const auto& e : report.finish_errors) std::cerr << "lintel: error: " << e << "\n";

  if (args.profile) {
    std::cerr << graph::format_profile(report.profile);
    const std::string profile_file =
        (args.output.empty() ? std::string("lintel") : args.output) + ".profile.json";
    std::ofstream(profile_file) << graph::profile_json(report.profile, report);
    std::cerr << "lintel: profile written to " << profile_file << "\n";
  }
  const bool writes_file = has_results && !args.live;
  if (writes_file && !is_bag(args.output) && report.complete() && report.finish_errors.empty())
    print_results_preview(args.output);

  char timing[96];
  std::snprintf(timing, sizeof timing, "%.3f s (%.1f frames/s)", report.wall_s,
                report.wall_s > 0 ? static_cast<double>(report.frames) / report.wall_s : 0.0);
  std::cerr << "lintel: " << report.frames << " frames, " << report.failed_frames << " failed, "
            << timing;
  if (report.timed_out) {
    std::cerr << "; aborted (node timeout)";
  } else if (report.aborted) {
    std::cerr << "; aborted (on_error: abort)";
  }
  if (report.interrupted) std::cerr << "; interrupted";
#ifdef LINTEL_WITH_ROS
  if (args.live) std::cerr << "; published " << ros1::published_totals().summary();
#endif
  if (writes_file) {
    if (report.complete() && report.finish_errors.empty()) {
      std::cerr << "; results: " << args.output;
    } else {
      std::cerr << "; incomplete results left in " << args.output << ".partial";
    }
  }
  std::cerr << "\n";
  return report.ok() ? kExitOk : kExitProcessing;
}

int validate(const graph::Registry& registry, const PipelineArgs& args) {
  Prepared prepared = prepare(registry, args, {});
  print_diagnostics(prepared.diagnostics);
  if (!prepared.plan || prepared.diagnostics.has_errors()) {
    std::cerr << prepared.pipeline << ": " << prepared.diagnostics.error_count() << " error(s)\n";
    return kExitConfig;
  }
  std::cout << prepared.pipeline << ": ok (" << prepared.plan->nodes.size() << " nodes)\n";
  return kExitOk;
}

int graph_dot(const graph::Registry& registry, const PipelineArgs& args,
              const std::string& output) {
  Prepared prepared = prepare(registry, args, {});
  if (!prepared.plan || prepared.diagnostics.has_errors()) {
    print_diagnostics(prepared.diagnostics);
    return kExitConfig;
  }
  const std::string dot = graph::to_dot(*prepared.plan);
  if (output.empty()) {
    std::cout << dot;
  } else {
    std::ofstream(output) << dot;
  }
  return kExitOk;
}

int nodes(const graph::Registry& registry, bool markdown, const std::string& output) {
  std::string text;
  if (markdown) {
    text = node_reference_markdown(registry);
  } else {
    for (const auto& [name, spec] : registry.specs()) {
      char line[512];
      std::snprintf(line, sizeof line, "%-28s %s\n", name.c_str(), spec.doc.c_str());
      text += line;
    }
  }
  if (output.empty()) {
    std::cout << text;
    return kExitOk;
  }
  std::ofstream out(output);
  out << text;
  if (!out) {
    std::cerr << "lintel: error: cannot write " << output << "\n";
    return kExitProcessing;
  }
  return kExitOk;
}

}  // namespace lintel::cli
