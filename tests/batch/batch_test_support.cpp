#include "tests/batch/batch_test_support.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "tests/helpers.hpp"

namespace lintel::testing::batch {
namespace fs = std::filesystem;

namespace {

std::vector<char*> argv_of(std::vector<std::string>& words) {
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  return argv;
}

}  // namespace

pid_t spawn_lintel(const std::vector<std::string>& args, const fs::path& err_file) {
  std::vector<std::string> words{LINTEL_BINARY};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv = argv_of(words);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    const int err = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int null = ::open("/dev/null", O_WRONLY);
    if (err < 0 || null < 0 || ::chdir(LINTEL_SOURCE_DIR) != 0) ::_exit(127);
    ::dup2(null, STDOUT_FILENO);
    ::dup2(err, STDERR_FILENO);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

int wait_child(pid_t pid) {
  int status = 0;
  if (::waitpid(pid, &status, 0) != pid) return -1000;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return -WTERMSIG(status);
  return -1000;
}

Result lintel(const std::vector<std::string>& args) {
  const fs::path err_file =
      fs::temp_directory_path() / ("lintel-batch-test-err-" + std::to_string(::getpid()));
  Result result;
  result.exit_code = wait_child(spawn_lintel(args, err_file));
  result.err = read_text(err_file);
  fs::remove(err_file);
  return result;
}

std::string pipeline() {
  return std::string(LINTEL_SOURCE_DIR) + "/pipelines/wheelchair_kinect.yaml";
}

fs::path datasets(int count, bool corrupt) {
  const fs::path root = fs::path(LINTEL_BATCH_TEST_DATA);
  const fs::path pool = root / "pool";
  const fs::path set = root / ("set_" + std::to_string(count) + (corrupt ? "_corrupt" : ""));
  fs::create_directories(root);
  // One process simulates; the others wait on the lock and then reuse.
  const int lock = ::open((root / ".lock").c_str(), O_RDWR | O_CREAT, 0644);
  if (lock < 0 || ::flock(lock, LOCK_EX) != 0)
    throw std::runtime_error("cannot lock " + root.string());
  for (int i = 0; i < count; ++i) {
    const fs::path dataset = pool / ("seq_" + std::to_string(i));
    if (fs::exists(dataset / "frames.csv")) continue;
    fs::remove_all(dataset);
    // Different seeds and scenarios, so the items' results differ.
    const std::string scenario =
        i % 2 == 0 ? "sim/scenarios/default.yaml" : "sim/scenarios/wheelchair_ajar_door.yaml";
    const Result r = lintel({"sim", scenario, "--out", dataset.string(), "--frames",
                             std::to_string(kFrames), "--seed", std::to_string(i + 1), "-q"});
    if (r.exit_code != 0) throw std::runtime_error("lintel sim failed: " + r.err);
  }
  if (!fs::exists(set / ".complete")) {
    fs::remove_all(set);
    fs::create_directories(set);
    for (int i = 0; i < count; ++i) {
      const std::string name = "seq_" + std::to_string(i);
      fs::create_directory_symlink(fs::absolute(pool / name), set / name);
    }
    if (corrupt) {
      // A dataset folder whose sensor.yaml is broken: the item must fail alone.
      fs::create_directories(set / "seq_bad");
      std::ofstream(set / "seq_bad" / "sensor.yaml") << "sensors: [depth\n  this is: {not yaml\n";
      std::ofstream(set / "seq_bad" / "frames.csv") << "frame,t\n0,0.0\n";
    }
    std::ofstream(set / ".complete") << "ok\n";
  }
  ::close(lock);
  return set;
}

nlohmann::json read_json(const fs::path& file) {
  return nlohmann::json::parse(read_text(file));
}

std::map<std::string, std::string> statuses(const fs::path& manifest) {
  std::map<std::string, std::string> out;
  const nlohmann::json json = read_json(manifest);  // kept alive for the loop
  for (const auto& item : json.at("items"))
    out[item.at("name").get<std::string>()] = item.at("status").get<std::string>();
  return out;
}

std::map<std::string, std::string> results(const fs::path& out) {
  std::map<std::string, std::string> files;
  for (const auto& item : fs::directory_iterator(out)) {
    const std::string name = item.path().filename().string();
    if (!item.is_directory() || name[0] == '.') continue;
    for (const auto& entry : fs::recursive_directory_iterator(item.path()))
      if (entry.is_regular_file())
        files[fs::relative(entry.path(), out).generic_string()] = read_text(entry.path());
  }
  return files;
}

}  // namespace lintel::testing::batch
