#include "serial_dialect.hpp"

#include <fmt/core.h>

#include <algorithm>

namespace sbs {

const dialect_facts& facts(serial_dialect d) {
  // The Khepera: RS-232 8N2. The e-puck: 8N1. Their rates: runtime/serial_rates.cpp.
  auto rates = [](serial_dialect of) { return std::vector<int>(dialect_bauds(of).begin(), dialect_bauds(of).end()); };
  static const dialect_facts khepera{"Khepera", rates(serial_dialect::khepera), 2, 11};
  static const dialect_facts epuck{"e-puck", rates(serial_dialect::epuck), 1, 10};
  return d == serial_dialect::epuck ? epuck : khepera;
}

double line_time_s(serial_dialect d, std::size_t chars, int baud) {
  return baud > 0 ? double(chars) * facts(d).bits_per_char / baud : 0.0;
}

}  // namespace sbs
