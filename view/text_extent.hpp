#pragma once
// How wide a line of SVG text will be, estimated without a font: the plots lay their legends
// out in rows with it. Per character, from DejaVu Sans's advances rounded up (Debian's default
// sans-serif; narrower fonts only leave more room).
#include <string>

namespace sbs::sim {

/// The estimated width of `utf8` in a sans-serif font of `font_px` px (bold ~8% wider), px;
/// a character outside ASCII counts 1 em.
inline double estimated_text_width_px(const std::string& utf8, double font_px, bool bold = false) {
  const std::string narrow = " .,:;'!|il", half = "ftrj()[]-/", wide = "mwMW%";
  double em = 0;
  for (unsigned char ch : utf8) {
    if ((ch & 0xC0) == 0x80) continue;  // a continuation byte: counted with its lead
    if (ch >= 0x80) em += 1.0;
    else if (narrow.find(static_cast<char>(ch)) != std::string::npos) em += 0.34;
    else if (half.find(static_cast<char>(ch)) != std::string::npos) em += 0.44;
    else if (wide.find(static_cast<char>(ch)) != std::string::npos) em += 1.0;
    else if (ch >= 'A' && ch <= 'Z') em += 0.78;
    else em += 0.65;
  }
  return em * font_px * (bold ? 1.08 : 1.0);
}

}  // namespace sbs::sim
