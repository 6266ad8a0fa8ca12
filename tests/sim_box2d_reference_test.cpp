// The patches that only save work (third_party/box2d/patches, cmake/box2d.cmake's list) give
// Box2D's own numbers: this suite is the simulator built on the reference Box2D, without
// them, and its golden runs must end in the same state hashes as the simulator's
// (tests/sim_golden_runs.hpp, which tests/sim_golden_hash_test.cpp checks on the full one).
#include <doctest/doctest.h>

#include "sim_golden_runs.hpp"

TEST_CASE("on the reference Box2D the golden runs end in the same state hashes") {
  for (const auto& g : sbs_test::golden_runs) {
    CAPTURE(g.scenario);
    CAPTURE(g.seed);
    CHECK(sbs_test::golden_hash(g.scenario, g.seed, 1) == g.hash);
  }
}
