#include "serial_dialect.hpp"

#include <fmt/core.h>

#include <algorithm>

#include "epuck_protocol.hpp"
#include "khepera_protocol.hpp"

namespace sbs {

const dialect_facts& facts(serial_dialect d) {
  // The Khepera: RS-232 8N2 at 9600-38400 (khepera.md). The e-puck: 8N1, its Bluetooth link at
  // 115200 (robots/e-puck.toml says where each figure comes from).
  static const dialect_facts khepera{"Khepera", "a Khepera", {9600, 19200, 38400}, 2, 11};
  static const dialect_facts epuck{"e-puck", "an e-puck", {115200}, 1, 10};
  return d == serial_dialect::epuck ? epuck : khepera;
}

bool dialect_baud(serial_dialect d, int baud) {
  const auto& b = facts(d).bauds;
  return std::find(b.begin(), b.end(), baud) != b.end();
}

std::string dialect_bauds_text(serial_dialect d) {
  const auto& b = facts(d).bauds;
  std::string out;
  for (std::size_t i = 0; i < b.size(); ++i)
    out += fmt::format("{}{}", i == 0 ? "" : i + 1 == b.size() ? " or " : ", ", b[i]);
  return out;
}

double line_time_s(serial_dialect d, std::size_t chars, int baud) {
  return baud > 0 ? double(chars) * facts(d).bits_per_char / baud : 0.0;
}

std::optional<serial_dialect> dialect_of_reply(std::string_view line) {
  auto without_crlf = [](std::string_view s) { return s.substr(0, s.size() - 2); };
  if (line == without_crlf(khepera::protocol_error_reply)) return serial_dialect::khepera;
  if (line == without_crlf(epuck::unknown_command_reply)) return serial_dialect::epuck;
  if (khepera::parse_version(line)) return serial_dialect::khepera;
  if (epuck::parse_version(line)) return serial_dialect::epuck;
  return std::nullopt;
}

}  // namespace sbs
