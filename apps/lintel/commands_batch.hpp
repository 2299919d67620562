// `lintel batch` and `lintel batch-merge` (docs/batch.md): their command-line options and
// what they print (progress bar, summary, how to resume). The work is in batch.hpp.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "graph/registry.hpp"

namespace lintel::cli {

struct BatchArgs {
  std::string pipeline;
  std::string robot;
  std::vector<std::string> sets;
  std::vector<std::string> vars;
  std::string inputs;
  std::string out;
  int jobs = 1;
  std::string shard;  // "I/N"
  bool force = false;
  bool quiet = false;
};

struct BatchMergeArgs {
  std::vector<std::string> dirs;
  std::string out;
};

// Adds both subcommands to `app`; after parsing, run() handles the one selected.
class BatchCommands {
 public:
  explicit BatchCommands(CLI::App& app);
  bool selected() const;
  // argv is used to print the command that resumes an interrupted run.
  int run(const graph::Registry& registry, int argc, char** argv) const;

 private:
  CLI::App* batch_ = nullptr;
  CLI::App* merge_ = nullptr;
  BatchArgs batch_args_;
  BatchMergeArgs merge_args_;
};

int batch(const graph::Registry& registry, const BatchArgs& args, const std::string& command_line);
int batch_merge(const BatchMergeArgs& args);

}  // namespace lintel::cli
