// Data subcommands: `lintel sim` (simulated datasets with ground truth), `lintel eval`
// (score results against ground truth) and `lintel convert` (recordings -> dataset folders).
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iostream>

#include "apps/lintel/commands.hpp"
#include "groundtruth/convert.hpp"
#include "groundtruth/eval.hpp"
#include "sim/simulate.hpp"

namespace lintel::cli {

int sim(const SimArgs& args) {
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
    return kExitOk;
  } catch (const sim::SimError& e) {
    std::cerr << "lintel sim: error: " << e.what() << "\n";
    return kExitConfig;
  }
}

int eval(const EvalArgs& args) {
  groundtruth::EvalOptions options;
  options.report_dir = args.report_dir;
  options.iou_threshold = args.iou;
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

int convert(const ConvertArgs& args) {
  try {
    int frames = 0;
    std::vector<std::string> dropped;
    if (args.kind == "images") {
      frames = groundtruth::convert_image_folder(args.input, args.out, args.intrinsics);
    } else {
      auto result =
          groundtruth::convert_depth_folder(args.input, args.intrinsics, args.poses, args.out);
      frames = result.written;
      dropped = std::move(result.dropped);
    }
    for (const std::string& file : dropped)
      std::cerr << "lintel convert: warning: " << file
                << ": no valid depth value (all zero, NaN or beyond 65.535 m); frame dropped\n";
    std::cout << "lintel convert: " << frames << " frames written to " << args.out;
    if (!dropped.empty()) std::cout << "; " << dropped.size() << " dropped (no valid depth)";
    std::cout << "\n";
    return kExitOk;
  } catch (const std::runtime_error& e) {
    std::cerr << "lintel convert: error: " << e.what() << "\n";
    return kExitConfig;
  }
}

}  // namespace lintel::cli
