#include "base/json.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

namespace hysim::base {

std::string json_text(const Json& value) { return value.dump(-1, ' ', false, Json::error_handler_t::replace); }

Json rounded_number(double value, int significant_digits) {
  if (!std::isfinite(value)) return nullptr;
  char text[40];
  std::snprintf(text, sizeof text, "%.*g", significant_digits, value);
  const double rounded = std::strtod(text, nullptr) + 0.0;  // + 0.0 folds -0 to 0
  constexpr double kExactIntegers = 9007199254740992.0;     // 2^53: every integer below is a double
  if (std::floor(rounded) == rounded && std::fabs(rounded) < kExactIntegers) return static_cast<std::int64_t>(rounded);
  return rounded;
}

}  // namespace hysim::base
