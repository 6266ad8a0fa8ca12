// The scans behind docs/simulator.md's "What the world's uncertain parameters do": the heavy
// box's mass ranges for 2, 3 and 4 Kheperas, the AS-2 grid over tyre and wall friction, where
// AS-2 starts to hold, and the lone robot's wedge at a slant. Prints the tables (about 35 s of CPU):
//   build/bench/bench_world_ranges_bench
// tests/sim_world_ranges_test.cpp checks the shipped answers in these scenes.
#include <fmt/format.h>

#include <string>
#include <utility>
#include <vector>

#include "tests/world_range_scenes.hpp"

using namespace sbs::sim;
using namespace sbs::sim::world_range_scenes;

namespace {

/// A push's box travel, mm, against heavy_box_mass_g on a grid of 1 g from 1 g (entry k: k + 1 g).
std::vector<double> mass_scan(int n, const std::vector<physics_override>& o, double top_g) {
  std::vector<double> mm;
  for (double m = 1; m <= top_g; m += 1) mm.push_back(heavy_push_mm(n, m, o));
  return mm;
}

/// From the scan: the lightest mass from which every heavier one stalls, g (the top + 1 if none).
double stall_from_g(const std::vector<double>& mm) {
  std::size_t k = mm.size();
  while (k > 0 && mm[k - 1] < stall_mm) --k;
  return static_cast<double>(k + 1);
}
/// From the scan: the heaviest mass up to which every lighter one moves, g (0 if none).
double move_to_g(const std::vector<double>& mm) {
  std::size_t k = 0;
  while (k < mm.size() && mm[k] > moved_mm) ++k;
  return static_cast<double>(k);
}

/// One robot's AS-2 reading at `angle_deg` against `t` with `overrides`, as the table prints it.
std::string as2_row(const char* name, target t, double angle_deg, const std::vector<physics_override>& o) {
  const press p = pressed(t, angle_deg, o);
  std::string v;
  for (const auto& x : o) v += fmt::format(" | {}", x.value);
  return fmt::format("| {} | {:g}{} | {} | {:.1f}, {:.1f} | {:.1f} | {:.1f} | {} | {} |\n", name, angle_deg, v,
                     p.stopped() ? fmt::format("yes, from {:.1f} s", p.still_from_s) : std::string("no"), p.wheel_mm[0],
                     p.wheel_mm[1], p.slid_mm, p.turned_deg,
                     p.stopped() ? fmt::format("{:.1f}", p.end_angle_deg) : std::string("-"),
                     t == target::wall ? std::string("-") : fmt::format("{:.1f}", p.box_mm));
}

}  // namespace

int main() {
  const std::vector<std::pair<std::string, std::vector<physics_override>>> settings{
      {"shipped", {}},
      {"tyre_friction = 0.3", {{"tyre_friction", "0.3"}}},
      {"tyre_friction = 1.0", {{"tyre_friction", "1.0"}}},
      {"box_table_friction = 0.2", {{"box_table_friction", "0.2"}}},
      {"box_table_friction = 0.6", {{"box_table_friction", "0.6"}}},
  };
  std::string t = "| setting | N | N - 1 stall from, g | N move up to, g | N needed, g | N creep (5-50 mm) between, g |\n"
                  "|---|---|---|---|---|---|\n";
  for (const auto& [name, o] : settings) {
    const double top = name.find("0.2") != std::string::npos ? 700 : 400;
    std::vector<std::vector<double>> scan{{}};
    for (int n = 1; n <= 4; ++n) scan.push_back(mass_scan(n, o, top));
    for (int n = 2; n <= 4; ++n) {
      const double lo = stall_from_g(scan[n - 1]), hi = move_to_g(scan[n]);
      t += fmt::format("| {} | {} | {:g} | {:g} | {:g}-{:g} | {:g}-{:g} |\n", name, n, lo, hi, lo, hi, hi, stall_from_g(scan[n]));
    }
  }
  fmt::print("heavy box (N robots head-on, {} mm/s, 5 s; stall < {} mm, move > {} mm; masses on a 1 g grid):\n{}\n",
             push_mm_s, stall_mm, moved_mm, t);
  std::string g = "| target | angle to normal, deg | tyre_friction | wall_friction | wheels stop | wheels mm (L, R) | slid mm | "
                  "turned deg | end angle to normal, deg | box mm |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (target tg : {target::wall, target::heavy_box})
    for (double a : {0.0, 20.0, 45.0, 70.0})
      for (const char* tyre : {"0.3", "0.5", "0.7", "1.0"})
        for (const char* wall : {"0.01", "0.09", "0.3", "0.6"}) {
          if (tg == target::heavy_box && std::string(wall) != "0.09") continue;  // its faces are box_friction's
          g += as2_row(tg == target::wall ? "wall" : "heavy box", tg, a, {{"tyre_friction", tyre}, {"wall_friction", wall}});
        }
  fmt::print("AS-2 (one robot at {} mm/s touching, 3 s, then 2 s measured):\n{}\n", push_mm_s, g);
  // Where AS-2 starts to hold as the tyres grip more: tyre_friction on a grid of 0.01.
  std::string f = "| target | angle to normal, deg | wheels stop from tyre_friction |\n|---|---|---|\n";
  for (target tg : {target::wall, target::heavy_box})
    for (double a : {20.0, 45.0, 70.0}) {
      double from = 0;
      for (int k = 100; k >= 20; --k) {
        if (!pressed(tg, a, {{"tyre_friction", fmt::format("{:.2f}", k / 100.0)}}).stopped()) break;
        from = k / 100.0;
      }
      f += fmt::format("| {} | {:g} | {:.2f} |\n", tg == target::wall ? "wall" : "heavy box", a, from);
    }
  fmt::print("{}\n", f);
  // One robot at a slant wedges the box along with more than its straight push (its tyres hold
  // sideways while its motors push): the lightest heavy_box_mass_g from which one robot
  // stalls it (box under 5 mm in 5 s) at every heavier mass, on a grid of 1 g.
  std::string l = "| angle to the face's normal, deg | one robot stalls it from, g |\n|---|---|\n";
  for (double a : {0.0, 10.0, 20.0, 30.0, 45.0, 60.0, 70.0}) {
    double from = 200;
    while (from > 1 && pressed(target::heavy_box, a, {{"heavy_box_mass_g", fmt::format("{}", from - 1)}}).box_mm < stall_mm)
      --from;
    l += fmt::format("| {:g} | {:g} |\n", a, from);
  }
  fmt::print("{}", l);
  return 0;
}
