#include "nodes/fusion/box_selector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lintel::fusion {

Strategy strategy_from_name(const std::string& name) {
  if (name == "conservative") return Strategy::Conservative;
  if (name == "bold") return Strategy::Bold;
  if (name == "aggressive") return Strategy::Aggressive;
  if (name == "dummy") return Strategy::Dummy;
  throw std::invalid_argument("unknown strategy '" + name +
                              "' (conservative, bold, aggressive or dummy)");
}

const char* name_of(Strategy strategy) {
  switch (strategy) {
    case Strategy::Conservative:
      return "conservative";
    case Strategy::Bold:
      return "bold";
    case Strategy::Aggressive:
      return "aggressive";
    case Strategy::Dummy:
      return "dummy";
  }
  return "?";
}

namespace {

double area(const Box& b) {
  return std::max(0.0, b.x1 - b.x0) * std::max(0.0, b.y1 - b.y0);
}

double overlap(const Box& a, const Box& b) {
  const double w = std::min(a.x1, b.x1) - std::max(a.x0, b.x0);
  const double h = std::min(a.y1, b.y1) - std::max(a.y0, b.y0);
  return w > 0 && h > 0 ? w * h : 0.0;
}

}  // namespace

std::optional<Box> handle_inside(const Boxes& candidates, const Box& door,
                                 const std::string& handle_class) {
  std::optional<Box> best;
  for (const Box& b : candidates) {
    if (b.class_name != handle_class) continue;
    const double cx = 0.5 * (b.x0 + b.x1), cy = 0.5 * (b.y0 + b.y1);
    if (cx < door.x0 || cx > door.x1 || cy < door.y0 || cy > door.y1) continue;
    if (!best || b.score > best->score) best = b;
  }
  return best;
}

Selection select_box(const Boxes& candidates, const std::optional<Box>& validation,
                     Strategy strategy, double iou_threshold, const std::string& door_class,
                     const std::string& handle_class) {
  Selection out;
  int doors = 0;
  for (const Box& b : candidates)
    if (b.class_name == door_class) ++doors;

  if (strategy == Strategy::Dummy) {
    for (const Box& b : candidates)
      if (b.class_name == door_class && (!out.door || b.score > out.door->score)) out.door = b;
    if (out.door && validation) out.iou = iou(*out.door, *validation);
  } else if (validation) {
    double best = -1;
    for (const Box& b : candidates) {
      if (b.class_name != door_class) continue;  // Algorithm 1: "if b_u is not handle"
      const double l_iou = iou(b, *validation);
      if (l_iou >= iou_threshold && l_iou > best) {
        best = l_iou;
        out.door = b;
      }
    }
    if (out.door) {
      out.iou = best;
    } else if ((strategy == Strategy::Bold && doors > 0) || strategy == Strategy::Aggressive) {
      out.door = *validation;
      out.door->class_name = door_class;
      out.from_validation = true;
    }
  }
  if (out.door) out.handle = handle_inside(candidates, *out.door, handle_class);
  return out;
}

std::optional<Box> select_initial(const Boxes& candidates, const std::optional<Box>& roi,
                                  const std::string& door_class,
                                  std::optional<std::pair<double, double>> image_centre) {
  std::optional<Box> best;
  double best_key[3] = {-1, -1, -1};
  for (const Box& b : candidates) {
    if (b.class_name != door_class) continue;
    double key[3];
    if (roi) {
      const double roi_area = area(*roi);
      const double held = roi_area > 0 ? overlap(b, *roi) / roi_area : 0.0;
      if (held < 0.5) continue;
      key[0] = held;
      key[1] = iou(b, *roi);
      key[2] = b.score;
    } else {
      key[0] = b.score;
      if (image_centre) {
        const double dx = 0.5 * (b.x0 + b.x1) - image_centre->first;
        const double dy = 0.5 * (b.y0 + b.y1) - image_centre->second;
        key[1] = -std::hypot(dx, dy);
      } else {
        key[1] = area(b);
      }
      key[2] = 0;
    }
    if (std::lexicographical_compare(best_key, best_key + 3, key, key + 3)) {
      std::copy(key, key + 3, best_key);
      best = b;
    }
  }
  return best;
}

}  // namespace lintel::fusion
