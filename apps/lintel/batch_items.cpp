// The items of a batch: listing, sorting, sharding (batch.hpp).
#include <algorithm>
#include <charconv>
#include <fstream>
#include <set>

#include "apps/lintel/batch.hpp"

namespace lintel::batch {
namespace fs = std::filesystem;

namespace {

bool ends_with(const std::string& text, const std::string& tail) {
  return text.size() >= tail.size() &&
         text.compare(text.size() - tail.size(), tail.size(), tail) == 0;
}

std::string trim(const std::string& text) {
  const auto begin = text.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return {};
  const auto end = text.find_last_not_of(" \t\r");
  return text.substr(begin, end - begin + 1);
}

int parse_int(const std::string& text, const std::string& whole) {
  int value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size() || text.empty())
    throw BatchError("--shard " + whole + ": expected I/N with whole numbers, e.g. --shard 0/4");
  return value;
}

}  // namespace

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  if (slash == std::string::npos)
    throw BatchError("--shard " + text + ": expected I/N, e.g. --shard 0/4 (shard 0 of 4)");
  Shard shard{parse_int(text.substr(0, slash), text), parse_int(text.substr(slash + 1), text)};
  if (shard.count < 1) throw BatchError("--shard " + text + ": N must be at least 1");
  if (shard.index < 0 || shard.index >= shard.count)
    throw BatchError("--shard " + text + ": I must be in 0.." + std::to_string(shard.count - 1) +
                     " (shards are numbered from 0, like SLURM_ARRAY_TASK_ID)");
  return shard;
}

std::vector<Item> list_items(const std::string& inputs) {
  std::error_code ec;
  if (inputs.empty()) throw BatchError("--inputs: give a folder of datasets or a list file");
  if (!fs::exists(inputs, ec)) throw BatchError("--inputs " + inputs + ": no such file or folder");
  std::vector<Item> items;
  if (fs::is_directory(inputs, ec)) {
    std::vector<Item> folders, files;
    for (const auto& entry : fs::directory_iterator(inputs, ec)) {
      const std::string name = entry.path().filename().string();
      if (name.empty() || name[0] == '.' || ends_with(name, ".partial")) continue;
      Item item{name, (fs::path(inputs) / name).string(), 0};
      if (entry.is_directory(ec)) {
        folders.push_back(std::move(item));
      } else if (entry.is_regular_file(ec)) {
        files.push_back(std::move(item));
      }
    }
    if (ec) throw BatchError("--inputs " + inputs + ": cannot list: " + ec.message());
    items = folders.empty() ? std::move(files) : std::move(folders);
    if (items.empty())
      throw BatchError("--inputs " + inputs +
                       ": no items (the folder holds no dataset folders or files)");
  } else {
    std::ifstream in(inputs);
    if (!in) throw BatchError("--inputs " + inputs + ": cannot read");
    const fs::path base = fs::path(inputs).parent_path();
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
      ++number;
      const std::string path = trim(line);
      if (path.empty() || path[0] == '#') continue;
      fs::path p(path);
      if (p.is_relative() && !base.empty()) p = base / p;
      p = p.lexically_normal();
      std::string name = p.filename().string();
      if (name.empty()) name = p.parent_path().filename().string();  // "dir/"
      if (name.empty() || name == "." || name == "..")
        throw BatchError(inputs + ":" + std::to_string(number) + ": '" + path +
                         "' has no file or folder name");
      items.push_back({name, p.string(), 0});
    }
    if (items.empty()) throw BatchError("--inputs " + inputs + ": the list names no items");
  }
  std::sort(items.begin(), items.end(),
            [](const Item& a, const Item& b) { return a.name < b.name; });
  for (std::size_t i = 0; i < items.size(); ++i) {
    items[i].index = i;
    if (i > 0 && items[i].name == items[i - 1].name)
      throw BatchError("--inputs " + inputs + ": two items are named '" + items[i].name + "' (" +
                       items[i - 1].input + ", " + items[i].input +
                       "); each item's outputs go to OUT/<name>, so names must differ");
    if (items[i].name == "manifest.json" || items[i].name.rfind("manifest.shard-", 0) == 0)
      throw BatchError("--inputs " + inputs + ": an item may not be named '" + items[i].name + "'");
  }
  return items;
}

std::vector<Item> shard_items(const std::vector<Item>& all, const Shard& shard) {
  std::vector<Item> out;
  for (const Item& item : all)
    if (item.index % static_cast<std::size_t>(shard.count) == static_cast<std::size_t>(shard.index))
      out.push_back(item);
  return out;
}

std::string manifest_name(const Shard& shard) {
  if (shard.count <= 1) return "manifest.json";
  return "manifest.shard-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count) +
         ".json";
}

}  // namespace lintel::batch
