// `lintel batch-merge` (batch.hpp): joins the manifests of `lintel batch --shard I/N` runs.
#include <algorithm>
#include <map>
#include <regex>

#include "apps/lintel/batch.hpp"

namespace lintel::batch {
namespace fs = std::filesystem;

namespace {

struct ShardFile {
  fs::path dir;
  fs::path file;
  Manifest manifest;
};

std::vector<ShardFile> find_shards(const std::vector<std::string>& dirs) {
  static const std::regex pattern(R"(manifest\.shard-(\d+)-of-(\d+)\.json)");
  std::vector<ShardFile> shards;
  for (const std::string& dir : dirs) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw BatchError(dir + ": no such folder");
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir, ec))
      if (std::regex_match(entry.path().filename().string(), pattern))
        files.push_back(entry.path());
    if (files.empty())
      throw BatchError(dir +
                       ": no shard manifests (manifest.shard-I-of-N.json, written by "
                       "lintel batch --shard I/N)");
    std::sort(files.begin(), files.end());
    for (const fs::path& file : files) {
      std::optional<Manifest> manifest = read_manifest(file);
      if (!manifest) throw BatchError(file.string() + ": cannot read");
      shards.push_back({dir, file, std::move(*manifest)});
    }
  }
  return shards;
}

// Copies src (a folder) to dst through a temporary folder renamed at the end.
void copy_item(const fs::path& src, const fs::path& dst) {
  const fs::path temp = dst.parent_path() / ".tmp" / dst.filename();
  std::error_code ec;
  fs::remove_all(temp, ec);
  fs::create_directories(temp.parent_path(), ec);
  fs::copy(src, temp, fs::copy_options::recursive, ec);
  if (ec)
    throw BatchError("cannot copy " + src.string() + " to " + temp.string() + ": " + ec.message());
  fs::remove_all(dst, ec);
  fs::rename(temp, dst, ec);
  if (ec)
    throw BatchError("cannot rename " + temp.string() + " to " + dst.string() + ": " +
                     ec.message());
}

}  // namespace

Summary merge(const std::vector<std::string>& dirs, const std::string& out) {
  if (dirs.empty()) throw BatchError("batch-merge: give the folders of the shard runs");
  std::vector<ShardFile> shards = find_shards(dirs);
  const Manifest& first = shards.front().manifest;
  const std::string& first_file = shards.front().file.string();
  std::map<int, const ShardFile*> by_index;
  for (const ShardFile& s : shards) {
    const Manifest& m = s.manifest;
    if (m.fingerprint != first.fingerprint)
      throw BatchError(s.file.string() + " and " + first_file +
                       " come from runs with different pipelines, parameters or lintel versions "
                       "(fingerprints " +
                       m.fingerprint.substr(0, 12) + " and " + first.fingerprint.substr(0, 12) +
                       "); they cannot be merged");
    if (m.shard.count != first.shard.count)
      throw BatchError(s.file.string() + " is shard " + std::to_string(m.shard.index) + " of " +
                       std::to_string(m.shard.count) + ", " + first_file + " one of " +
                       std::to_string(first.shard.count) + "; all shards must use the same N");
    if (m.total_items != first.total_items || m.items_sha256 != first.items_sha256)
      throw BatchError(s.file.string() + " and " + first_file +
                       " were run over different item lists (--inputs changed between shards)");
    if (!by_index.emplace(m.shard.index, &s).second)
      throw BatchError(
          "shard " + std::to_string(m.shard.index) + "/" + std::to_string(m.shard.count) +
          " appears twice: " + by_index[m.shard.index]->file.string() + " and " + s.file.string());
  }
  std::string missing_shards;
  for (int i = 0; i < first.shard.count; ++i)
    if (!by_index.count(i))
      missing_shards += " " + std::to_string(i) + "/" + std::to_string(first.shard.count);
  if (!missing_shards.empty())
    throw BatchError("batch-merge: no manifest for shard(s)" + missing_shards +
                     "; run lintel batch ... --shard I/N for them (or pass their folders)");

  Manifest merged;
  merged.fingerprint = first.fingerprint;
  merged.fingerprint_parts = first.fingerprint_parts;
  merged.inputs = first.inputs;
  merged.shard = Shard{0, 1};
  merged.total_items = first.total_items;
  merged.items_sha256 = first.items_sha256;
  std::map<std::size_t, std::pair<ItemRecord, const ShardFile*>> items;
  std::map<std::string, std::string> owner;  // item name -> manifest file
  for (const auto& [index, s] : by_index) {
    merged.merged_from.push_back(s->file.string());
    for (const ItemRecord& item : s->manifest.items) {
      if (item.index % static_cast<std::size_t>(first.shard.count) !=
          static_cast<std::size_t>(index))
        throw BatchError(s->file.string() + ": item '" + item.name + "' (index " +
                         std::to_string(item.index) + ") does not belong to shard " +
                         std::to_string(index));
      const auto [it, fresh] = owner.emplace(item.name, s->file.string());
      if (!fresh || items.count(item.index))
        throw BatchError("item '" + item.name + "' is in both " + it->second + " and " +
                         s->file.string());
      items.emplace(item.index, std::make_pair(item, s));
    }
  }
  if (items.size() != first.total_items)
    throw BatchError("batch-merge: the shard manifests list " + std::to_string(items.size()) +
                     " of " + std::to_string(first.total_items) +
                     " items; a shard run did not list all of its items");

  const fs::path out_dir(out);
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw BatchError("--out " + out + ": cannot create: " + ec.message());
  Summary summary;
  for (auto& [index, entry] : items) {
    ItemRecord& item = entry.first;
    const ShardFile& source = *entry.second;
    if (item.complete()) {
      std::string why;
      if (!outputs_intact(source.dir, item, why)) {
        item.status = "failed";
        item.error = "output damaged after the shard run: " + why;
      } else if (!fs::equivalent(source.dir, out_dir, ec)) {
        copy_item(fs::path(source.dir) / item.name, out_dir / item.name);
        if (!outputs_intact(out_dir, item, why))
          throw BatchError("copy to " + out + " is damaged: " + why);
      }
    }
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
    summary.frames += item.frames;
    merged.items.push_back(item);
  }
  summary.total = merged.items.size();
  summary.manifest = (out_dir / "manifest.json").string();
  write_manifest(out_dir / "manifest.json", merged);
  return summary;
}

}  // namespace lintel::batch
