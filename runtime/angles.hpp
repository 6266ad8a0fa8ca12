#pragma once
// Headings as they are shown and stored: degrees in (-180, 180] (a robot that has turned five
// times is at its heading, not at 1800 deg).
#include <cmath>

namespace sbs {

/// `deg` wrapped into (-180, 180].
inline double normalize_deg(double deg) {
  if (deg > -180 && deg <= 180) return deg == 0 ? 0.0 : deg;  // fmod's answer, without the call
  if (!std::isfinite(deg)) return deg;
  double d = std::fmod(deg, 360.0);  // (-360, 360)
  if (d > 180) d -= 360;
  else if (d <= -180) d += 360;
  return d == 0 ? 0.0 : d;  // no -0: printed "-0.0"
}

/// `deg` rounded to `decimals` places, then wrapped into (-180, 180], so that the printed
/// text is in range too (-179.97 printed with one decimal is 180.0, not -180.0).
inline double normalize_deg_rounded(double deg, int decimals) {
  const double scale = std::pow(10.0, decimals);
  return normalize_deg(std::round(normalize_deg(deg) * scale) / scale);
}

}  // namespace sbs
