#pragma once
// A benchmark's numeric flag, read as the benchmarks' users type it: one parser, so every bench
// names a bad value the same way (the flag, the value, the range) and exits 2 before any work.
#include <cmath>
#include <cstdlib>
#include <string>

#include <fmt/core.h>

namespace sbs::bench {

/// The value after flag argv[i] (advancing i) as a number in [lo, hi], whole when `whole`;
/// otherwise prints "PROGRAM: FLAG 'VALUE': expected ..." to stderr and exits with code 2.
inline double number_arg(const char* program, int& i, int argc, char** argv, double lo, double hi, bool whole) {
  const std::string flag = argv[i];
  if (i + 1 >= argc) {
    fmt::print(stderr, "{}: {} needs a value\n", program, flag);
    std::exit(2);
  }
  const std::string v = argv[++i];
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !(x >= lo && x <= hi) || (whole && x != std::floor(x))) {
    fmt::print(stderr, "{}: {} '{}': expected {} from {:g} to {:g}\n", program, flag, v,
               whole ? "a whole number" : "a number", lo, hi);
    std::exit(2);
  }
  return x;
}

}  // namespace sbs::bench
