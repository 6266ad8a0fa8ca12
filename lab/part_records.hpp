#pragma once
// The per-run records of one part of a batch, checked against the part's own header before a
// merge counts them: a part edited by hand, cut short or taken from another shard would
// otherwise change the table without a word.
#include <string>

#include "lab/experiment.hpp"

namespace sbs::sim {

/// Throws experiment_error "NAME: S1 trial 3: WHY" unless `d` holds exactly the static trials
/// and changes of its shards (all of them when it is unsharded), each once, of the header's
/// situations and trial count, with times a run can give: finite, 0 <= end_s <= the time
/// limit, success_s in [0, end_s] with success and -1 without, 0 <= true_s <= robot_s; and when it
/// counts lines 0 <= line_side_push <= line_events and 0 <= line_s <= line_events x end_s.
void check_part_records(const experiment_data& d, const std::string& name);

/// Why a static trial's record cannot be a run's, as above (times, line counts), with the
/// batch's time limit (0: the scenario's); "" when it can.
std::string trial_record_problem(const trial_result& t, double time_limit_s, bool lines_counted);

}  // namespace sbs::sim
