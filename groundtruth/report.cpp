#include "groundtruth/report.hpp"

#include <system_error>

#include "graph/atomic_file.hpp"
#include "groundtruth/eval.hpp"

namespace lintel::groundtruth {
namespace fs = std::filesystem;

std::string MarkdownTable::str() const {
  auto line = [](const std::vector<std::string>& cells) {
    std::string out = "|";
    for (const auto& cell : cells) {
      out += ' ';
      out += cell;
      out += " |";
    }
    out += '\n';
    return out;
  };
  std::string out = line(header_);
  out += '|';
  for (std::size_t i = 0; i < header_.size(); ++i) out += i == 0 ? "---|" : "---:|";
  out += '\n';
  for (const auto& cells : rows_) out += line(cells);
  return out;
}

void write_file_atomically(const fs::path& folder, const std::string& name,
                           const std::string& text) {
  try {
    lintel::write_file_atomically(folder / name, text);
  } catch (const FileWriteError& error) {
    throw EvalError(error.what());
  }
}

}  // namespace lintel::groundtruth
