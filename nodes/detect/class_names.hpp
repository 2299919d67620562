// Class names of the detect nodes: from a comma-separated parameter ("door, handle") or a
// classes file (one name per line, line i = class id i - 1, the YOLO / DoorDetect convention).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace lintel::detect {

// Comma-separated names ("door, handle") -> {"door", "handle"}; blanks trimmed, empty
// entries rejected (NodeError naming `param`).
std::vector<std::string> split_names(const std::string& text, const std::string& param);
// One class name per line (blank lines at the end ignored); NodeError "file:line" otherwise.
std::vector<std::string> read_class_file(const std::filesystem::path& file);

// `classes` and `classes_file` parameters -> names: the file when given (it replaces `classes`),
// else the comma-separated `classes`, else `fallback`.
std::vector<std::string> class_names(const std::string& classes, const std::string& classes_file,
                                     const std::vector<std::string>& fallback);
// The ids of `filter` (comma-separated names) in `names` as keep flags; empty filter = empty
// (keep all). NodeError naming an unknown name and the known ones.
std::vector<bool> class_filter(const std::string& filter, const std::vector<std::string>& names);

}  // namespace lintel::detect
