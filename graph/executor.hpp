// Runs a validated Plan on a tbb::flow::graph.
//
// Per frame: the source emits one bundle; a limiter admits at most max_in_flight frames;
// each node is a function_node (unlimited for stateless nodes, serial behind a sequencer
// for serial ones, so they see frames in order); nodes with several producers sit behind
// key-matching joins on the frame's sequence number; all terminal nodes join into a
// final stage that releases the limiter. Every node emits a bundle for every frame, a
// failed one if anything upstream failed, so joins and sequencers never stall.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "graph/validator.hpp"

namespace lintel::graph {

struct FrameFailure {
  std::uint64_t seq = 0;
  std::int64_t frame = 0;
  std::string source;
  std::string node;
  std::string message;
};

struct NodeStats {
  std::string id;
  std::string type;
  std::size_t count = 0;
  double mean_ms = 0, p50_ms = 0, p95_ms = 0, max_ms = 0;
};

struct Progress {
  std::size_t done = 0;
  std::size_t failed = 0;
  std::optional<std::size_t> total;
  double elapsed_s = 0;
};

struct RunOptions {
  std::optional<std::int64_t> max_in_flight;  // overrides the pipeline's value
  std::optional<OnError> on_error;            // overrides the pipeline's value
  int threads = 0;                            // 0: all cores
  bool profile = false;
  // Called from the final stage, at most every progress_interval_s and once at the end.
  std::function<void(const Progress&)> on_progress;
  double progress_interval_s = 1.0;
  // Watchdog (overrides the pipeline's node_timeout_s; 0 = no limit): a node, or the source,
  // that spends longer than this on one frame fails the run with "exceeded the node timeout
  // of T s" for that node and frame, whatever on_error says. If that call still has not
  // returned hang_grace_s later, the graph can never drain (a running C++ call cannot be
  // cancelled): on_hang is called from the watchdog thread, then the failure is printed to
  // stderr and the process ends with std::_Exit(1) -- sinks never commit, so outputs stay
  // *.partial.
  std::optional<double> node_timeout_s;
  double hang_grace_s = 2.0;
  std::function<void(const FrameFailure&)> on_hang;
};

struct RunReport {
  std::size_t frames = 0;                  // frames that went through the whole graph
  std::size_t failed_frames = 0;           // of those, frames with a failure (skipped or aborted)
  std::vector<FrameFailure> failures;      // one per failing node and frame, in the order seen
  std::vector<std::string> finish_errors;  // sinks that could not commit their output
  bool aborted = false;                    // on_error: abort after a failure, or a node timeout
  bool timed_out = false;                  // a node exceeded node_timeout_s (aborted is set too)
  bool interrupted = false;                // request_stop() before the source was exhausted
  std::size_t peak_in_flight = 0;
  double wall_s = 0;
  std::vector<NodeStats> profile;  // per node (empty unless RunOptions::profile)

  bool complete() const { return !aborted && !interrupted; }
  bool ok() const { return failed_frames == 0 && finish_errors.empty() && complete(); }
};

class Executor {
 public:
  // Instantiates every node; a node that rejects its parameters (e.g. a missing input
  // file) throws ConfigError naming the node and its location.
  Executor(const Plan& plan, RunOptions options);
  ~Executor();
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  RunReport run();
  // Asks the source to stop after the current frame (thread-safe; e.g. from SIGINT).
  void request_stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lintel::graph
