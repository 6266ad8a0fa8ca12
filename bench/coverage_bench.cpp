// What runtime coverage costs: the default experiment batch (4 situations x 30 trials + the 12
// changes, as `sbs experiment FILE` runs it) with coverage off and on, alternating, and the
// medians and their ratio (docs/evidence.md allows at most 10% more wall time). Usage:
//   bench_coverage_bench [RULES] [REPEATS] [JOBS]   (defaults: rules/yamada-saito.sbs 3 2)
// Run from the source tree.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "bench/batch_setup.hpp"
#include "lab/experiment.hpp"
#include "lab/experiment_report.hpp"

int main(int argc, char** argv) {
  std::string rules_file = argc > 1 ? argv[1] : "rules/yamada-saito.sbs";
  int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 3;
  unsigned jobs = argc > 3 ? static_cast<unsigned>(std::atoi(argv[3])) : 2;
  auto rules = sbs::bench::compile_rules(rules_file);
  if (!rules) return 1;
  auto c = sbs::bench::default_batch(rules_file);
  std::vector<double> off, on, cpu_off, cpu_on;  // wall s; process CPU s (less hit by other load)
  std::string table_off, table_on;
  for (int r = 0; r < repeats; ++r)
    for (bool cov : {false, true}) {
      c.coverage = cov;
      auto t0 = std::chrono::steady_clock::now();
      const std::clock_t c0 = std::clock();
      auto d = sbs::sim::run_experiment(rules, c, jobs);
      double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
      (cov ? on : off).push_back(wall);
      (cov ? cpu_on : cpu_off).push_back(cpu);
      d.coverage = {};
      (cov ? table_on : table_off) = sbs::sim::format_table(d);
      fmt::print("repeat {} coverage {}: {:.2f} s wall, {:.2f} s CPU\n", r + 1, cov ? "on " : "off", wall, cpu);
    }
  auto median = [](std::vector<double> v) { return sbs::sim::median(std::move(v)); };
  const double m_off = median(off), m_on = median(on);
  fmt::print("bench: default batch of {} on {} jobs, {} repeats: coverage off median {:.2f} s, "
             "on {:.2f} s, ratio on/off {:.3f}; same table with and without: {}\n",
             rules_file, jobs, repeats, m_off, m_on, m_on / m_off, table_on == table_off ? "yes" : "NO");
  fmt::print("bench: CPU time (all threads) median off {:.2f} s, on {:.2f} s, ratio on/off {:.3f}\n",
             median(cpu_off), median(cpu_on), median(cpu_on) / median(cpu_off));
  return table_on == table_off ? 0 : 1;
}
