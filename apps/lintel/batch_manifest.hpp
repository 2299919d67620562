// The batch manifest (OUT/manifest.json or OUT/manifest.shard-I-of-N.json, docs/batch.md):
// the run's fingerprint (pipeline file, robot profile, --set/--var values, lintel version)
// and one record per item: status, frames, seconds, error, and every output file with its
// size and SHA-256. Written to a temporary name, flushed and renamed, so a reader (or a run
// killed at any instant) only ever sees a whole manifest.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace lintel::batch {

// Configuration problems of a batch run or a merge (exit code 2).
class BatchError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Shard {
  int index = 0;
  int count = 1;
};

struct OutputFile {
  std::string path;  // relative to the manifest's folder: <item>/results.jsonl
  std::uint64_t bytes = 0;
  std::string sha256;
};

// ok: complete, produced by this run; skipped: complete, kept from an earlier run;
// failed: ran and failed (error says why); pending: not run yet, or interrupted.
struct ItemRecord {
  std::string name;
  std::string input;
  std::size_t index = 0;
  std::string status = "pending";
  std::size_t frames = 0;
  std::size_t failed_frames = 0;
  double seconds = 0;
  std::string error;
  std::vector<OutputFile> outputs;
  bool complete() const { return status == "ok" || status == "skipped"; }
};

struct Manifest {
  std::string fingerprint;                   // SHA-256 of the parts below
  nlohmann::ordered_json fingerprint_parts;  // what went into it, for the mismatch message
  std::string inputs;
  Shard shard;
  std::size_t total_items = 0;           // items before sharding
  std::string items_sha256;              // SHA-256 of the sorted names of all items
  std::vector<std::string> merged_from;  // batch-merge: the shard manifests joined
  std::vector<ItemRecord> items;         // this shard's items, by index
};

std::string sha256_hex(std::string_view data);
// Throws BatchError when the file cannot be read.
std::string sha256_file(const std::filesystem::path& file);

nlohmann::ordered_json to_json(const Manifest& manifest);
// Throws BatchError naming the file for malformed content.
Manifest manifest_from_json(const nlohmann::json& json, const std::string& file);
std::optional<Manifest> read_manifest(const std::filesystem::path& file);  // nullopt: absent
void write_manifest(const std::filesystem::path& file, const Manifest& manifest);

// Every regular file under root/<item>, sorted, with sizes and hashes.
std::vector<OutputFile> describe_outputs(const std::filesystem::path& root,
                                         const std::string& item);
// True when every recorded output exists under root with its size and hash (and nothing
// recorded is missing); otherwise false and `why` says what differs.
bool outputs_intact(const std::filesystem::path& root, const ItemRecord& item, std::string& why);

}  // namespace lintel::batch
