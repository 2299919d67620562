// Report building blocks: Markdown tables and writing files atomically (`name.partial`, then
// rename), so a half-written report never looks complete.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace lintel::groundtruth {

class MarkdownTable {
 public:
  explicit MarkdownTable(std::vector<std::string> header) : header_(std::move(header)) {}
  void row(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }
  bool empty() const { return rows_.empty(); }
  std::string str() const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

// Writes `text` to folder/name through folder/name.partial; throws EvalError on failure.
void write_file_atomically(const std::filesystem::path& folder, const std::string& name,
                           const std::string& text);

}  // namespace lintel::groundtruth
