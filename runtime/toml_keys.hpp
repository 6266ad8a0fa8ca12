#pragma once
// What the TOML readers (robot model files, scenario files) say about a key: its dotted name
// and the kind of value found, in one place so that their messages read alike.
#include <string>
#include <string_view>
#include <toml++/toml.h>

namespace sbs {

/// "prefix.key", or "key" at the top level.
inline std::string toml_key(const std::string& prefix, std::string_view key) {
  return prefix.empty() ? std::string(key) : prefix + "." + std::string(key);
}

/// The kind of a TOML value with its article, as a message names it: "a string", "an integer".
inline std::string toml_type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    default: return "a date/time";
  }
}

}  // namespace sbs
