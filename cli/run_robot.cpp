// Placeholder until the serial driver's helper replaces this file with the real
// `sbs run --robot` (see run_options.hpp).
#include <fmt/core.h>

#include "run_options.hpp"

namespace sbs::cli {

int run_on_robot(const run_options&) {
  fmt::print(stderr, "sbs run --robot: the serial driver is not built yet\n");
  return 2;
}

}  // namespace sbs::cli
