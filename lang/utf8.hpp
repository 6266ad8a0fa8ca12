#pragma once
// UTF-8 as the diagnostics read it: a sequence's length and its code point, strictly (no
// overlong forms, no surrogates, nothing beyond U+10FFFF), so that bytes which are not UTF-8
// are shown as bytes.
#include <cstddef>
#include <string_view>

namespace sbs {

/// The length of the valid UTF-8 sequence at s[i] (1-4 bytes), or 0 when the byte there does
/// not start one (a stray continuation byte, an overlong form, a surrogate, beyond U+10FFFF,
/// cut off by the end of `s`).
inline std::size_t utf8_length(std::string_view s, std::size_t i) {
  auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  unsigned char c = b(i);
  if (c < 0x80) return 1;
  std::size_t n = c >= 0xC2 && c <= 0xDF ? 2 : c >= 0xE0 && c <= 0xEF ? 3 : c >= 0xF0 && c <= 0xF4 ? 4 : 0;
  if (n == 0 || i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k)
    if ((b(i + k) & 0xC0) != 0x80) return 0;
  if (c == 0xE0 && b(i + 1) < 0xA0) return 0;  // overlong
  if (c == 0xED && b(i + 1) > 0x9F) return 0;  // surrogate
  if (c == 0xF0 && b(i + 1) < 0x90) return 0;  // overlong
  if (c == 0xF4 && b(i + 1) > 0x8F) return 0;  // beyond U+10FFFF
  return n;
}

/// The code point of the valid sequence of `n` = utf8_length(s, i) bytes at s[i].
inline char32_t utf8_code_point(std::string_view s, std::size_t i, std::size_t n) {
  static constexpr unsigned char lead_bits[] = {0, 0x7F, 0x1F, 0x0F, 0x07};
  char32_t cp = static_cast<unsigned char>(s[i]) & lead_bits[n];
  for (std::size_t k = 1; k < n; ++k) cp = (cp << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3F);
  return cp;
}

}  // namespace sbs
