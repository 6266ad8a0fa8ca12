#include "part_records.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "lab/experiment_report.hpp"

namespace sbs::sim {
namespace {

// A header that says "the scenario's" limit (0) is bounded by the largest a scenario may set;
// a second of slack for the run's last step.
constexpr double max_limit_s = max_time_limit_s;
constexpr double last_step_slack_s = 1.0;

bool finite_in(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

}  // namespace

std::string trial_record_problem(const trial_result& t, double time_limit_s, bool lines_counted) {
  const double limit = (time_limit_s > 0 ? time_limit_s : max_limit_s) + last_step_slack_s;
  if (!finite_in(t.end_s, 0, limit)) return fmt::format("end_s {} is not a time between 0 and the limit", t.end_s);
  if (t.success && !finite_in(t.success_s, 0, t.end_s))
    return fmt::format("success_s {} is not a time between 0 and end_s ({})", t.success_s, t.end_s);
  if (!t.success && t.success_s != -1) return fmt::format("success_s {} without success (want -1)", t.success_s);
  if (!finite_in(t.robot_s, 0, max_limit_s)) return fmt::format("robot_s {} is not a time", t.robot_s);
  if (!finite_in(t.true_s, 0, t.robot_s)) return fmt::format("true_s {} is not between 0 and robot_s ({})", t.true_s, t.robot_s);
  if (!lines_counted) return "";
  if (t.line_events < 0) return fmt::format("line_events {} is negative", t.line_events);
  if (t.line_side_push < 0 || t.line_side_push > t.line_events)
    return fmt::format("line_side_push {} is not between 0 and line_events ({})", t.line_side_push, t.line_events);
  // Lines at several boxes may hold at once; each holds within the run.
  if (!finite_in(t.line_s, 0, static_cast<double>(t.line_events) * t.end_s))
    return fmt::format("line_s {} is not between 0 and line_events x end_s ({} x {})", t.line_s, t.line_events, t.end_s);
  return "";
}

void check_part_records(const experiment_data& d, const std::string& name) {
  const auto& c = d.config;
  const std::set<int> held(d.shards.begin(), d.shards.end());
  const std::size_t count = static_cast<std::size_t>(std::max(1, c.shard_count));
  auto mine = [&](std::size_t global) { return held.empty() || held.count(static_cast<int>(global % count)) > 0; };
  // Every task of the batch by its key, with its place in the whole list (the shard key).
  std::map<std::string, std::size_t> tasks;
  for (const auto& t : batch_tasks(c)) tasks[t.is_transition ? t.situation : fmt::format("{} trial {}", t.situation, t.index)] = t.global;
  std::set<std::string> seen;
  auto place = [&](const std::string& key) {
    auto it = tasks.find(key);
    if (it == tasks.end())
      throw experiment_error(fmt::format("{}: {}: not a run of this batch (situations {}, {} trials each)", name, key,
                                         fmt::format("{}", fmt::join(c.situations, ", ")), c.trials));
    if (!mine(it->second))
      throw experiment_error(fmt::format("{}: {}: belongs to shard {} of {}, which this part does not hold", name, key,
                                         it->second % count, count));
    if (!seen.insert(key).second) throw experiment_error(fmt::format("{}: {}: given twice", name, key));
  };
  for (const auto& t : d.trials) {
    const std::string key = fmt::format("{} trial {}", t.situation, t.index);
    place(key);
    if (const auto why = trial_record_problem(t, c.time_limit_s, d.lines_counted); !why.empty())
      throw experiment_error(fmt::format("{}: {}: {}", name, key, why));
  }
  // A change run keeps its own scenario's time limit whatever --time says.
  const double limit = max_limit_s + last_step_slack_s;
  for (const auto& t : d.transitions) {
    const std::string key = t.from + "-to-" + t.to;
    place(key);
    if (t.recognized && !finite_in(t.seconds, 0, limit))
      throw experiment_error(fmt::format("{}: change {}: seconds {} is not a time", name, key, t.seconds));
  }
  for (const auto& [key, global] : tasks)
    if (mine(global) && !seen.count(key))
      throw experiment_error(fmt::format("{}: {}: missing (the part holds its shard; was it cut short or edited?)", name, key));
}

}  // namespace sbs::sim
