#pragma once
// The moments a run's picture marks across every robot's timeline: the scenario's events that
// fired before the run ended (a robot or a box put on the table, taken off, a robot broken).
#include <string>
#include <vector>

#include "sim/runner.hpp"
#include "sim/scenario.hpp"

namespace sbs::sim {

/// One event of the run, as a timeline marks it.
struct run_mark {
  double time_s = 0;  ///< when it fired, s of simulated time
  std::string label;  ///< short: "+r3" (added), "-box b1" (removed), "x r2" (broken)
};

/// The events of `s` at or before `r`'s end, in time order; events at the same time are one
/// mark, their labels joined by spaces ("-box b1 +box b2 +r2").
std::vector<run_mark> run_marks(const scenario& s, const run_result& r);

}  // namespace sbs::sim
