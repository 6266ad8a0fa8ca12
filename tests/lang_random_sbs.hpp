#pragma once
// A random .sbs text generator for the language tests: valid files with n states, random
// conditions (not/and/or/parentheses), sets that extend each other, and `never`s. The text
// goes through the real parser and checker, so the tests exercise the whole pipeline.
#include <cstdint>
#include <string>

#include <fmt/core.h>

namespace sbs::test {

/// splitmix64: small, fast, the same on every platform.
struct rng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  int below(int n) { return static_cast<int>(next() % static_cast<std::uint64_t>(n)); }
};

struct random_file_options {
  int states = 8;     ///< 1..64
  int behaviors = 20;
  int sets = 3;
  int depth = 3;      ///< expression depth
  bool nevers = true;
};

inline std::string random_expr(rng& r, int n, int depth) {
  int k = depth <= 0 ? 0 : r.below(5);
  switch (k) {
    case 0:
    case 1: return fmt::format("s{}", r.below(n));
    case 2: return "not " + random_expr(r, n, depth - 1);
    case 3: return fmt::format("({} and {})", random_expr(r, n, depth - 1), random_expr(r, n, depth - 1));
    default: return fmt::format("{} or {}", random_expr(r, n, depth - 1), random_expr(r, n, depth - 1));
  }
}

/// A valid file; states are s0..s{n-1}, sets X-1..X-k, behaviors B-1..B-b (numbers shuffled).
inline std::string random_sbs(std::uint64_t seed, const random_file_options& o) {
  rng r{seed};
  std::string t = "# generated\nsensors { front = 1 2 3 4  back = 6 7  left = 0  right = 5 }\n";
  static const char* groups[] = {"front", "back", "left", "right"};
  t += "states {\n";
  for (int i = 0; i < o.states; ++i) {
    switch (r.below(6)) {
      case 0: t += fmt::format("  s{} = object({})\n", i, groups[r.below(4)]); break;
      case 1: t += fmt::format("  s{} = light({})\n", i, groups[r.below(4)]); break;
      case 2: t += fmt::format("  s{} = robot({})\n", i, groups[r.below(4)]); break;
      case 3: t += fmt::format("  s{} = robot-leaving({})\n", i, groups[r.below(4)]); break;
      case 4: t += fmt::format("  s{} = no-rotation\n", i); break;
      default: t += fmt::format("  s{} = object({})  # comment\n", i, groups[r.below(4)]);
    }
  }
  if (o.nevers && r.below(2)) t += "  never " + random_expr(r, o.states, 2) + "\n";
  t += "}\nactions {\n  a0 = drive(60 mm/s, 60 mm/s)\n  a1 = turn(90 deg) then stop() for 1 s\n"
       "  a2 = turn-toward(robot) then drive(10 mm/s, -10 mm/s) for 300 ms\n}\n";
  t += "recognizer { cycle = 100 ms  t_M = 300 s  t_T = 10 }\n";
  t += "situations {\n  S1 = M and T -> X-1\n  S2 = M and not T -> X-1\n  S3 = not M -> X-1\n}\n";
  // Numbers 1..b, shuffled, spread over the sets; X-k extends X-(k-1) sometimes.
  std::vector<int> numbers(static_cast<size_t>(o.behaviors));
  for (int i = 0; i < o.behaviors; ++i) numbers[static_cast<size_t>(i)] = i + 1;
  for (int i = o.behaviors - 1; i > 0; --i) std::swap(numbers[static_cast<size_t>(i)], numbers[static_cast<size_t>(r.below(i + 1))]);
  size_t next = 0;
  for (int s = 1; s <= o.sets; ++s) {
    t += fmt::format("sbs X-{}{} {{\n", s, s > 1 && r.below(2) ? fmt::format(" extends X-{}", s - 1) : "");
    int count = s == o.sets ? o.behaviors - static_cast<int>(next) : o.behaviors / o.sets;
    for (int i = 0; i < count && next < numbers.size(); ++i)
      t += fmt::format("  B-{}: if {} then a{}\n", numbers[next++], random_expr(r, o.states, o.depth), r.below(3));
    t += "}\n";
  }
  t += "default a0\n";
  return t;
}

}  // namespace sbs::test
