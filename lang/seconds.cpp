#include "lang/seconds.hpp"

#include <cmath>

#include <fmt/format.h>

namespace sbs {

double exact_seconds(double s) {
  // Below 9e9 s, s * 1e6 stays under 2^53: whole microseconds are exact doubles.
  if (!std::isfinite(s) || std::abs(s) > 9e9) return s;
  return std::round(s * 1e6) / 1e6;
}

std::string seconds_text(double s) { return fmt::format("{}", exact_seconds(s)); }

}  // namespace sbs
