// Test models for the detect tests, written at test time by tests/detect/make_onnx_models.py
// with Debian's python3-onnx (/usr/bin/python3).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace lintel::detect::testing {

// Concatenation without `a + b + c` chains (GCC 12's false -Wrestrict on them).
template <class... Parts>
std::string cat(const Parts&... parts) {
  std::string text;
  (text.append(std::string_view(parts)), ...);
  return text;
}

// True when /usr/bin/python3 can import onnx (python3-onnx is installed).
bool onnx_writer_available();

// Runs make_onnx_models.py `kind` writing `out` (an input of width x height) from the JSON
// `spec`; returns the script's output (empty on success) and fails the test otherwise.
std::string make_model(const std::string& kind, const std::filesystem::path& out, int width,
                       int height, const std::string& spec_json);

}  // namespace lintel::detect::testing

// Skips the test when python3-onnx is missing (scripts/test.sh installs it).
#define LINTEL_REQUIRE_ONNX_WRITER()                                                  \
  do {                                                                                \
    if (!::lintel::detect::testing::onnx_writer_available())                          \
      GTEST_SKIP() << "python3-onnx is not installed (apt-get install python3-onnx; " \
                      "scripts/test.sh does): cannot build the test ONNX models";     \
  } while (false)
