#include "lint_flapping.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include <fmt/format.h>

#include "lint.hpp"
#include "run_coverage.hpp"
#include "trace_csv.hpp"

namespace sbs {
namespace {

bool parse_double(const std::string& s, double& v) {
  const char* end = s.data() + s.size();
  auto [p, ec] = std::from_chars(s.data(), end, v);
  return ec == std::errc() && p == end && std::isfinite(v);
}

// "B-12", "default" or "pause" of behavior index b (trace_cycle::behavior).
std::string behavior_label(const model& m, int b) {
  if (b == -2) return "pause";
  if (b < 0 || static_cast<std::size_t>(b) >= m.behaviors.size()) return "default";
  return m.behaviors[static_cast<std::size_t>(b)].id;
}

// The states true in at least half of `n` moments, by how often (most first): "forward-object
// (30 of 36), left-light (20 of 36)"; "" when none is.
std::string common_states(const model& m, const std::vector<long>& true_count, long n) {
  std::vector<std::pair<long, std::size_t>> held;
  for (std::size_t i = 0; i < true_count.size(); ++i)
    if (n > 0 && 2 * true_count[i] >= n) held.push_back({true_count[i], i});
  std::stable_sort(held.begin(), held.end(), [](auto& a, auto& b) { return a.first > b.first; });
  std::string o;
  for (auto [c, i] : held) o += fmt::format("{}{} ({} of {})", o.empty() ? "" : ", ", m.states[i].name, c, n);
  return o;
}

void count_states(std::vector<long>& true_count, state_vector s) {
  for (std::size_t i = 0; i < true_count.size() && i < 64; ++i)
    if ((s >> i) & 1u) ++true_count[i];
}

// "r1" in one trace, "r1 (t.csv)" (the file's name, not its folder) when several are read.
std::string robot_label(const std::vector<run_trace>& traces, std::size_t t, std::size_t r) {
  return traces.size() == 1 ? traces[t].robots[r]
                            : fmt::format("{} ({})", traces[t].robots[r], std::filesystem::path(traces[t].file).filename().string());
}

// The distance from robot r's centre at cycle q to the nearest other robot's then, mm;
// infinity when no other robot has a pose at that time.
double nearest_robot_mm(const run_trace& tr, std::size_t r, const trace_cycle& at) {
  double best = INFINITY;
  if (!at.has_pose) return best;
  for (std::size_t o = 0; o < tr.cycles.size(); ++o) {
    if (o == r) continue;
    const auto& c = tr.cycles[o];
    auto it = std::lower_bound(c.begin(), c.end(), at.time_s - 1e-6,
                               [](const trace_cycle& x, double t) { return x.time_s < t; });
    if (it == c.end() || std::abs(it->time_s - at.time_s) > 1e-6 || !it->has_pose) continue;
    best = std::min(best, std::hypot(it->x_mm - at.x_mm, it->y_mm - at.y_mm));
  }
  return best;
}

// The changes into one situation: which input flipped which way, robots near, states held.
struct change_stats {
  long changes = 0, M_rose = 0, M_fell = 0, T_rose = 0, T_fell = 0, near = 0, posed = 0;
  long boxed = 0, heavy = 0, light = 0;  // changes whose box is known; of them at the heavy / a light box
  std::vector<long> true_count;  // per state
};

struct robot_count {
  std::string robot;
  long count = 0;
};

// What one pair of situations (or behaviors) did over the reported robots.
struct pair_report {
  std::vector<robot_count> robots;
  long total = 0;                 // returns (flapping) or alternating cycles (oscillation)
  std::vector<double> stays_s;    // flapping: each short stay
  long changes = 0;               // flapping: the returns' changes; oscillation: the episodes
  std::map<int, change_stats> into;  // flapping: per situation changed into
  std::vector<long> true_count;   // oscillation: per state, over the alternating cycles
  long moments = 0;               // what true_count counts over
  std::map<std::string, long> situations;  // oscillation: cycles per situation
  long longest = 0;
  bool history = false;           // flapping: some of it read from results' histories
  std::string longest_where;      // oscillation: "r2 at 869.2 s"
};

}  // namespace

run_trace read_run_trace(std::string_view csv, const compiled_rules& rules, const std::string& file) {
  const auto& m = rules.model;
  run_trace out;
  out.file = file;
  std::map<std::string, std::size_t> robot_index;
  trace_csv trace(csv, m, file, {"time", "robot", "situation", "behavior", "M", "T"});
  const std::size_t x = trace.column("x"), y = trace.column("y");
  while (trace.next()) {
    auto cell = [&](const char* name) -> const std::string& { return trace.cell(std::string_view(name)); };
    trace_cycle c;
    if (!parse_double(cell("time"), c.time_s)) trace.fail(fmt::format("time '{}' is not a number", cell("time")));
    if (x != std::string::npos && y != std::string::npos && !trace.cell(x).empty()) {
      if (!parse_double(trace.cell(x), c.x_mm) || !parse_double(trace.cell(y), c.y_mm))
        trace.fail(fmt::format("x, y '{}', '{}' are not numbers", trace.cell(x), trace.cell(y)));
      c.has_pose = true;
    }
    const std::string& sit = cell("situation");
    c.situation = m.find_situation(sit);
    if (c.situation < 0 && sit != "?") trace.fail(fmt::format("situation '{}' is not one of {}'s", sit, m.file));
    const std::string& beh = cell("behavior");
    if (beh == "pause") c.behavior = -2;
    else if (beh == "default") c.behavior = -1;
    else if ((c.behavior = m.find_behavior(beh)) < 0)
      trace.fail(fmt::format("behavior '{}' is not one of {}'s", beh, m.file));
    for (const char* in : {"M", "T"}) {
      const std::string& v = cell(in);
      if (v != "0" && v != "1") trace.fail(fmt::format("{} is '{}', not 0 or 1", in, v));
    }
    c.M = cell("M") == "1";
    c.T = cell("T") == "1";
    c.states = trace.states();
    auto [it, added] = robot_index.emplace(cell("robot"), out.robots.size());
    if (added) {
      out.robots.push_back(cell("robot"));
      out.cycles.emplace_back();
    }
    auto& seq = out.cycles[it->second];
    if (!seq.empty() && c.time_s < seq.back().time_s)
      trace.fail(fmt::format("time {} s is before robot {}'s previous row ({} s)", cell("time"), cell("robot"),
                             seq.back().time_s));
    seq.push_back(c);
  }
  if (out.robots.empty()) throw coverage_error(fmt::format("{}: an empty run: no robot-cycle to count", file));
  return out;
}

void set_inputs_from_situation(const model& m, trace_cycle& c) {
  int found = 0;
  for (int v = 0; v < 4 && c.situation >= 0; ++v)
    if (m.situation_of(v & 1, v & 2) == c.situation) {
      ++found;
      c.M = v & 1, c.T = v & 2;
    }
  c.inputs_known = found == 1;
}

diagnostics flapping_diagnostics(const compiled_rules& rules, const std::vector<run_trace>& traces,
                                 const flapping_options& opt) {
  const auto& m = rules.model;
  const double t_M = m.params.t_M_s;
  std::map<std::pair<int, int>, pair_report> flaps, oscillations;

  for (std::size_t t = 0; t < traces.size(); ++t) {
    const auto& tr = traces[t];
    for (std::size_t r = 0; r < tr.cycles.size(); ++r) {
      const auto& cs = tr.cycles[r];
      // Situations: the changes, then the returns A -> B -> A whose stay in B was short.
      std::vector<std::size_t> changes;
      for (std::size_t q = 1; q < cs.size(); ++q)
        if (cs[q].situation != cs[q - 1].situation) changes.push_back(q);
      std::map<std::pair<int, int>, std::vector<std::size_t>> returns;  // pair -> the return's first change
      for (std::size_t j = 0; j + 1 < changes.size(); ++j) {
        const auto &a = cs[changes[j]], &b = cs[changes[j + 1]];
        const int from = cs[changes[j] - 1].situation, via = a.situation;
        if (b.situation != from || b.time_s - a.time_s >= t_M) continue;
        returns[{std::min(from, via), std::max(from, via)}].push_back(j);
      }
      for (auto& [pair, js] : returns) {
        if (static_cast<long>(js.size()) <= opt.returns) continue;
        auto& rep = flaps[pair];
        rep.robots.push_back({robot_label(traces, t, r), static_cast<long>(js.size())});
        rep.total += static_cast<long>(js.size());
        rep.history = rep.history || tr.history;
        std::set<std::size_t> at;  // the changes of these returns, each once
        for (auto j : js) {
          rep.stays_s.push_back(cs[changes[j + 1]].time_s - cs[changes[j]].time_s);
          at.insert(changes[j]);
          at.insert(changes[j + 1]);
        }
        for (auto q : at) {
          const auto &now = cs[q], &before = cs[q - 1];
          ++rep.changes;
          auto& c = rep.into[now.situation];
          if (c.true_count.empty()) c.true_count.assign(m.states.size(), 0);
          ++c.changes;
          if (now.inputs_known && before.inputs_known) {
            c.M_rose += now.M && !before.M;
            c.M_fell += !now.M && before.M;
            c.T_rose += now.T && !before.T;
            c.T_fell += !now.T && before.T;
          }
          if (!std::isnan(now.near_mm)) {
            ++c.posed;
            c.near += now.near_mm >= 0 && now.near_mm <= opt.near_robot_mm;
          } else if (now.has_pose) {
            ++c.posed;
            c.near += nearest_robot_mm(tr, r, now) <= opt.near_robot_mm;
          }
          if (now.box >= 0) {
            ++c.boxed;
            c.heavy += now.box == 2;
            c.light += now.box == 1;
          }
          count_states(c.true_count, now.states);
        }
      }
      // Behaviors: stretches where each cycle's behavior is the one of two cycles before and
      // not the one before it (a history has no cycles).
      if (tr.history) continue;
      std::map<std::pair<int, int>, long> robot_cycles;
      for (std::size_t q = 2, start = 0; q <= cs.size(); ++q) {
        const bool alternating = q < cs.size() && cs[q].behavior == cs[q - 2].behavior && cs[q].behavior != cs[q - 1].behavior;
        if (alternating) {
          if (start == 0) start = q - 1;  // 1-based: the stretch starts at q - 2
          continue;
        }
        if (start == 0) continue;
        const std::size_t first = start - 1, length = q - first;
        start = 0;
        if (static_cast<long>(length) <= opt.cycles) continue;
        const int a = cs[first].behavior, b = cs[first + 1].behavior;
        auto& rep = oscillations[{std::min(a, b), std::max(a, b)}];
        if (rep.true_count.empty()) rep.true_count.assign(m.states.size(), 0);
        robot_cycles[{std::min(a, b), std::max(a, b)}] += static_cast<long>(length);
        rep.total += static_cast<long>(length);
        ++rep.changes;  // episodes
        if (static_cast<long>(length) > rep.longest) {
          rep.longest = static_cast<long>(length);
          rep.longest_where = fmt::format("{} at {:g} s", robot_label(traces, t, r), cs[first].time_s);
        }
        for (std::size_t q2 = first; q2 < q; ++q2) {
          count_states(rep.true_count, cs[q2].states);
          ++rep.moments;
          const int s = cs[q2].situation;
          ++rep.situations[s >= 0 ? m.situations[static_cast<std::size_t>(s)].name : "?"];
        }
      }
      for (auto& [pair, n] : robot_cycles) oscillations[pair].robots.push_back({robot_label(traces, t, r), n});
    }
  }

  // Every robot while they are few; else the most_listed that did it most (a batch of
  // hundreds of trials would otherwise print one line of thousands of robots).
  auto robots_text = [](std::vector<robot_count> rs, const char* unit) {
    constexpr std::size_t most_listed = 6;
    const std::size_t all = rs.size();
    if (all > most_listed) {
      std::stable_sort(rs.begin(), rs.end(), [](const robot_count& a, const robot_count& b) { return a.count > b.count; });
      rs.resize(most_listed);
    }
    std::string o;
    for (std::size_t i = 0; i < rs.size(); ++i)
      o += fmt::format("{}{} {}{}", i ? ", " : "", rs[i].robot, rs[i].count, i ? "" : unit);
    if (all > most_listed) o += fmt::format(" and {} more robots", all - most_listed);
    return o;
  };

  diagnostics out;
  std::vector<std::pair<long, diagnostic>> flap_ds, osc_ds;
  for (auto& [pair, rep] : flaps) {
    const auto& A = m.situations[static_cast<std::size_t>(pair.first)];
    const auto& B = m.situations[static_cast<std::size_t>(pair.second)];
    std::sort(rep.stays_s.begin(), rep.stays_s.end());
    // Per direction: the recognizer's input that flipped, robots near, the states that held.
    std::string where;
    for (const auto& [to, c] : rep.into) {
      std::string flips;
      for (auto [n, what] : {std::pair{c.T_rose, "T rose"}, {c.T_fell, "T fell"}, {c.M_rose, "M rose"}, {c.M_fell, "M fell"}})
        if (n > 0) flips += fmt::format("{}{} at {}", flips.empty() ? "" : ", ", what, n);
      where += fmt::format("; into {} ({} changes): {}", m.situations[static_cast<std::size_t>(to)].name, c.changes,
                           flips.empty() ? "no input known to flip" : flips);
      if (c.posed > 0) where += fmt::format(", another robot within {:g} mm at {}", opt.near_robot_mm, c.near);
      if (c.boxed > 0) where += fmt::format(", at the heavy box at {}, at a light box at {}", c.heavy, c.light);
      const std::string states = common_states(m, c.true_count, c.changes);
      if (!states.empty()) where += ", holding " + states;
    }
    const std::string message = fmt::format(
        "{0} and {1} flap: {2} robot{3} went {0} -> {1} -> {0} or {1} -> {0} -> {1} more than {4} times, each stay "
        "shorter than t_M ({5:g} s): {6} ({7} in all; stays {8:.1f} to {9:.1f} s, median {10:.1f} s){11}",
        A.name, B.name, rep.robots.size(), rep.robots.size() == 1 ? "" : "s", opt.returns, t_M,
        robots_text(rep.robots, " times"), rep.total, rep.stays_s.front(), rep.stays_s.back(),
        rep.stays_s[rep.stays_s.size() / 2], where);
    auto d = lint_diag(m, A.pos, severity::warning, "flapping", message, A.name);
    d.notes.push_back({B.pos, fmt::format("{} is declared here", B.name)});
    if (rep.history)
      d.notes.push_back({A.pos, "read from results' situation changes (sbs experiment --json): the inputs from the "
                                "situations' definitions; behaviors that alternate cycle by cycle need traces (sbs run --trace)"});
    flap_ds.push_back({rep.total, std::move(d)});
  }
  for (auto& [pair, rep] : oscillations) {
    const std::string a = behavior_label(m, pair.first), b = behavior_label(m, pair.second);
    const int placed = pair.first >= 0 ? pair.first : pair.second;
    const behavior_def* at = placed >= 0 ? &m.behaviors[static_cast<std::size_t>(placed)] : nullptr;
    std::string in;
    std::vector<std::pair<long, std::string>> sits;
    for (auto& [s, n] : rep.situations) sits.push_back({n, s});
    std::stable_sort(sits.begin(), sits.end(), [](auto& x, auto& y) { return x.first > y.first; });
    for (auto& [n, s] : sits) in += fmt::format("{}{} ({} cycles)", in.empty() ? "" : ", ", s, n);
    const std::string states = common_states(m, rep.true_count, rep.moments);
    const std::string message = fmt::format(
        "{} and {} alternate cycle by cycle ({}, {}, {}, {} ...) for more than {} cycles: {} time{} by {} ({} cycles in all), the "
        "longest {} cycles ({}); in {}{}",
        a, b, a, b, a, b, opt.cycles, rep.changes, rep.changes == 1 ? "" : "s", robots_text(rep.robots, " cycles"),
        rep.total, rep.longest, rep.longest_where, in, states.empty() ? "" : "; holding " + states);
    auto d = lint_diag(m, at ? at->pos : source_pos{1, 1}, severity::warning, "oscillation", message, at ? at->id : a);
    if (pair.first >= 0 && pair.second >= 0)
      d.notes.push_back({m.behaviors[static_cast<std::size_t>(pair.second)].pos, fmt::format("{} is declared here", b)});
    osc_ds.push_back({rep.total, std::move(d)});
  }
  for (auto* v : {&flap_ds, &osc_ds}) {
    std::stable_sort(v->begin(), v->end(), [](auto& x, auto& y) { return x.first > y.first; });
    for (auto& [n, d] : *v) out.push_back(std::move(d));
  }
  return out;
}

bool concerns_set(const model& m, const diagnostic& d, int set) {
  // The message begins "A and B flap:" or "A and B alternate": the pair's names.
  const auto end = d.message.find(d.code == "flapping" ? " flap:" : " alternate");
  const auto mid = d.message.find(" and ");
  if (end == std::string::npos || mid == std::string::npos || mid > end) return false;
  for (const auto& name : {d.message.substr(0, mid), d.message.substr(mid + 5, end - mid - 5)}) {
    if (d.code == "flapping") {
      const int s = m.find_situation(name);
      if (s >= 0 && m.situations[static_cast<std::size_t>(s)].set == set) return true;
    } else if (const int b = m.find_behavior(name); b >= 0) {
      const auto& members = m.sets[static_cast<std::size_t>(set)].members;
      if (std::find(members.begin(), members.end(), b) != members.end()) return true;
    }
  }
  return false;
}

}  // namespace sbs
