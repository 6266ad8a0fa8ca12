#pragma once
// Text for SVG and HTML: the characters markup gives a meaning to, as entities.
#include <string>

namespace sbs::sim {

/// `s` with < > & " written as entities: safe in element text and in quoted attributes.
inline std::string xml_escape(const std::string& s) {
  std::string o;
  for (char ch : s) {
    if (ch == '<') o += "&lt;";
    else if (ch == '>') o += "&gt;";
    else if (ch == '&') o += "&amp;";
    else if (ch == '"') o += "&quot;";
    else o += ch;
  }
  return o;
}

}  // namespace sbs::sim
