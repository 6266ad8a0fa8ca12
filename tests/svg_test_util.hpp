#pragma once
// Reading an SVG's elements in the figure tests: an attribute of the element that starts at a
// given offset, as text or as a number.
#include <doctest/doctest.h>

#include <cstddef>
#include <string>

namespace sbs::svg_test {

/// The value of attribute `name` in the element whose tag starts at `at` (required to be there).
inline std::string attribute(const std::string& svg, std::size_t at, const std::string& name) {
  const auto end = svg.find('>', at);
  const auto a = svg.find(" " + name + "=\"", at);
  REQUIRE(a != std::string::npos);
  REQUIRE(a < end);
  const auto v = a + name.size() + 3;
  return svg.substr(v, svg.find('"', v) - v);
}

/// The same attribute as a number (SVG user units for coordinates).
inline double number(const std::string& svg, std::size_t at, const std::string& name) {
  return std::stod(attribute(svg, at, name));
}

}  // namespace sbs::svg_test
