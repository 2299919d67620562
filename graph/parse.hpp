// Whole-text number parsing for the strict readers (dataset, converters, scenarios): the
// entire text must be the number, nothing before or after it, so "1.5m" or "" is rejected.
#pragma once

#include <charconv>
#include <cmath>
#include <optional>
#include <string_view>

namespace lintel {

template <class T>
std::optional<T> parse_whole(std::string_view text) {
  T value{};
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

// A finite double (no inf, no nan), or nullopt.
inline std::optional<double> parse_finite(std::string_view text) {
  const auto value = parse_whole<double>(text);
  if (!value || !std::isfinite(*value)) return std::nullopt;
  return value;
}

}  // namespace lintel
