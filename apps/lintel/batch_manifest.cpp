#include "apps/lintel/batch_manifest.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>

namespace lintel::batch {
namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

namespace {

// SHA-256 (FIPS 180-4), streaming.
class Sha256 {
 public:
  void update(const unsigned char* data, std::size_t size) {
    for (std::size_t i = 0; i < size; ++i) {
      block_[fill_++] = data[i];
      if (fill_ == 64) {
        compress();
        fill_ = 0;
      }
    }
    length_ += size;
  }
  std::string hex() {
    const std::uint64_t bits = length_ * 8;
    const unsigned char pad = 0x80;
    update(&pad, 1);
    const unsigned char zero = 0;
    while (fill_ != 56) update(&zero, 1);
    for (int i = 7; i >= 0; --i) {
      const auto byte = static_cast<unsigned char>(bits >> (8 * i));
      update(&byte, 1);
    }
    static const char* digits = "0123456789abcdef";
    std::string out;
    for (std::uint32_t word : h_)
      for (int shift = 28; shift >= 0; shift -= 4) out += digits[(word >> shift) & 0xf];
    return out;
  }

 private:
  static std::uint32_t rotr(std::uint32_t x, int n) { return (x >> n) | (x << (32 - n)); }
  void compress() {
    static constexpr std::array<std::uint32_t, 64> k = {
        0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4,
        0xab1c5ed5, 0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe,
        0x9bdc06a7, 0xc19bf174, 0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f,
        0x4a7484aa, 0x5cb0a9dc, 0x76f988da, 0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7,
        0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967, 0x27b70a85, 0x2e1b2138, 0x4d2c6dfc,
        0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85, 0xa2bfe8a1, 0xa81a664b,
        0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070, 0x19a4c116,
        0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
        0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7,
        0xc67178f2};
    std::array<std::uint32_t, 64> w{};
    for (int i = 0; i < 16; ++i)
      w[i] = (std::uint32_t{block_[4 * i]} << 24) | (std::uint32_t{block_[4 * i + 1]} << 16) |
             (std::uint32_t{block_[4 * i + 2]} << 8) | std::uint32_t{block_[4 * i + 3]};
    for (int i = 16; i < 64; ++i) {
      const std::uint32_t s0 = rotr(w[i - 15], 7) ^ rotr(w[i - 15], 18) ^ (w[i - 15] >> 3);
      const std::uint32_t s1 = rotr(w[i - 2], 17) ^ rotr(w[i - 2], 19) ^ (w[i - 2] >> 10);
      w[i] = w[i - 16] + s0 + w[i - 7] + s1;
    }
    std::array<std::uint32_t, 8> v = h_;
    for (int i = 0; i < 64; ++i) {
      const std::uint32_t s1 = rotr(v[4], 6) ^ rotr(v[4], 11) ^ rotr(v[4], 25);
      const std::uint32_t ch = (v[4] & v[5]) ^ (~v[4] & v[6]);
      const std::uint32_t t1 = v[7] + s1 + ch + k[i] + w[i];
      const std::uint32_t s0 = rotr(v[0], 2) ^ rotr(v[0], 13) ^ rotr(v[0], 22);
      const std::uint32_t maj = (v[0] & v[1]) ^ (v[0] & v[2]) ^ (v[1] & v[2]);
      const std::uint32_t t2 = s0 + maj;
      v = {t1 + t2, v[0], v[1], v[2], v[3] + t1, v[4], v[5], v[6]};
    }
    for (int i = 0; i < 8; ++i) h_[i] += v[i];
  }

  std::array<std::uint32_t, 8> h_ = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                                     0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  std::array<unsigned char, 64> block_{};
  std::size_t fill_ = 0;
  std::uint64_t length_ = 0;
};

template <class T>
T field(const json& object, const char* key, const std::string& file, T fallback) {
  if (!object.contains(key)) return fallback;
  try {
    return object.at(key).get<T>();
  } catch (const json::exception& e) {
    throw BatchError(file + ": field '" + key + "': " + e.what());
  }
}

}  // namespace

std::string sha256_hex(std::string_view data) {
  Sha256 hash;
  hash.update(reinterpret_cast<const unsigned char*>(data.data()), data.size());
  return hash.hex();
}

std::string sha256_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw BatchError(file.string() + ": cannot read");
  Sha256 hash;
  std::array<char, 1 << 16> buffer{};
  while (in) {
    in.read(buffer.data(), buffer.size());
    hash.update(reinterpret_cast<const unsigned char*>(buffer.data()),
                static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw BatchError(file.string() + ": read failed");
  return hash.hex();
}

ordered_json to_json(const Manifest& m) {
  ordered_json out;
  out["format"] = "lintel-batch-manifest";
  out["version"] = 1;
  out["fingerprint"] = m.fingerprint;
  out["fingerprint_parts"] = m.fingerprint_parts;
  out["inputs"] = m.inputs;
  out["shard"] = {{"index", m.shard.index}, {"count", m.shard.count}};
  out["total_items"] = m.total_items;
  out["items_sha256"] = m.items_sha256;
  if (!m.merged_from.empty()) out["merged_from"] = m.merged_from;
  ordered_json items = ordered_json::array();
  for (const ItemRecord& item : m.items) {
    ordered_json record;
    record["name"] = item.name;
    record["input"] = item.input;
    record["index"] = item.index;
    record["status"] = item.status;
    record["frames"] = item.frames;
    record["failed_frames"] = item.failed_frames;
    record["seconds"] = item.seconds;
    record["error"] = item.error;
    ordered_json outputs = ordered_json::array();
    for (const OutputFile& f : item.outputs)
      outputs.push_back({{"path", f.path}, {"bytes", f.bytes}, {"sha256", f.sha256}});
    record["outputs"] = std::move(outputs);
    items.push_back(std::move(record));
  }
  out["items"] = std::move(items);
  return out;
}

Manifest manifest_from_json(const json& in, const std::string& file) {
  if (!in.is_object() || field<std::string>(in, "format", file, "") != "lintel-batch-manifest")
    throw BatchError(file + ": not a lintel batch manifest");
  if (field<int>(in, "version", file, 0) != 1)
    throw BatchError(file + ": unsupported manifest version");
  Manifest m;
  m.fingerprint = field<std::string>(in, "fingerprint", file, "");
  if (in.contains("fingerprint_parts")) m.fingerprint_parts = in["fingerprint_parts"];
  m.inputs = field<std::string>(in, "inputs", file, "");
  if (in.contains("shard")) {
    m.shard.index = field<int>(in["shard"], "index", file, 0);
    m.shard.count = field<int>(in["shard"], "count", file, 1);
  }
  m.total_items = field<std::size_t>(in, "total_items", file, 0);
  m.items_sha256 = field<std::string>(in, "items_sha256", file, "");
  m.merged_from = field<std::vector<std::string>>(in, "merged_from", file, {});
  if (!in.contains("items") || !in["items"].is_array())
    throw BatchError(file + ": no 'items' list");
  for (const json& record : in["items"]) {
    if (!record.is_object()) throw BatchError(file + ": an item is not an object");
    ItemRecord item;
    item.name = field<std::string>(record, "name", file, "");
    if (item.name.empty()) throw BatchError(file + ": an item has no name");
    item.input = field<std::string>(record, "input", file, "");
    item.index = field<std::size_t>(record, "index", file, 0);
    item.status = field<std::string>(record, "status", file, "pending");
    item.frames = field<std::size_t>(record, "frames", file, 0);
    item.failed_frames = field<std::size_t>(record, "failed_frames", file, 0);
    item.seconds = field<double>(record, "seconds", file, 0.0);
    item.error = field<std::string>(record, "error", file, "");
    if (record.contains("outputs"))
      for (const json& f : record["outputs"])
        item.outputs.push_back({field<std::string>(f, "path", file, ""),
                                field<std::uint64_t>(f, "bytes", file, 0),
                                field<std::string>(f, "sha256", file, "")});
    m.items.push_back(std::move(item));
  }
  return m;
}

std::optional<Manifest> read_manifest(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return std::nullopt;
  std::ifstream in(file);
  if (!in) throw BatchError(file.string() + ": cannot read");
  json parsed = json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (parsed.is_discarded()) throw BatchError(file.string() + ": not valid JSON");
  return manifest_from_json(parsed, file.string());
}

void write_manifest(const fs::path& file, const Manifest& manifest) {
  const std::string text =
      to_json(manifest).dump(2, ' ', false, ordered_json::error_handler_t::replace) + "\n";
  fs::path temp = file;
  temp += ".tmp";
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw BatchError(temp.string() + ": cannot open for writing");
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n <= 0) {
      ::close(fd);
      throw BatchError(temp.string() + ": write failed (disk full?)");
    }
    written += static_cast<std::size_t>(n);
  }
  // On disk before the rename, so the manifest is whole even after a power cut.
  const bool synced = ::fsync(fd) == 0;
  ::close(fd);
  if (!synced) throw BatchError(temp.string() + ": fsync failed");
  std::error_code ec;
  fs::rename(temp, file, ec);
  if (ec)
    throw BatchError("cannot rename " + temp.string() + " to " + file.string() + ": " +
                     ec.message());
}

std::vector<OutputFile> describe_outputs(const fs::path& root, const std::string& item) {
  std::vector<OutputFile> files;
  const fs::path folder = root / item;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return files;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    if (!entry.is_regular_file()) continue;
    const fs::path relative = fs::relative(entry.path(), root);
    files.push_back({relative.generic_string(), entry.file_size(), sha256_file(entry.path())});
  }
  std::sort(files.begin(), files.end(),
            [](const OutputFile& a, const OutputFile& b) { return a.path < b.path; });
  return files;
}

bool outputs_intact(const fs::path& root, const ItemRecord& item, std::string& why) {
  std::error_code ec;
  for (const OutputFile& f : item.outputs) {
    const fs::path file = root / f.path;
    const auto size = fs::file_size(file, ec);
    if (ec) {
      why = file.string() + " is missing";
      return false;
    }
    if (size != f.bytes) {
      why = file.string() + " has " + std::to_string(size) + " bytes, the manifest says " +
            std::to_string(f.bytes);
      return false;
    }
    try {
      if (sha256_file(file) != f.sha256) {
        why = file.string() + " differs from the recorded SHA-256";
        return false;
      }
    } catch (const BatchError& e) {
      why = e.what();
      return false;
    }
  }
  return true;
}

}  // namespace lintel::batch
