// The simulator's runs, bit for bit: the golden runs (tests/sim_golden_runs.hpp) end in their
// recorded state hashes with 1 and 2 threads. A change that moves a trajectory fails here
// until its commit updates the table and says why.
#include <doctest/doctest.h>

#include "sim_golden_runs.hpp"

TEST_CASE("the golden runs end in their recorded state hashes, with 1 and 2 threads") {
  for (const auto& g : sbs_test::golden_runs)
    for (const int threads : {1, 2}) {
      CAPTURE(g.scenario);
      CAPTURE(g.seed);
      CAPTURE(threads);
      CHECK(sbs_test::golden_hash(g.scenario, g.seed, threads) == g.hash);
    }
}
