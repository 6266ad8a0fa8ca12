#pragma once
// What a batch's raw results say: per situation success rate with its Wilson interval, time to
// success, the share of robot-time in the true situation, behavior firing counts and the
// behaviors that never fired; per change whether every robot recognized it and how fast.
// As a text table (stdout of `sbs experiment` and `sbs merge`) and as JSON (docs/experiments.md shape),
// which also carries the raw trials so that shards merge into exactly the unsharded result.
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "lab/experiment.hpp"

namespace sbs::sim {

/// A JSON part that cannot be read or merged. what() names the file and the reason.
class experiment_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One situation's statistics.
struct situation_summary {
  std::string name;                 ///< "S1"
  int trials = 0, successes = 0;
  double success_rate = 0;          ///< successes / trials, 0..1
  double ci_low = 0, ci_high = 1;   ///< 95% Wilson interval of the rate
  /// Time to success over the successful trials, simulated s (none without a success).
  std::optional<double> median_s, min_s, max_s;
  double true_share = 0;            ///< robot-time in the true situation / all robot-time, 0..1
  std::map<std::string, long> fired;       ///< selections per behavior ID, summed over trials
  std::vector<behavior_ref> never_fired;   ///< behaviors of the situation's set with 0 selections
  /// Lines of robots over the trials (experiment_data::lines_counted): line events, trials
  /// with at least one, events a side-push followed, and the time lines held, s.
  long line_events = 0, line_side_push = 0;
  int trials_with_line = 0;
  double line_s = 0;
};

/// Statistics of every situation present in `d`, in the config's order.
std::vector<situation_summary> summarize(const experiment_data& d);

/// Median of `v` (mean of the two middle values for an even count); v must not be empty.
double median(std::vector<double> v);

/// The text table: situations, behaviors fired / never fired, changes.
std::string format_table(const experiment_data& d);

/// The one limit every static situation ran with, s: --time's, or the scenarios' when they
/// agree; nullopt when they differ or none is known (results that did not record it).
std::optional<double> common_limit_s(double flag_s, const std::map<std::string, double>& limits_s);

/// The time limit a batch's static trials ran with, as its header says it: "time limit
/// 1800 s (the scenario's)", "time limit 600 s (--time)", "time limits S1 1800 s, S2 600 s
/// (the scenarios')"; "time limit of the scenario" for results that did not record it.
/// `flag_s`: the value of --time, 0 when not given; `situations`: the order to list them in.
std::string time_limit_text(double flag_s, const std::vector<std::string>& situations,
                            const std::map<std::string, double>& limits_s);

/// The JSON document (docs/experiments.md: {"situations": [...], "transitions": [...], ...}), pretty-printed.
std::string to_json_text(const experiment_data& d);

/// One CSV row per static trial (RFC 4180, a header line; docs/experiments.md "--csv"):
/// `label` (a column of its own when not empty: compare's A or B), the rules' hash, situation,
/// index, seed, world fingerprint, success, times, true-situation share, then every scalar
/// physics key in effect as `physics.KEY`. pandas and R read it as it is.
std::string trials_csv(const experiment_data& d, const std::string& label = "", bool header = true);

/// Reads a document written by to_json_text; `file` names it in errors.
experiment_data parse_json_text(const std::string& text, const std::string& file);

/// Joins shards of one batch: same rules, seed, trials, situations and shard count, no shard
/// twice. The result is the unsharded batch's when every shard is there (then `shards` is
/// empty), else it lists the shards held. `names` name the parts in errors.
experiment_data merge(const std::vector<experiment_data>& parts,
                      const std::vector<std::string>& names);

}  // namespace sbs::sim
