// Helpers of the batch tests: running the lintel program as a child process, the simulated
// datasets they share (made once per build folder, under a lock, since ctest runs the test
// cases as separate processes), and reading manifests and results folders.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace lintel::testing::batch {

struct Result {
  int exit_code = -1;  // -1: killed by a signal
  std::string err;     // stderr
};

// Runs LINTEL_BINARY with `args` (stdout discarded, stderr captured), from the source folder.
Result lintel(const std::vector<std::string>& args);

// Starts LINTEL_BINARY with `args` and returns at once; stderr goes to `err_file`.
pid_t spawn_lintel(const std::vector<std::string>& args, const std::filesystem::path& err_file);
// waitpid; the exit code, or -signal when killed by one.
int wait_child(pid_t pid);

// A folder of `count` good simulated datasets (FRAMES frames each) named seq_0 ... and, with
// `corrupt`, one more whose sensor.yaml is not YAML. Made once and reused.
std::filesystem::path datasets(int count, bool corrupt);
constexpr int kFrames = 4;

std::string pipeline();  // pipelines/wheelchair_kinect.yaml

nlohmann::json read_json(const std::filesystem::path& file);
// item name -> status, from OUT/manifest*.json
std::map<std::string, std::string> statuses(const std::filesystem::path& manifest);
// <item>/<file> -> content for every file under OUT/<item>/ (not the manifests, .tmp, locks).
std::map<std::string, std::string> results(const std::filesystem::path& out);

}  // namespace lintel::testing::batch
