#include "sim/output_folder.hpp"

#include <fstream>

#include "sim/error.hpp"

namespace lintel::sim {
namespace fs = std::filesystem;
namespace {

constexpr const char* kMarker = ".lintel-sim-partial";

[[noreturn]] void io_error(const fs::path& where, const std::string& what) {
  std::string message = where.string();
  message += ": ";
  message += what;
  throw SimError(message);
}

}  // namespace

bool is_lintel_dataset(const fs::path& folder) {
  std::ifstream in(folder / "sensor.yaml");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("format:", 0) == 0) return line.find("lintel-dataset") != std::string::npos;
  return false;
}

OutputFolder::OutputFolder(fs::path out) : out_(std::move(out)) {
  if (out_.empty()) throw SimError("the output folder name is empty");
  std::error_code ec;
  partial_ = out_;
  partial_ += ".partial";
  if (fs::exists(out_, ec)) {
    if (!fs::is_directory(out_, ec))
      io_error(out_, "exists and is not a folder; refusing to overwrite it");
    if (!fs::is_empty(out_, ec) && !is_lintel_dataset(out_))
      io_error(out_,
               "is not empty and is not a lintel dataset (no sensor.yaml with format: "
               "lintel-dataset); refusing to overwrite it");
  }
  if (fs::exists(partial_, ec)) {
    // Only our own leftovers (an interrupted run) are removed.
    if (!fs::is_directory(partial_, ec) ||
        (!fs::is_empty(partial_, ec) && !fs::exists(partial_ / kMarker, ec)))
      io_error(partial_,
               "exists and was not written by lintel sim; remove it or choose another output");
    fs::remove_all(partial_, ec);
    if (ec) io_error(partial_, "cannot remove the leftover of an interrupted run: " + ec.message());
  }
  fs::create_directories(partial_, ec);
  if (ec) io_error(partial_, "cannot create the folder: " + ec.message());
  write_text(kMarker, "written by lintel sim; renamed when complete\n");
}

void OutputFolder::make_folder(const std::string& name) const {
  std::error_code ec;
  fs::create_directories(partial_ / name, ec);
  if (ec) io_error(partial_ / name, "cannot create the folder: " + ec.message());
}

void OutputFolder::write_text(const std::string& name, const std::string& text) const {
  const fs::path file = partial_ / name;
  std::ofstream out(file, std::ios::binary);
  out << text;
  out.close();
  if (!out) io_error(file, "cannot write (disk full or no permission?)");
}

void OutputFolder::commit() {
  std::error_code ec;
  fs::remove(partial_ / kMarker, ec);
  if (fs::exists(out_, ec)) {
    fs::remove_all(out_, ec);
    if (ec) io_error(out_, "cannot replace the previous dataset: " + ec.message());
  }
  fs::rename(partial_, out_, ec);
  if (ec) io_error(out_, "cannot rename " + partial_.string() + " to it: " + ec.message());
}

}  // namespace lintel::sim
