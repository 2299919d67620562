// The dataset folder being written: everything goes into OUT.partial (marked by a
// `.lintel-sim-partial` file) and is renamed to OUT by commit(), so an interrupted run never
// looks complete. A non-empty OUT is replaced only when it is a previous lintel dataset.
#pragma once

#include <filesystem>
#include <string>

namespace lintel::sim {

class OutputFolder {
 public:
  explicit OutputFolder(std::filesystem::path out);
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::filesystem::path& partial() const { return partial_; }
  void make_folder(const std::string& name) const;
  void write_text(const std::string& name, const std::string& text) const;
  void commit();

 private:
  std::filesystem::path out_, partial_;
};

// True for a folder a previous `lintel sim` (or any lintel dataset writer) produced.
bool is_lintel_dataset(const std::filesystem::path& folder);

}  // namespace lintel::sim
