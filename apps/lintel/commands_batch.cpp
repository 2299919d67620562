// `lintel batch` and `lintel batch-merge`: options, progress bar, summary, signals.
#include "apps/lintel/commands_batch.hpp"

#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <iostream>
#include <mutex>

#include "apps/lintel/batch.hpp"
#include "apps/lintel/commands.hpp"
#include "graph/pipeline.hpp"

namespace lintel::cli {
namespace {

namespace fs = std::filesystem;

volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void on_batch_signal(int signal) {
  g_stop_signal = signal;
}

// SIGINT / SIGTERM ask the batch to stop; the handler is one-shot (SA_RESETHAND), so a
// second Ctrl-C kills the process at once (the manifest still leaves a resumable state).
void install_signal_handlers() {
  struct sigaction action {};
  action.sa_handler = on_batch_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

// `--robot NAME`: beside the pipeline, ./pipelines/robots, then the source tree (as `lintel run`).
std::string find_robot(const std::string& robot, const std::string& pipeline) {
  if (robot.empty()) return {};
  if (robot.find('/') != std::string::npos || fs::path(robot).extension() == ".yaml") {
    if (!fs::exists(robot)) throw batch::BatchError("--robot " + robot + ": no such file");
    return robot;
  }
  std::vector<fs::path> candidates;
  if (!pipeline.empty()) candidates.push_back(fs::path(pipeline).parent_path() / "robots");
  candidates.push_back(fs::path("pipelines") / "robots");
  candidates.push_back(fs::path(LINTEL_SOURCE_DIR) / "pipelines" / "robots");
  std::string searched;
  for (const auto& folder : candidates) {
    const fs::path file = folder / (robot + ".yaml");
    if (fs::exists(file)) return file.string();
    searched += " " + folder.string();
  }
  throw batch::BatchError("--robot: no robot profile '" + robot + ".yaml' in:" + searched);
}

std::string shell_quote(const std::string& word) {
  if (!word.empty() && word.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                              "0123456789_-./=:,+@%") == std::string::npos)
    return word;
  std::string out = "'";
  for (char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string format_seconds(double s) {
  char text[32];
  if (s >= 3600) {
    std::snprintf(text, sizeof text, "%dh%02dm", static_cast<int>(s / 3600),
                  static_cast<int>(s / 60) % 60);
  } else if (s >= 60) {
    std::snprintf(text, sizeof text, "%dm%02ds", static_cast<int>(s / 60),
                  static_cast<int>(s) % 60);
  } else {
    std::snprintf(text, sizeof text, "%.0fs", s);
  }
  return text;
}

// "[#######.......] 7/20 items  0.9 items/s  412 frames/s  ETA 14s  1 failed  2 running"
std::string progress_text(const batch::LiveStatus& s, bool bar) {
  std::string text;
  const double fraction =
      s.total ? static_cast<double>(s.done) / static_cast<double>(s.total) : 1.0;
  if (bar) {
    constexpr int kWidth = 24;
    const int filled = static_cast<int>(fraction * kWidth);
    text = "[" + std::string(static_cast<std::size_t>(filled), '#') +
           std::string(static_cast<std::size_t>(kWidth - filled), '.') + "] ";
  }
  const std::size_t ran = s.done - s.skipped;  // items this run finished (rate excludes skipped)
  const double item_rate = s.elapsed_s > 0 ? static_cast<double>(ran) / s.elapsed_s : 0.0;
  const double frame_rate = s.elapsed_s > 0 ? static_cast<double>(s.frames) / s.elapsed_s : 0.0;
  char line[256];
  std::snprintf(line, sizeof line,
                "%zu/%zu items  %.2f items/s  %.1f frames/s  ETA %s  %zu failed  %zu running",
                s.done, s.total, item_rate, frame_rate,
                item_rate > 0
                    ? format_seconds(static_cast<double>(s.total - s.done) / item_rate).c_str()
                    : "?",
                s.failed, s.running);
  text += line;
  if (s.skipped) text += "  (" + std::to_string(s.skipped) + " already done)";
  if (s.stopping) text += "  stopping";
  return text;
}

void print_failures(const batch::Summary& summary) {
  for (const auto& item : summary.failures)
    std::cerr << "lintel batch: FAILED " << item.name << " (" << item.input << "): " << item.error
              << "\n";
  if (!summary.pending_items.empty()) {
    std::cerr << "lintel batch: not done:";
    for (std::size_t i = 0; i < summary.pending_items.size() && i < 20; ++i)
      std::cerr << " " << summary.pending_items[i];
    if (summary.pending_items.size() > 20)
      std::cerr << " ... (" << summary.pending_items.size() << ")";
    std::cerr << "\n";
  }
}

}  // namespace

int batch(const graph::Registry& registry, const BatchArgs& args, const std::string& command_line) {
  batch::Options options;
  try {
    options.robot_profile = find_robot(args.robot, args.pipeline);
    options.pipeline = args.pipeline;
    if (options.pipeline.empty() && !options.robot_profile.empty()) {
      graph::Diagnostics diagnostics;
      options.pipeline = graph::profile_pipeline(options.robot_profile, diagnostics);
      if (diagnostics.has_errors()) throw batch::BatchError(diagnostics.format());
    }
    if (options.pipeline.empty())
      throw batch::BatchError("no pipeline given (and no robot profile naming one)");
    if (!fs::exists(options.pipeline))
      throw batch::BatchError(options.pipeline + ": pipeline file not found");
    if (!args.shard.empty()) options.shard = batch::parse_shard(args.shard);
  } catch (const batch::BatchError& e) {
    std::cerr << "lintel batch: error: " << e.what() << "\n";
    return kExitConfig;
  }
  options.sets = args.sets;
  options.vars = args.vars;
  options.inputs = args.inputs;
  options.out = args.out;
  options.jobs = args.jobs;
  options.force = args.force;
  options.version = LINTEL_VERSION;

  const bool tty = ::isatty(STDERR_FILENO) != 0;
  batch::Hooks hooks;
  hooks.should_stop = [] { return g_stop_signal != 0; };
  bool told_stopping = false;
  std::mutex print;
  if (!args.quiet) {
    hooks.progress_interval_s = tty ? 0.25 : 5.0;
    hooks.on_progress = [&](const batch::LiveStatus& s) {
      std::lock_guard lock(print);
      if (s.stopping && !told_stopping) {
        told_stopping = true;
        std::cerr << (tty ? "\n" : "") << "lintel batch: stopping (signal): no new items; "
                  << "running items are cancelled after their current frame\n";
      }
      std::cerr << (tty ? "\r" : "lintel batch: ") << progress_text(s, tty)
                << (tty ? "\x1b[K" : "\n") << std::flush;
    };
  }
  install_signal_handlers();
  batch::Summary summary;
  try {
    summary = batch::run_batch(registry, options, hooks);
  } catch (const batch::BatchError& e) {
    std::cerr << (tty && !args.quiet ? "\n" : "") << "lintel batch: error: " << e.what() << "\n";
    return kExitConfig;
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (tty && !args.quiet) std::cerr << "\n";

  print_failures(summary);
  char timing[128];
  std::snprintf(timing, sizeof timing, "%zu frames in %.2f s (%.1f frames/s)", summary.frames,
                summary.seconds,
                summary.seconds > 0 ? static_cast<double>(summary.frames) / summary.seconds : 0.0);
  std::cerr << "lintel batch: " << summary.total << " items: " << summary.ok << " ok, "
            << summary.skipped << " already done, " << summary.failed << " failed, "
            << summary.pending << " not done; " << timing << "; manifest: " << summary.manifest
            << "\n";
  if (summary.interrupted)
    std::cerr
        << "lintel batch: interrupted. Finished items are kept; resume with the same command:\n  "
        << command_line << "\n";
  else if (summary.failed > 0)
    std::cerr << "lintel batch: " << summary.failed
              << " item(s) failed; fix them and re-run the same "
              << "command to redo only those\n";
  return summary.all_ok() ? kExitOk : kExitProcessing;
}

int batch_merge(const BatchMergeArgs& args) {
  batch::Summary summary;
  try {
    summary = batch::merge(args.dirs, args.out);
  } catch (const batch::BatchError& e) {
    std::cerr << "lintel batch-merge: error: " << e.what() << "\n";
    return kExitConfig;
  }
  print_failures(summary);
  std::cerr << "lintel batch-merge: " << summary.total << " items: " << summary.ok + summary.skipped
            << " ok, " << summary.failed << " failed, " << summary.pending << " not done; "
            << summary.frames << " frames; manifest: " << summary.manifest << "\n";
  return summary.all_ok() ? kExitOk : kExitProcessing;
}

BatchCommands::BatchCommands(CLI::App& app) {
  batch_ =
      app.add_subcommand("batch", "run a pipeline over many datasets or files (docs/batch.md)");
  batch_->add_option("pipeline", batch_args_.pipeline, "pipeline YAML file");
  batch_->add_option("--robot", batch_args_.robot,
                     "robot profile: NAME (pipelines/robots/NAME.yaml) or a file path");
  batch_
      ->add_option("--set", batch_args_.sets, "override a parameter: node.param=value (repeatable)")
      ->take_all();
  batch_
      ->add_option("--var", batch_args_.vars, "set a pipeline ${variable}: name=value (repeatable)")
      ->take_all();
  batch_
      ->add_option("--inputs", batch_args_.inputs,
                   "folder of dataset folders (or of files), or a list file with one path a line")
      ->required();
  batch_
      ->add_option("--out", batch_args_.out,
                   "output folder: OUT/<item>/results.jsonl and the manifest")
      ->required();
  batch_->add_option("-j,--jobs", batch_args_.jobs, "items processed side by side, one thread each")
      ->check(CLI::Range(1, 1024));
  batch_->add_option(
      "--shard", batch_args_.shard,
      "I/N: only the items whose index (sorted by name) is I mod N (e.g. a Slurm array task)");
  batch_->add_flag("--force", batch_args_.force,
                   "start over when OUT holds results of a different pipeline or parameters");
  batch_->add_flag("-q,--quiet", batch_args_.quiet, "no progress bar");

  merge_ = app.add_subcommand("batch-merge", "join the manifests of lintel batch --shard runs");
  merge_->add_option("dirs", merge_args_.dirs, "output folders of the shard runs")->required();
  merge_->add_option("--out", merge_args_.out, "folder for the merged manifest (and item folders)")
      ->required();
}

bool BatchCommands::selected() const {
  return batch_->parsed() || merge_->parsed();
}

int BatchCommands::run(const graph::Registry& registry, int argc, char** argv) const {
  if (merge_->parsed()) return batch_merge(merge_args_);
  std::string command_line;
  for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + shell_quote(argv[i]);
  return batch(registry, batch_args_, command_line);
}

}  // namespace lintel::cli
