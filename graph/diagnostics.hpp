// Problems found while loading and validating a pipeline, each with file:line:column.
// Loading and validation collect every problem before reporting, so one run of
// `lintel validate` shows all of them.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace lintel::graph {

struct Loc {
  std::string file;  // pipeline file, or "--set", "--input" for command-line values
  int line = 0;      // 1-based; 0 when there is no position (command line)
  int column = 0;    // 1-based
};

std::string to_string(const Loc& loc);

enum class Severity { Error, Warning };

struct Diagnostic {
  Severity severity = Severity::Error;
  Loc loc;
  std::string message;
};

class Diagnostics {
 public:
  void error(const Loc& loc, std::string message);
  void warning(const Loc& loc, std::string message);
  bool has_errors() const;
  std::size_t error_count() const;
  const std::vector<Diagnostic>& items() const { return items_; }
  // "file:line:col: error: message" lines, in the order found.
  std::string format() const;

 private:
  std::vector<Diagnostic> items_;
};

// " (did you mean 'leaf_m'?)" when a candidate is close to `word`, else "".
std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates);

// Thrown for configuration problems outside a pipeline file (e.g. an unreadable robot
// profile); carries every diagnostic found so far.
class ConfigError : public std::exception {
 public:
  explicit ConfigError(Diagnostics diagnostics);
  const char* what() const noexcept override { return text_.c_str(); }
  const Diagnostics& diagnostics() const { return diagnostics_; }

 private:
  Diagnostics diagnostics_;
  std::string text_;
};

}  // namespace lintel::graph
