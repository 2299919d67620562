// Running a batch (batch.hpp): the fingerprint, resuming from the manifest, the item
// workers on one task arena, atomic outputs and the monitor thread (progress, stop).
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <oneapi/tbb/task_arena.h>
#include <oneapi/tbb/task_group.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>
#include <unordered_map>

#include "apps/lintel/batch.hpp"
#include "graph/executor.hpp"
#include "graph/pipeline.hpp"
#include "graph/validator.hpp"

namespace lintel::batch {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw BatchError(path + ": cannot read");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// What makes two runs' results comparable: the pipeline, included and robot profile text,
// the command-line values and the lintel version.
void fingerprint(const Options& options, const std::vector<std::string>& included_files,
                 Manifest& manifest) {
  nlohmann::ordered_json parts;
  parts["lintel_version"] = options.version;
  parts["pipeline"] = options.pipeline;
  parts["pipeline_sha256"] = sha256_hex(read_file(options.pipeline));
  parts["robot_profile"] = options.robot_profile;
  parts["robot_profile_sha256"] =
      options.robot_profile.empty() ? std::string() : sha256_hex(read_file(options.robot_profile));
  nlohmann::ordered_json includes = nlohmann::ordered_json::array();
  for (const std::string& file : included_files)
    includes.push_back({{"file", file}, {"sha256", sha256_hex(read_file(file))}});
  parts["includes"] = includes;
  parts["sets"] = options.sets;
  parts["vars"] = options.vars;
  std::string text;
  for (const char* key : {"lintel_version", "pipeline_sha256", "robot_profile_sha256"}) {
    text += key;
    text += '=';
    text += parts[key].get<std::string>();
    text += '\n';
  }
  for (const auto& include : includes)
    text += "include=" + include["sha256"].get<std::string>() + '\n';
  for (const auto& s : options.sets) text += "set=" + s + '\n';
  for (const auto& v : options.vars) text += "var=" + v + '\n';
  manifest.fingerprint = sha256_hex(text);
  manifest.fingerprint_parts = std::move(parts);
}

std::string describe_difference(const nlohmann::ordered_json& before,
                                const nlohmann::ordered_json& now) {
  std::string out;
  for (const char* key :
       {"lintel_version", "pipeline_sha256", "includes", "robot_profile_sha256", "sets", "vars"}) {
    // Manifests written before includes were fingerprinted had none recorded.
    if (std::string(key) == "includes" && !before.contains(key) && now[key].empty()) continue;
    if (!before.contains(key) || before[key] != now[key]) {
      out += "\n  ";
      out += key;
      out += ": was " + (before.contains(key) ? before[key].dump() : std::string("(absent)")) +
             ", now " + now[key].dump();
    }
  }
  return out;
}

// The pipeline for one item: its input as the source's path, results into the staging
// folder, and ${batch_out} / ${batch_item} for other sinks.
std::optional<graph::Plan> item_plan(const graph::Registry& registry, const Options& options,
                                     const std::string& input, const fs::path& staging,
                                     const std::string& name, graph::Diagnostics& diagnostics,
                                     std::vector<std::string>* included_files = nullptr) {
  graph::LoadOptions load;
  load.outputs_sink_type = "io.jsonl_sink";
  const graph::Loc batch_loc{"lintel batch", 0, 0};
  load.outputs_params.push_back(
      {"path", YAML::Node((staging / "results.jsonl").string()), batch_loc, batch_loc});
  load.robot_profile = options.robot_profile;
  for (const auto& var : options.vars) {
    const auto eq = var.find('=');
    if (eq == std::string::npos || eq == 0) {
      diagnostics.error(graph::Loc{"--var " + var, 0, 0}, "expected --var name=value");
      continue;
    }
    load.vars[var.substr(0, eq)] = var.substr(eq + 1);
  }
  load.builtin_vars["input"] = input;
  load.vars["batch_out"] = staging.string();
  load.vars["batch_item"] = name;
  for (const auto& set : options.sets)
    if (auto o = graph::parse_set(set, diagnostics)) load.overrides.push_back(*o);
  load.overrides.push_back({"", "path", YAML::Node(input), graph::Loc{"--inputs", 0, 0}});
  const graph::PipelineDoc doc = graph::load_pipeline(options.pipeline, load, diagnostics);
  if (included_files) *included_files = doc.included_files;
  if (diagnostics.has_errors()) return std::nullopt;
  auto plan = graph::validate(doc, registry, diagnostics);
  if (diagnostics.has_errors()) return std::nullopt;
  return plan;
}

std::string failure_text(const graph::RunReport& report) {
  std::string text;
  if (report.failed_frames > 0) {
    text = std::to_string(report.failed_frames) + " of " + std::to_string(report.frames) +
           " frames failed";
    if (!report.failures.empty()) {
      const graph::FrameFailure& f = report.failures.front();
      text += "; first: frame " + std::to_string(f.frame) +
              (f.source.empty() ? "" : " (" + f.source + ")") + ": node '" + f.node +
              "': " + f.message;
    }
  }
  if (report.aborted)
    text += text.empty() ? "aborted (on_error: abort)" : "; aborted (on_error: abort)";
  for (const auto& e : report.finish_errors) text += (text.empty() ? "" : "; ") + e;
  return text.empty() ? std::string("the run did not complete") : text;
}

// The bytes an item's input holds (a file's size, or the files in a dataset folder), the
// estimate of its work used to order the items; 0 when it cannot be read.
std::uintmax_t input_bytes(const std::string& input) {
  std::error_code ec;
  if (!fs::is_directory(input, ec)) {
    const auto size = fs::file_size(input, ec);
    return ec ? 0 : size;
  }
  std::uintmax_t total = 0;
  for (fs::recursive_directory_iterator
           it(input, fs::directory_options::skip_permission_denied, ec),
       end;
       !ec && it != end; it.increment(ec)) {
    std::error_code size_ec;
    if (it->is_regular_file(size_ec)) {
      const auto size = it->file_size(size_ec);
      if (!size_ec) total += size;
    }
  }
  return total;
}

// An exclusive lock on OUT for this manifest, held for the run (two runs writing the same
// manifest would undo each other's records).
class OutLock {
 public:
  explicit OutLock(const fs::path& file) {
    fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw BatchError(file.string() + ": cannot create the lock file");
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw BatchError("another lintel batch is writing " + file.parent_path().string() +
                       " (lock " + file.filename().string() +
                       " is held); wait for it or use another --out");
    }
  }
  ~OutLock() { ::close(fd_); }
  OutLock(const OutLock&) = delete;
  OutLock& operator=(const OutLock&) = delete;

 private:
  int fd_ = -1;
};

class Runner {
 public:
  Runner(const graph::Registry& registry, const Options& options, const Hooks& hooks)
      : registry_(registry), options_(options), hooks_(hooks), out_(options.out) {}

  Summary run();

 private:
  void run_item(std::size_t position);
  void worker();
  void monitor();
  void stop_all();
  LiveStatus live() const;

  const graph::Registry& registry_;
  const Options& options_;
  const Hooks& hooks_;
  fs::path out_;
  fs::path manifest_path_;
  Manifest manifest_;
  std::vector<std::size_t> todo_;  // positions in manifest_.items to run
  std::atomic<std::size_t> next_{0};

  mutable std::mutex mutex_;  // manifest_, counters, running_
  std::set<graph::Executor*> running_;
  std::size_t done_ = 0, failed_ = 0, skipped_ = 0, frames_done_ = 0;
  std::vector<std::atomic<std::size_t>> live_frames_;  // per item position, while running
  std::atomic<bool> stopping_{false};
  std::atomic<bool> finished_{false};
  std::mutex wake_mutex_;  // with wake_: ends the monitor's wait as soon as the batch is done
  std::condition_variable wake_;
  std::exception_ptr fatal_;
  Clock::time_point started_;
};

LiveStatus Runner::live() const {
  LiveStatus s;
  std::lock_guard lock(mutex_);
  s.total = manifest_.items.size();
  s.done = done_;
  s.failed = failed_;
  s.skipped = skipped_;
  s.running = running_.size();
  s.frames = frames_done_;
  for (const auto& f : live_frames_) s.frames += f.load();
  s.elapsed_s = std::chrono::duration<double>(Clock::now() - started_).count();
  s.stopping = stopping_.load();
  return s;
}

void Runner::stop_all() {
  stopping_.store(true);
  std::lock_guard lock(mutex_);
  for (graph::Executor* executor : running_) executor->request_stop();
}

void Runner::monitor() {
  auto last = Clock::now();
  for (;;) {
    {
      std::unique_lock wait_lock(wake_mutex_);
      if (wake_.wait_for(wait_lock, std::chrono::milliseconds(100),
                         [this] { return finished_.load(); }))
        return;
    }
    if (!stopping_.load() && hooks_.should_stop && hooks_.should_stop()) stop_all();
    if (hooks_.on_progress &&
        std::chrono::duration<double>(Clock::now() - last).count() >= hooks_.progress_interval_s) {
      last = Clock::now();
      hooks_.on_progress(live());
    }
  }
}

void Runner::worker() {
  for (;;) {
    if (stopping_.load()) return;
    const std::size_t k = next_.fetch_add(1);
    if (k >= todo_.size()) return;
    try {
      run_item(todo_[k]);
    } catch (...) {
      std::lock_guard lock(mutex_);
      if (!fatal_) fatal_ = std::current_exception();
      stopping_.store(true);
      return;
    }
  }
}

void Runner::run_item(std::size_t position) {
  ItemRecord record;
  {
    std::lock_guard lock(mutex_);
    record = manifest_.items[position];
  }
  const fs::path staging = out_ / ".tmp" / record.name;
  const fs::path final_dir = out_ / record.name;
  std::error_code ec;
  fs::remove_all(staging, ec);
  fs::remove_all(final_dir, ec);  // a stale or damaged earlier output: never left looking complete
  fs::create_directories(staging, ec);
  if (ec) throw BatchError(staging.string() + ": cannot create: " + ec.message());

  const auto begin = Clock::now();
  record.frames = record.failed_frames = 0;
  record.outputs.clear();
  record.error.clear();
  record.status = "failed";
  bool interrupted = false;
  graph::Diagnostics diagnostics;
  std::optional<graph::Plan> plan =
      item_plan(registry_, options_, record.input, staging, record.name, diagnostics);
  if (!plan) {
    record.error = diagnostics.format();
  } else {
    graph::RunOptions run_options;
    run_options.threads = 1;  // the item's graph runs on the worker thread that took it
    run_options.progress_interval_s = 0.2;
    std::atomic<std::size_t>& live = live_frames_[position];
    run_options.on_progress = [&live](const graph::Progress& p) { live.store(p.done); };
    try {
      graph::Executor executor(*plan, run_options);
      {
        std::lock_guard lock(mutex_);
        running_.insert(&executor);
      }
      if (stopping_.load()) executor.request_stop();
      graph::RunReport report = executor.run();
      {
        std::lock_guard lock(mutex_);
        running_.erase(&executor);
      }
      record.frames = report.frames;
      record.failed_frames = report.failed_frames;
      if (report.interrupted) {
        interrupted = true;
      } else if (report.ok()) {
        record.status = "ok";
      } else {
        record.error = failure_text(report);
      }
    } catch (const graph::ConfigError& e) {
      record.error = e.diagnostics().format();
    } catch (const std::exception& e) {
      record.error = e.what();
    }
  }
  while (!record.error.empty() && record.error.back() == '\n') record.error.pop_back();
  record.seconds = std::chrono::duration<double>(Clock::now() - begin).count();

  if (interrupted) {
    record.status = "pending";
    record.error = "interrupted; the next run redoes it";
    fs::remove_all(staging, ec);
  } else if (record.status == "ok") {
    fs::rename(staging, final_dir, ec);
    if (ec) {
      record.status = "failed";
      record.error =
          "cannot rename " + staging.string() + " to " + final_dir.string() + ": " + ec.message();
    } else {
      record.outputs = describe_outputs(out_, record.name);
    }
  } else {
    record.error += "\n(partial output kept in " + staging.string() + ")";
  }

  std::lock_guard lock(mutex_);
  live_frames_[position].store(0);
  frames_done_ += record.frames;
  if (!interrupted) {
    ++done_;
    if (record.status == "failed") ++failed_;
  }
  manifest_.items[position] = record;
  write_manifest(manifest_path_, manifest_);
}

Summary Runner::run() {
  started_ = Clock::now();
  std::error_code ec;
  fs::create_directories(out_, ec);
  if (ec) throw BatchError("--out " + out_.string() + ": cannot create: " + ec.message());
  const std::string name = manifest_name(options_.shard);
  manifest_path_ = out_ / name;
  OutLock lock(out_ / (".lock." + name));

  const std::vector<Item> all = list_items(options_.inputs);
  const std::vector<Item> mine = shard_items(all, options_.shard);
  std::string names;
  for (const Item& item : all) names += item.name + '\n';

  manifest_.inputs = options_.inputs;
  manifest_.shard = options_.shard;
  manifest_.total_items = all.size();
  manifest_.items_sha256 = sha256_hex(names);

  // The pipeline is checked once here, so a mistake in it stops the batch instead of
  // failing every item with the same message.
  std::vector<std::string> included_files;
  {
    graph::Diagnostics diagnostics;
    const std::string probe_input = all.front().input;
    // Loading and validating only: nothing is written to the staging path given here.
    if (!item_plan(registry_, options_, probe_input, out_ / ".tmp" / ".check", all.front().name,
                   diagnostics, &included_files))
      throw BatchError(diagnostics.format() + options_.pipeline + ": the pipeline has errors");
  }
  fingerprint(options_, included_files, manifest_);

  std::optional<Manifest> previous;
  try {
    previous = read_manifest(manifest_path_);
  } catch (const BatchError& e) {
    if (!options_.force)
      throw BatchError(std::string(e.what()) + "; remove it or pass --force to start over");
  }
  if (previous && previous->fingerprint != manifest_.fingerprint && !options_.force)
    throw BatchError(
        manifest_path_.string() +
        " was written by a run with a different pipeline, "
        "parameters or lintel version:" +
        describe_difference(previous->fingerprint_parts, manifest_.fingerprint_parts) +
        "\nResuming would mix results of both. Use another --out folder, or pass --force "
        "to discard the earlier results and start over.");
  const bool reuse = previous && previous->fingerprint == manifest_.fingerprint;

  std::unordered_map<std::string, const ItemRecord*> earlier;
  if (reuse)
    for (const ItemRecord& old : previous->items) earlier[old.name] = &old;
  for (const Item& item : mine) {
    ItemRecord record;
    record.name = item.name;
    record.input = item.input;
    record.index = item.index;
    const auto found = earlier.find(item.name);
    if (found != earlier.end() && found->second->input == item.input && found->second->complete()) {
      std::string why;
      if (outputs_intact(out_, *found->second, why)) {
        record = *found->second;
        record.index = item.index;
        record.status = "skipped";
      } else {
        record.error = "redone: " + why;
      }
    }
    manifest_.items.push_back(std::move(record));
  }
  live_frames_ = std::vector<std::atomic<std::size_t>>(manifest_.items.size());
  for (std::size_t i = 0; i < manifest_.items.size(); ++i) {
    if (manifest_.items[i].status == "skipped") {
      ++skipped_;
      ++done_;
    } else {
      todo_.push_back(i);
    }
  }
  // Largest items first: with few items per worker, a large one started last would run alone
  // at the end (the manifest keeps the sorted order; only the start order changes).
  std::vector<std::uintmax_t> work(manifest_.items.size(), 0);
  for (std::size_t i : todo_) work[i] = input_bytes(manifest_.items[i].input);
  std::stable_sort(todo_.begin(), todo_.end(),
                   [&](std::size_t a, std::size_t b) { return work[a] > work[b]; });
  write_manifest(manifest_path_, manifest_);

  // A stop asked for before the first item starts (the monitor polls only every 100 ms, and a
  // batch of short items can end sooner) leaves every item pending.
  if (hooks_.should_stop && hooks_.should_stop()) stopping_.store(true);
  std::thread monitor_thread([this] { monitor(); });
  {
    const int jobs = std::max(1, options_.jobs);
    tbb::task_arena arena(jobs);
    arena.execute([&] {
      tbb::task_group group;
      const int workers =
          static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(jobs), todo_.size()));
      for (int w = 0; w < workers; ++w) group.run([this] { worker(); });
      group.wait();
    });
  }
  {
    std::lock_guard wake_lock(wake_mutex_);
    finished_.store(true);
  }
  wake_.notify_all();
  monitor_thread.join();
  if (fatal_) std::rethrow_exception(fatal_);
  if (hooks_.on_progress) hooks_.on_progress(live());

  Summary summary;
  summary.manifest = manifest_path_.string();
  summary.total = manifest_.items.size();
  summary.interrupted = stopping_.load();
  summary.seconds = std::chrono::duration<double>(Clock::now() - started_).count();
  summary.frames = frames_done_;
  for (const ItemRecord& item : manifest_.items) {
    if (item.status == "ok") ++summary.ok;
    if (item.status == "skipped") ++summary.skipped;
    if (item.status == "pending") {
      ++summary.pending;
      summary.pending_items.push_back(item.name);
    }
    if (item.status == "failed") {
      ++summary.failed;
      summary.failures.push_back(item);
    }
  }
  return summary;
}

}  // namespace

Summary run_batch(const graph::Registry& registry, const Options& options, const Hooks& hooks) {
  Runner runner(registry, options, hooks);
  return runner.run();
}

}  // namespace lintel::batch
