#pragma once
// A batch's summary figure (`sbs experiment --svg-dir DIR` writes DIR/summary.svg): per
// situation the success rate with its 95% Wilson interval, the times to success as a strip of
// dots with their median, and the situation changes' recognition times (the slowest robot's,
// each robot's as a small dot, "not recognized" when some robot never was).
#include <ostream>
#include <string>

#include "lab/experiment.hpp"

namespace sbs::sim {

/// Writes the summary figure of `d` headed by `title` (e.g. the rule file).
void write_summary_svg(std::ostream& out, const experiment_data& d, const std::string& title);

}  // namespace sbs::sim
