#include "graph/atomic_file.hpp"

#include <unistd.h>

#include <fstream>
#include <string>

namespace lintel {

namespace fs = std::filesystem;

void write_file_atomically(const fs::path& target, std::string_view content) {
  std::error_code ec;
  if (target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
    if (ec)
      throw FileWriteError(target.parent_path().string() +
                           ": cannot create the folder: " + ec.message());
  }
  fs::path temp = target;
  temp += ".partial-" + std::to_string(::getpid());
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw FileWriteError(temp.string() + ": cannot write (permissions? missing folder?)");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      out.close();
      fs::remove(temp, ec);
      throw FileWriteError(temp.string() + ": write failed (disk full?)");
    }
  }
  fs::rename(temp, target, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw FileWriteError(target.string() +
                         ": cannot move the new file into place: " + ec.message());
  }
}

}  // namespace lintel
