#include "onnx_fixtures.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <memory>

namespace lintel::detect::testing {

namespace {

// Single-quoted for the shell.
std::string shell_quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  out += "'";
  return out;
}

std::pair<int, std::string> run(const std::string& command) {
  std::string output;
  std::string full = command;
  full += " 2>&1";
  FILE* pipe = popen(full.c_str(), "r");
  if (pipe == nullptr) return {-1, "popen failed"};
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) output += buffer.data();
  return {pclose(pipe), output};
}

}  // namespace

bool onnx_writer_available() {
  static const bool available = run("/usr/bin/python3 -c 'import onnx'").first == 0;
  return available;
}

std::string make_model(const std::string& kind, const std::filesystem::path& out, int width,
                       int height, const std::string& spec_json) {
  std::string command = "/usr/bin/python3 ";
  command += shell_quoted(std::string(LINTEL_SOURCE_DIR) + "/tests/detect/make_onnx_models.py");
  command += " ";
  command += kind;
  command += " ";
  command += shell_quoted(out.string());
  if (kind != "garbage") {
    command += " ";
    command += std::to_string(width);
    command += " ";
    command += std::to_string(height);
    command += " ";
    command += shell_quoted(spec_json);
  }
  const auto [status, output] = run(command);
  EXPECT_EQ(status, 0) << command << "\n" << output;
  return status == 0 ? std::string() : output;
}

}  // namespace lintel::detect::testing
