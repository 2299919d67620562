// `lintel groundtruth LAYOUT --input DATASET [--out FILE] [--force]`: door ground truth from
// AprilTags (docs/groundtruth.md), written as the dataset's groundtruth.json so `lintel eval`
// scores against it directly.
#include <unistd.h>

#include <filesystem>
#include <iostream>

#include "apps/lintel/commands.hpp"
#include "groundtruth/tag_groundtruth.hpp"

namespace lintel::cli {

int groundtruth_tags(const GroundtruthArgs& args) {
  namespace gt = lintel::groundtruth;
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  try {
    const gt::DoorTagLayout layout = gt::read_door_layout(args.layout);
    gt::TagGroundTruthOptions options;
    if (!args.quiet) {
      options.on_progress = [tty](int done, int total) {
        if (!tty && done != total && done % 50 != 0) return;
        std::cerr << (tty ? "\r" : "") << "lintel groundtruth: frame " << done << "/" << total
                  << (tty ? "   " : "\n") << std::flush;
      };
    }
    const gt::TagGroundTruth truth = gt::measure_door_tags(layout, args.input, options);
    if (!args.quiet && tty) std::cerr << "\n";
    const std::filesystem::path out = args.out.empty()
                                          ? std::filesystem::path(args.input) / "groundtruth.json"
                                          : std::filesystem::path(args.out);
    const auto backup = gt::write_groundtruth_file(gt::groundtruth_json(truth), out, args.force);
    int measured = 0;
    for (const auto& f : truth.frames) measured += f.measured;
    std::cout << "lintel groundtruth: " << truth.frames.size() << " frames, door '"
              << layout.door_id << "' measured in " << measured << " (no tag of the leaf seen in "
              << truth.frames.size() - static_cast<std::size_t>(measured) << ")";
    if (truth.door.found)
      std::cout << "; static door from " << truth.door.frames << " measurements, opening "
                << truth.door.opening_angle_deg << " deg (" << truth.hinge_reference << ")";
    std::cout << "; written to " << out.string() << "\n";
    if (!backup.empty())
      std::cout << "lintel groundtruth: the previous file is kept as " << backup.string() << "\n";
    if (!truth.door.found) {
      std::cerr
          << "lintel groundtruth: warning: no frame saw a tag of the leaf; the file has no door\n";
      return kExitProcessing;
    }
    return kExitOk;
  } catch (const gt::TagError& e) {
    std::cerr << "lintel groundtruth: error: " << e.what() << "\n";
    return kExitConfig;
  }
}

}  // namespace lintel::cli
