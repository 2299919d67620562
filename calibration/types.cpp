// Names of the enums as they appear in YAML, and the error measures of the reports.
#include "calibration/types.hpp"

#include <cmath>

namespace lintel::calibration {

std::string to_string(Mode mode) {
  return mode == Mode::kEyeInHand ? "eye_in_hand" : "eye_to_hand";
}

std::string to_string(HandEyeMethod method) {
  switch (method) {
    case HandEyeMethod::kTsai:
      return "tsai";
    case HandEyeMethod::kPark:
      return "park";
    case HandEyeMethod::kHoraud:
      return "horaud";
    case HandEyeMethod::kAndreff:
      return "andreff";
    case HandEyeMethod::kDaniilidis:
      return "daniilidis";
  }
  return "?";
}

Mode parse_mode(const std::string& text) {
  if (text == "eye_in_hand") return Mode::kEyeInHand;
  if (text == "eye_to_hand") return Mode::kEyeToHand;
  throw CalibrationError("mode '" + text + "' is not eye_in_hand or eye_to_hand");
}

HandEyeMethod parse_method(const std::string& text) {
  for (HandEyeMethod method : kAllMethods)
    if (to_string(method) == text) return method;
  throw CalibrationError("initial method '" + text +
                         "' is not one of tsai, park, horaud, andreff, daniilidis, best");
}

RobustLoss parse_loss(const std::string& text) {
  if (text == "none") return RobustLoss::kNone;
  if (text == "huber") return RobustLoss::kHuber;
  if (text == "cauchy") return RobustLoss::kCauchy;
  throw CalibrationError("loss '" + text + "' is not none, huber or cauchy");
}

double rotation_error_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const Eigen::AngleAxisd delta(a.linear().transpose() * b.linear());
  return std::abs(delta.angle()) * 180.0 / M_PI;
}

double translation_error_mm(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm() * 1000.0;
}

}  // namespace lintel::calibration
