#pragma once
// What `sbs run` prints when a simulated run ends: the headline (boxes at the goal, time,
// how it ended), then per robot its situations for a small world, or for a large one the
// totals over all robots, so that a swarm's summary stays a few lines.
#include <cstddef>
#include <cstdint>
#include <string>

#include "sim/runner.hpp"

namespace sbs::cli {

/// Worlds of at most this many robots get one block per robot without --verbose.
inline constexpr std::size_t per_robot_summary_max = 8;

/// The summary of `res` (scenario `name`, `seed`), lines ending in '\n'; per robot when
/// `verbose` or the world is small.
std::string run_summary(const std::string& name, std::uint64_t seed, const sim::run_result& res, bool verbose);

}  // namespace sbs::cli
