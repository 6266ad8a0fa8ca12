#include "run_summary.hpp"

#include <algorithm>
#include <map>
#include <vector>

#include <fmt/core.h>

namespace sbs::cli {
namespace {

std::string per_robot(const sim::robot_summary& r) {
  std::string out, path, shares;
  for (auto& c : r.changes) path += (path.empty() ? "" : " -> ") + fmt::format("{} at {:.1f} s", c.to, c.time_s);
  out += fmt::format("  {}: {}\n", r.name, path.empty() ? "(never ran)" : path);
  for (auto& [s, t] : r.situation_s) shares += fmt::format(" {} {:.0f}%", s, 100 * r.share(s));
  out += fmt::format("    time in situations:{}\n", shares);
  if (r.near_cycles > 0)
    out += fmt::format("    near another robot {} cycles, wheels still in {} of them; {} pause cycles\n", r.near_cycles,
                       r.near_still_cycles, r.pause_cycles);
  return out;
}

// The situations in the rules' order, then any others the robots were in (rules reloaded).
std::vector<std::string> situation_order(const sim::run_result& res) {
  std::vector<std::string> names = res.situation_names;
  for (auto& r : res.robots)
    for (auto& [s, t] : r.situation_s)
      if (std::find(names.begin(), names.end(), s) == names.end()) names.push_back(s);
  return names;
}

// Totals over every robot: a few lines whatever the number of robots.
std::string totals(const sim::run_result& res) {
  double active_s = 0;
  long near = 0, near_still = 0, pauses = 0, changes = 0;
  std::size_t never_ran = 0, removed = 0;
  std::map<std::string, double> in_s;
  std::map<std::string, std::size_t> at_end;
  for (auto& r : res.robots) {
    active_s += r.active_s;
    near += r.near_cycles, near_still += r.near_still_cycles, pauses += r.pause_cycles;
    for (auto& [s, t] : r.situation_s) in_s[s] += t;
    if (!r.on_table_at_end) ++removed;
    if (r.changes.empty()) {
      ++never_ran;
      continue;
    }
    changes += static_cast<long>(r.changes.size()) - 1;  // the first is the start, not a change
    if (r.on_table_at_end) ++at_end[r.changes.back().to];
  }
  const auto names = situation_order(res);
  std::string out = fmt::format("  {} robots", res.robots.size());
  if (never_ran) out += fmt::format(", {} never ran", never_ran);
  if (removed) out += fmt::format(", {} taken off the table", removed);
  out += "\n    robot-time in situations:";
  for (auto& s : names)
    if (in_s.count(s)) out += fmt::format(" {} {:.1f}%", s, active_s > 0 ? 100 * in_s[s] / active_s : 0.0);
  out += "\n    robots in each situation at the end:";
  for (auto& s : names)
    if (at_end.count(s)) out += fmt::format(" {} {}", s, at_end[s]);
  out += fmt::format("\n    situation changes: {} in all\n", changes);
  out += fmt::format("    near another robot {} robot-cycles, wheels still in {} of them; {} pause cycles\n", near,
                     near_still, pauses);
  out += "  (one block per robot: --verbose)\n";
  return out;
}

}  // namespace

std::string run_summary(const std::string& name, std::uint64_t seed, const sim::run_result& res, bool verbose) {
  std::string out = fmt::format("scenario {} seed {}: {} of {} boxes at the goal after {:.1f} s{}\n", name, seed,
                                res.boxes_at_goal, res.boxes_present, res.end_s,
                                res.success ? " (task done)" : res.interrupted ? " (interrupted)" : " (time up)");
  if (verbose || res.robots.size() <= per_robot_summary_max) {
    for (auto& r : res.robots) out += per_robot(r);
    return out;
  }
  return out + totals(res);
}

}  // namespace sbs::cli
