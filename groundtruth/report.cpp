#include "groundtruth/report.hpp"

#include <fstream>
#include <system_error>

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
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw EvalError(folder.string() + ": cannot create the report folder: " + ec.message());
  const fs::path target = folder / name;
  fs::path partial = target;
  partial += ".partial";
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    if (!out) throw EvalError(partial.string() + ": cannot write");
    out << text;
    out.flush();
    if (!out) throw EvalError(partial.string() + ": write failed");
  }
  fs::rename(partial, target, ec);
  if (ec) throw EvalError(target.string() + ": cannot rename from .partial: " + ec.message());
}

}  // namespace lintel::groundtruth
