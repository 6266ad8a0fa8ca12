#pragma once
// `sbs compare A B --svg OUT`: the two files side by side on the same worlds. Per situation A's
// and B's success rates with their 95% Wilson intervals, the paired difference B - A with its
// 95% interval (Newcombe) and McNemar's p, and the changes' recognition times of both.
#include <ostream>

#include "lab/compare.hpp"
#include "lab/experiment.hpp"

namespace sbs::sim {

/// Writes the figure of `cmp`, the comparison of batches `a` and `b` (compare_batches).
void write_comparison_svg(std::ostream& out, const experiment_data& a, const experiment_data& b, const comparison& cmp);

}  // namespace sbs::sim
