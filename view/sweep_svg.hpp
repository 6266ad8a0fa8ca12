#pragma once
// The figure of a sweep (`sbs sweep --svg`). One varied key: per situation a panel of success
// rate against the key, one line per file with its 95% Wilson interval at each point. Two
// keys: per file and situation a heat map of the success rate over the grid. The axes carry
// each key and its unit; the title names the files, the trials and the seed, so the figure
// reads without the JSON.
#include <ostream>
#include <string>

#include "lab/sweep.hpp"

namespace sbs::sim {

/// Writes the figure of `d`; throws std::invalid_argument for more than two varied keys.
void write_sweep_svg(std::ostream& out, const sweep_data& d);

/// Why `d`'s grid cannot be drawn ("" when it can): a figure has one or two varied keys.
std::string sweep_svg_problem(const sweep_config& c);

}  // namespace sbs::sim
