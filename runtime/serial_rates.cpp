#include "runtime/serial_rates.hpp"

#include <fmt/core.h>

#include <algorithm>

namespace sbs {

std::span<const int> dialect_bauds(serial_dialect d) {
  static constexpr int khepera[] = {9600, 19200, 38400};
  static constexpr int epuck[] = {115200};
  return d == serial_dialect::epuck ? std::span<const int>(epuck) : std::span<const int>(khepera);
}

bool dialect_baud(serial_dialect d, int baud) {
  const auto b = dialect_bauds(d);
  return std::find(b.begin(), b.end(), baud) != b.end();
}

std::vector<int> every_dialect_baud() {
  std::vector<int> all;
  for (const serial_dialect d : {serial_dialect::khepera, serial_dialect::epuck})
    for (const int b : dialect_bauds(d)) all.push_back(b);
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  return all;
}

std::string dialect_bauds_text(serial_dialect d) {
  const auto b = dialect_bauds(d);
  std::string out;
  for (std::size_t i = 0; i < b.size(); ++i)
    out += fmt::format("{}{}", i == 0 ? "" : i + 1 == b.size() ? " or " : ", ", b[i]);
  return out;
}

}  // namespace sbs
