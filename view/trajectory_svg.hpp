#pragma once
// A trajectory plot in the style of the paper's figures 9-13: the table, the goal wall, the
// lamp, each robot's path coloured by the situation it was in, each box's path, start and end
// marks, a legend.
#include <ostream>

#include "sim/runner.hpp"
#include "sim/scenario.hpp"

namespace sbs::sim {

/// Writes an SVG of `r` (run with run_options::keep_paths) on `s`'s table, with a scale bar;
/// `caption` (the rules file, trial and seed: "S3 - rules/yamada-saito.sbs - seed 1") is
/// written under the table and in the title.
void write_trajectory_svg(std::ostream& out, const scenario& s, const run_result& r, const std::string& caption = {});

}  // namespace sbs::sim
