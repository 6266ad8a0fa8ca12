#pragma once
// `sbs compare A B` (docs/evidence.md): two rule files' batches on the same worlds, paired trial by
// trial. Per situation: successes of each, the difference B - A with Newcombe's interval for
// paired proportions, the exact McNemar p-value, median times to success, a verdict; the 12
// changes as counts. Text and JSON.
#include <optional>
#include <string>
#include <vector>

#include "lab/experiment.hpp"
#include "lab/paired_stats.hpp"

namespace sbs::sim {

/// One situation of a comparison.
struct compared_situation {
  std::string name;
  paired_counts counts;
  double difference = 0;            ///< success rate B - A
  double low = 0, high = 0;         ///< Newcombe's 95% interval of the difference
  double p_value = 1;               ///< exact McNemar, two-sided
  std::string verdict;
  std::optional<double> a_median_s, b_median_s;  ///< median time to success, simulated s
};

/// One change: recognized by every robot with A, with B.
struct compared_change {
  std::string from, to;
  bool a = false, b = false;
  double a_s = -1, b_s = -1;  ///< slowest robot's delay, s; -1 not recognized
};

/// A whole comparison.
struct comparison {
  std::string a_file, b_file;
  std::string a_rules_hash, b_rules_hash;  ///< the sides' rules_hash ("" when not recorded)
  std::uint64_t seed = 0;
  int trials = 0;
  std::vector<int> shards;  ///< as experiment_data::shards: empty when complete
  int shard_count = 1;
  std::vector<compared_situation> situations;
  std::vector<compared_change> changes;
  paired_counts change_counts;  ///< the changes as a paired table (recognized = success)
  std::string physics;          ///< the physics in effect, a JSON object (experiment_data::physics)
  std::string time_limit;       ///< the header's "time limit 1800 s (the scenario's)" (time_limit_text)
  std::optional<double> time_limit_s;  ///< the limit every static trial ran with, s, when one
  std::string time_limit_source;       ///< "--time", "scenario", or "" when not recorded
  std::map<std::string, std::string> notes;  ///< per situation, why it cannot succeed (experiment_data::notes)
};

/// Pairs A's and B's trials by (situation, index). Throws experiment_error when the batches
/// differ (seed, trials, situations, shards) or when a trial's world differs between them
/// (seed or start fingerprint: the world must not depend on the rules).
comparison compare_batches(const experiment_data& a, const experiment_data& b);

/// The text report (stdout of `sbs compare`).
std::string format_comparison(const comparison& c);
/// The JSON document (docs/evidence.md's shape), pretty-printed.
std::string comparison_json(const comparison& c);

}  // namespace sbs::sim
