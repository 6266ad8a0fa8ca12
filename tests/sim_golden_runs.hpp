// The golden runs: the paper's rules (rules/yamada-saito.sbs) on the shipped s3 and swarm-400
// for 60 simulated s, as bench_sim_bench --seconds 60 --hashes runs them (not stopped at
// success), and each run's final world::state_hash(). A change that moves any trajectory
// changes them: its commit updates the table and says why. Shared by
// tests/sim_golden_hash_test.cpp (the simulator as built) and
// tests/sim_box2d_reference_test.cpp (the same simulator on Box2D without the patches that
// only save work: they must change no run).
#pragma once
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "lang/compile.hpp"
#include "sim/runner.hpp"
#include "sim/scenario.hpp"
#include "sim/world.hpp"

namespace sbs_test {

struct golden_run {
  const char* scenario;  ///< a file in sim/scenarios
  std::uint64_t seed;
  std::uint64_t hash;  ///< the final world::state_hash() after 60 s, for any thread count
};

/// Measured with the interposed Box2D (Debian's libbox2d.so and this project's definitions
/// before them) and again with the patched static Box2D: the same.
inline const std::vector<golden_run> golden_runs = {
    {"s3.toml", 1, 0x63843dce4cea8c96ull},        {"s3.toml", 2, 0xe9bb7919ad9759e4ull},
    {"s3.toml", 3, 0x9a3e19080d9b0c6eull},        {"swarm-400.toml", 1, 0x4767a3b130c0cc7eull},
    {"swarm-400.toml", 2, 0x28d5b64c058ee0c7ull}, {"swarm-400.toml", 3, 0xbd1a02bb462b3cdfull},
};

/// The final state hash of the paper's rules on `scenario_file` after `seconds`.
inline std::uint64_t golden_hash(const std::string& scenario_file, std::uint64_t seed, int threads,
                                 double seconds = 60) {
  auto out = sbs::compile_file(source_dir() + "/rules/yamada-saito.sbs");
  if (!out.rules) throw std::runtime_error("rules/yamada-saito.sbs does not compile");
  const auto rules = std::make_shared<const sbs::compiled_rules>(std::move(*out.rules));
  const auto s = sbs::sim::load_scenario(source_dir() + "/sim/scenarios/" + scenario_file);
  sbs::sim::run_options o;
  o.time_limit_s = seconds;
  o.stop_at_success = false;
  o.threads = threads;
  std::uint64_t hash = 0;
  o.on_step = [&](sbs::sim::world& w) { hash = w.state_hash(); };
  sbs::sim::run_scenario(rules, s, seed, o);
  return hash;
}

}  // namespace sbs_test
