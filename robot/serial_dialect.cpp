#include "serial_dialect.hpp"

#include <fmt/core.h>

#include <algorithm>

#include "epuck_protocol.hpp"
#include "khepera_protocol.hpp"

namespace sbs {

const dialect_facts& facts(serial_dialect d) {
  // The Khepera: RS-232 8N2. The e-puck: 8N1. Their rates: runtime/serial_rates.cpp.
  auto rates = [](serial_dialect of) { return std::vector<int>(dialect_bauds(of).begin(), dialect_bauds(of).end()); };
  static const dialect_facts khepera{"Khepera", "a Khepera", rates(serial_dialect::khepera), 2, 11};
  static const dialect_facts epuck{"e-puck", "an e-puck", rates(serial_dialect::epuck), 1, 10};
  return d == serial_dialect::epuck ? epuck : khepera;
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
