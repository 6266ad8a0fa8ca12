// Times the default experiment batch (4 situations x 30 trials + the 12 changes) on the
// library, as `sbs experiment` runs it, and prints the figures: wall time, runs, simulated
// seconds per wall second, and the table. Usage:
//   bench_experiment_bench [RULES] [TRIALS] [JOBS] [SEED] [SITUATION|all]
// (defaults: rules/yamada-saito.sbs 30 2 1 all; run from the source tree or give paths).
#include <chrono>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>

#include <fmt/core.h>

#include "bench/batch_setup.hpp"
#include "lab/experiment.hpp"
#include "lab/experiment_report.hpp"

int main(int argc, char** argv) {
  std::string rules_file = argc > 1 ? argv[1] : "rules/yamada-saito.sbs";
  int trials = argc > 2 ? std::atoi(argv[2]) : 30;
  unsigned jobs = argc > 3 ? static_cast<unsigned>(std::atoi(argv[3])) : 2;
  std::uint64_t seed = argc > 4 ? std::strtoull(argv[4], nullptr, 10) : 1;
  std::string situation = argc > 5 ? argv[5] : "all";
  auto rules = sbs::bench::compile_rules(rules_file);
  if (!rules) return 1;
  auto c = sbs::bench::default_batch(rules_file);
  c.trials = trials;
  c.seed = seed;
  if (situation != "all") {
    c.situations = {situation};
    c.transitions = false;
  }
  auto t0 = std::chrono::steady_clock::now();
  auto d = sbs::sim::run_experiment(rules, c, jobs);
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  double sim_s = 0;
  for (const auto& t : d.trials) sim_s += t.end_s;
  fmt::print("{}", sbs::sim::format_table(d));
  fmt::print("\nbench: {} runs ({} static, {} changes) on {} jobs in {:.2f} s wall; "
             "static trials simulated {:.0f} s ({:.0f} simulated s per wall s)\n",
             d.trials.size() + d.transitions.size(), d.trials.size(), d.transitions.size(), jobs,
             wall, sim_s, sim_s / wall);
  return 0;
}
