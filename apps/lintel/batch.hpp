// `lintel batch`: one pipeline over many inputs (docs/batch.md). The items are the entries
// of a folder or the lines of a list file, sorted by name; each runs as an independent graph
// instance, N of them side by side on one tbb::task_arena of concurrency N. Outputs go to
// OUT/.tmp/<item>/ and are renamed to OUT/<item>/ only when the item completed; a manifest
// (batch_manifest.hpp), rewritten atomically after every item, records each item's status
// and the size and SHA-256 of its output files, so a re-run resumes where the last stopped
// (also after kill -9) and `--shard I/N` runs can be joined by `lintel batch-merge`.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/lintel/batch_manifest.hpp"
#include "graph/registry.hpp"

namespace lintel::batch {

// "I/N" with 0 <= I < N; throws BatchError otherwise.
Shard parse_shard(const std::string& text);

struct Item {
  std::string name;       // the entry's file name: the output folder OUT/<name>
  std::string input;      // path given to the pipeline's source (its `path` parameter)
  std::size_t index = 0;  // position in the sorted list of all items (before sharding)
};

// The items of `inputs`: a folder -> its sub-folders (dataset folders), or, when it has
// none, its files; hidden entries and `*.partial` (unfinished `lintel sim` output) are left
// out. A file -> a list, one path per line (relative paths are relative to the list's
// folder; blank lines and lines starting with # are ignored). Sorted by name; two items with
// the same name are refused. Throws BatchError for a missing, unreadable or empty input.
std::vector<Item> list_items(const std::string& inputs);

// The items of shard I of N: those whose index is congruent to I mod N.
std::vector<Item> shard_items(const std::vector<Item>& all, const Shard& shard);

// Manifest file name of a run: manifest.json, or manifest.shard-I-of-N.json when N > 1.
std::string manifest_name(const Shard& shard);

struct Options {
  std::string pipeline;           // pipeline YAML (resolved, e.g. from a robot profile)
  std::string robot_profile;      // resolved path or empty
  std::vector<std::string> sets;  // node.param=value
  std::vector<std::string> vars;  // name=value
  std::string inputs;
  std::string out;
  int jobs = 1;
  Shard shard;
  bool force = false;   // discard a previous run made with a different fingerprint
  std::string version;  // lintel version, part of the fingerprint
};

// What the progress bar shows.
struct LiveStatus {
  std::size_t total = 0;  // items of this run (this shard)
  std::size_t done = 0;   // finished (ok, failed, or skipped as already complete)
  std::size_t failed = 0;
  std::size_t skipped = 0;
  std::size_t running = 0;
  std::size_t frames = 0;  // frames processed by this run
  double elapsed_s = 0;
  bool stopping = false;
};

struct Summary {
  std::size_t total = 0, ok = 0, skipped = 0, failed = 0, pending = 0;
  std::size_t frames = 0;
  double seconds = 0;
  bool interrupted = false;
  std::vector<ItemRecord> failures;        // failed items, in index order
  std::vector<std::string> pending_items;  // names of items not run (or interrupted)
  std::string manifest;                    // path of the manifest written
  bool all_ok() const { return failed == 0 && pending == 0 && !interrupted; }
};

struct Hooks {
  // Polled about every 100 ms from a monitor thread; true stops the batch (SIGINT).
  std::function<bool()> should_stop;
  // Called from the monitor thread every `progress_interval_s`, and once at the end.
  std::function<void(const LiveStatus&)> on_progress;
  double progress_interval_s = 0.5;
};

// Checks the pipeline once (printing the problems to `diagnostics` text) and runs the batch.
// Throws BatchError for a configuration problem (bad pipeline, fingerprint mismatch, another
// run holding the output folder); per-item problems are recorded in the manifest instead.
Summary run_batch(const graph::Registry& registry, const Options& options, const Hooks& hooks);

// `lintel batch-merge`: joins the shard manifests found in `dirs` into OUT/manifest.json
// (copying item folders into OUT when they live elsewhere). Throws BatchError when the
// shards do not fit together (different fingerprints, overlaps, a missing shard); items
// that are failed or pending are reported in the returned summary.
Summary merge(const std::vector<std::string>& dirs, const std::string& out);

}  // namespace lintel::batch
