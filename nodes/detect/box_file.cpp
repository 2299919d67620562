#include "nodes/detect/box_file.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>

namespace lintel {
namespace {

using nlohmann::json;

std::string at_line(const std::string& origin, std::size_t line) {
  std::string where = origin;
  where += ":";
  where += std::to_string(line);
  where += ": ";
  return where;
}

std::size_t line_of(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  return 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + offset, '\n'));
}

std::optional<double> to_number(std::string_view word) {
  double value = 0;
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), value);
  if (ec != std::errc() || end != word.data() + word.size()) return std::nullopt;
  return value;
}

std::string class_name(long long id, const std::vector<std::string>& names,
                       const std::string& where) {
  if (id < 0) throw BoxFileError(where + "class id " + std::to_string(id) + " is negative");
  if (names.empty()) return std::to_string(id);
  if (static_cast<std::size_t>(id) >= names.size())
    throw BoxFileError(where + "class id " + std::to_string(id) + " is not a known class (" +
                       std::to_string(names.size()) + " class names: ids 0.." +
                       std::to_string(names.size() - 1) + ")");
  return names[static_cast<std::size_t>(id)];
}

// Clips a pixel box to the image; throws when no part of it is inside.
Box clipped(Box box, int width, int height, const std::string& where) {
  const bool finite = std::isfinite(box.x0) && std::isfinite(box.y0) && std::isfinite(box.x1) &&
                      std::isfinite(box.y1) && std::isfinite(box.score);
  if (!finite) throw BoxFileError(where + "a box value is not a finite number");
  if (!(box.x1 > box.x0) || !(box.y1 > box.y0))
    throw BoxFileError(where + "empty or inverted box (x1 must exceed x0 and y1 y0)");
  if (box.x1 <= 0 || box.y1 <= 0 || box.x0 >= width || box.y0 >= height)
    throw BoxFileError(where + "box [" + std::to_string(box.x0) + ", " + std::to_string(box.y0) +
                       ", " + std::to_string(box.x1) + ", " + std::to_string(box.y1) +
                       "] lies wholly outside the " + std::to_string(width) + "x" +
                       std::to_string(height) + " image");
  box.x0 = std::max(0.0, box.x0);
  box.y0 = std::max(0.0, box.y0);
  box.x1 = std::min<double>(width, box.x1);
  box.y1 = std::min<double>(height, box.y1);
  return box;
}

Boxes parse_yolo(std::string_view text, int width, int height,
                 const std::vector<std::string>& names, const std::string& origin) {
  Boxes boxes;
  std::size_t line_number = 0;
  for (std::size_t start = 0; start <= text.size();) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string_view line = text.substr(start, end - start);
    start = end + 1;
    ++line_number;
    std::vector<std::string_view> words;
    for (std::size_t i = 0; i < line.size();) {
      while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
      std::size_t j = i;
      while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
      if (j > i) words.push_back(line.substr(i, j - i));
      i = j;
    }
    if (words.empty() || words.front().front() == '#') continue;
    const std::string where = at_line(origin, line_number);
    if (words.size() != 5 && words.size() != 6)
      throw BoxFileError(where + "expected 'class cx cy w h [score]', found " +
                         std::to_string(words.size()) + " values");
    long long id = 0;
    const auto [id_end, id_ec] =
        std::from_chars(words[0].data(), words[0].data() + words[0].size(), id);
    if (id_ec != std::errc() || id_end != words[0].data() + words[0].size())
      throw BoxFileError(where + "class '" + std::string(words[0]) + "' is not a class id");
    double values[5] = {0, 0, 0, 0, 1};
    const char* names_of[5] = {"cx", "cy", "w", "h", "score"};
    for (std::size_t k = 1; k < words.size(); ++k) {
      const std::optional<double> v = to_number(words[k]);
      if (!v)
        throw BoxFileError(where + names_of[k - 1] + " '" + std::string(words[k]) +
                           "' is not a number");
      if (!std::isfinite(*v))
        throw BoxFileError(where + names_of[k - 1] + " is " + std::string(words[k]) +
                           ", not a finite number");
      if (*v < -1e-6 || *v > 1 + 1e-6)
        throw BoxFileError(where + names_of[k - 1] + " " + std::string(words[k]) +
                           " is outside 0..1 (YOLO boxes are normalised to the image size; "
                           "pixel boxes belong in a JSON file)");
      values[k - 1] = *v;
    }
    if (values[2] <= 0 || values[3] <= 0) throw BoxFileError(where + "box of zero width or height");
    Box box;
    box.class_name = class_name(id, names, where);
    box.x0 = (values[0] - values[2] / 2) * width;
    box.x1 = (values[0] + values[2] / 2) * width;
    box.y0 = (values[1] - values[3] / 2) * height;
    box.y1 = (values[1] + values[3] / 2) * height;
    box.score = values[4];
    boxes.push_back(clipped(std::move(box), width, height, where));
  }
  return boxes;
}

// Byte offsets of the elements of the boxes array (the top-level array, or the value of the
// top-level key "boxes"), so that errors about one box can name its line. JSON is already
// known to be valid here.
std::vector<std::size_t> box_offsets(std::string_view text) {
  std::vector<std::size_t> offsets;
  int depth = 0;
  int array_depth = -1;  // depth inside the boxes array
  bool expect_element = false;
  std::string last_key;
  bool top_is_array = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (std::isspace(static_cast<unsigned char>(c))) continue;
    if (expect_element && c != ']') {
      offsets.push_back(i);
      expect_element = false;
    }
    if (c == '"') {
      const std::size_t begin = i + 1;
      for (++i; i < text.size() && text[i] != '"'; ++i)
        if (text[i] == '\\') ++i;
      if (depth == 1 && !top_is_array) last_key = std::string(text.substr(begin, i - begin));
      continue;
    }
    if (c == '[' || c == '{') {
      ++depth;
      if (depth == 1 && c == '[') top_is_array = true;
      const bool opens_boxes = c == '[' && ((depth == 1 && top_is_array) ||
                                            (depth == 2 && !top_is_array && last_key == "boxes"));
      if (opens_boxes && array_depth < 0) {
        array_depth = depth;
        expect_element = true;
      }
    } else if (c == ']' || c == '}') {
      if (depth == array_depth) array_depth = -2;  // done: only the first boxes array counts
      --depth;
    } else if (c == ',' && depth == array_depth) {
      expect_element = true;
    }
  }
  return offsets;
}

Boxes parse_json(std::string_view text, int width, int height,
                 const std::vector<std::string>& names, const std::string& origin) {
  if (std::all_of(text.begin(), text.end(),
                  [](char c) { return std::isspace(static_cast<unsigned char>(c)); }))
    return {};
  json document;
  try {
    document = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    const std::size_t offset = e.byte > 0 ? e.byte - 1 : 0;
    std::string message = e.what();
    const auto colon = message.find("syntax error");
    if (colon != std::string::npos) message = message.substr(colon);
    throw BoxFileError(at_line(origin, line_of(text, offset)) + "invalid JSON: " + message);
  }
  const json* array = &document;
  if (document.is_object()) {
    const auto it = document.find("boxes");
    if (it == document.end())
      throw BoxFileError(at_line(origin, 1) +
                         "no \"boxes\" array (expected {\"boxes\": [...]}, "
                         "a results line or a bare array of boxes)");
    array = &*it;
  }
  if (!array->is_array())
    throw BoxFileError(at_line(origin, 1) + "\"boxes\" must be an array of boxes");
  const std::vector<std::size_t> offsets = box_offsets(text);
  Boxes boxes;
  for (std::size_t k = 0; k < array->size(); ++k) {
    const json& item = (*array)[k];
    const std::size_t line = k < offsets.size() ? line_of(text, offsets[k]) : 1;
    const std::string where = at_line(origin, line) + "boxes[" + std::to_string(k) + "]: ";
    if (!item.is_object()) throw BoxFileError(where + "a box must be an object");
    for (const auto& [key, value] : item.items())
      if (key != "class" && key != "xyxy" && key != "score")
        throw BoxFileError(where + "unknown key \"" + key + "\" (a box has class, xyxy, score)");
    Box box;
    const auto cls = item.find("class");
    if (cls == item.end()) throw BoxFileError(where + "missing \"class\"");
    if (cls->is_number_integer()) {
      box.class_name = class_name(cls->get<long long>(), names, where);
    } else if (cls->is_string()) {
      box.class_name = cls->get<std::string>();
      if (!names.empty() && std::find(names.begin(), names.end(), box.class_name) == names.end())
        throw BoxFileError(where + "class \"" + box.class_name + "\" is not a known class name");
    } else {
      throw BoxFileError(where + "\"class\" must be a name or an integer id");
    }
    const auto xyxy = item.find("xyxy");
    if (xyxy == item.end() || !xyxy->is_array() || xyxy->size() != 4 ||
        !std::all_of(xyxy->begin(), xyxy->end(), [](const json& v) { return v.is_number(); }))
      throw BoxFileError(where + "\"xyxy\" must be 4 numbers [x0, y0, x1, y1] in pixels");
    box.x0 = (*xyxy)[0].get<double>();
    box.y0 = (*xyxy)[1].get<double>();
    box.x1 = (*xyxy)[2].get<double>();
    box.y1 = (*xyxy)[3].get<double>();
    box.score = 1;
    if (const auto score = item.find("score"); score != item.end()) {
      if (!score->is_number()) throw BoxFileError(where + "\"score\" must be a number");
      box.score = score->get<double>();
    }
    boxes.push_back(clipped(std::move(box), width, height, where));
  }
  return boxes;
}

}  // namespace

Boxes parse_box_text(std::string_view text, std::string_view format, int image_width,
                     int image_height, const std::vector<std::string>& class_names,
                     const std::string& origin) {
  if (image_width <= 0 || image_height <= 0)
    throw BoxFileError(origin + ": image size " + std::to_string(image_width) + "x" +
                       std::to_string(image_height) + " is not positive");
  if (format == "yolo") return parse_yolo(text, image_width, image_height, class_names, origin);
  if (format == "json") return parse_json(text, image_width, image_height, class_names, origin);
  throw BoxFileError(origin + ": unknown box file format '" + std::string(format) +
                     "' (yolo or json)");
}

}  // namespace lintel
