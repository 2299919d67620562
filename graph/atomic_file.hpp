// Writing a whole file so that readers see either the old file or the new one, never half of
// one: the content goes to a temporary beside the target, which is renamed over it (atomic on
// one file system, POSIX rename). Used by every writer of a finished artefact (reports, ground
// truth, calibration results, batch manifests).
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string_view>

namespace lintel {

// What() names the file and the reason. Callers rethrow it as their own error type when their
// command maps error types to exit paths.
struct FileWriteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Writes `content` to `<target>.partial-<pid>`, then renames it to `target`. Creates the parent
// folder. On failure removes the temporary, leaves `target` untouched, and throws FileWriteError.
void write_file_atomically(const std::filesystem::path& target, std::string_view content);

}  // namespace lintel
