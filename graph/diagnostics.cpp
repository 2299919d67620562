#include "graph/diagnostics.hpp"

#include <algorithm>
#include <numeric>

namespace lintel::graph {

std::string to_string(const Loc& loc) {
  if (loc.line <= 0) return loc.file;
  return loc.file + ":" + std::to_string(loc.line) + ":" + std::to_string(loc.column);
}

void Diagnostics::error(const Loc& loc, std::string message) {
  items_.push_back({Severity::Error, loc, std::move(message)});
}

void Diagnostics::warning(const Loc& loc, std::string message) {
  items_.push_back({Severity::Warning, loc, std::move(message)});
}

bool Diagnostics::has_errors() const {
  return error_count() > 0;
}

std::size_t Diagnostics::error_count() const {
  return static_cast<std::size_t>(std::count_if(
      items_.begin(), items_.end(), [](const auto& d) { return d.severity == Severity::Error; }));
}

std::string Diagnostics::format() const {
  std::string out;
  for (const auto& d : items_) {
    out += to_string(d.loc);
    out += d.severity == Severity::Error ? ": error: " : ": warning: ";
    out += d.message;
    out += '\n';
  }
  return out;
}

namespace {
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), 0);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}
}  // namespace

std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates) {
  const std::string* best = nullptr;
  std::size_t best_distance = 0;
  for (const auto& candidate : candidates) {
    const std::size_t d = edit_distance(word, candidate);
    if (best == nullptr || d < best_distance) {
      best = &candidate;
      best_distance = d;
    }
  }
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  if (best == nullptr || best_distance > limit) return "";
  return " (did you mean '" + *best + "'?)";
}

ConfigError::ConfigError(Diagnostics diagnostics) : diagnostics_(std::move(diagnostics)) {
  text_ = diagnostics_.format();
}

}  // namespace lintel::graph
