#include "lint_runs.hpp"

#include <algorithm>
#include <numeric>
#include <set>

#include <fmt/format.h>

namespace sbs {
namespace {

bool cube_holds(const std::vector<std::string>& cube, const std::set<std::string>& true_states) {
  for (const auto& lit : cube) {
    const bool negated = lit.rfind("not ", 0) == 0;
    const std::string name = negated ? lit.substr(4) : lit;
    if (true_states.count(name) == negated) return false;
  }
  return true;
}

std::string cube_text(const std::vector<std::string>& cube) {
  std::string s;
  for (const auto& lit : cube) s += (s.empty() ? "" : " and ") + lit;
  return s.empty() ? std::string("every state") : s;
}

std::string pct(double x) { return fmt::format("{:.1f}%", 100 * x); }

}  // namespace

std::vector<gap_time> rank_by_runs(lint_result& r, const compiled_rules& rules,
                                   const run_coverage& runs) {
  const auto& m = rules.model;
  std::vector<gap_time> times;
  for (auto& rep : r.coverage) {
    gap_time g;
    g.set = rep.set;
    g.set_cycles = runs.set_cycles(rep.set);
    g.cube_cycles.assign(rep.cubes.size(), 0);
    auto it = runs.sets.find(rep.set);
    if (it != runs.sets.end())
      for (const auto& [names, cell] : it->second) {
        if (!cell.winner.empty()) continue;  // a behavior applied: covered
        g.cycles += cell.cycles;
        std::set<std::string> t(names.begin(), names.end());
        std::size_t k = 0;
        while (k < rep.cubes.size() && !cube_holds(rep.cubes[k], t)) ++k;
        if (k < rep.cubes.size()) g.cube_cycles[k] += cell.cycles;
        else g.other_cycles += cell.cycles;
      }
    // Cubes by time spent; cubes the runs never met keep lint's order (most states first).
    std::vector<std::size_t> order(rep.cubes.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return g.cube_cycles[a] > g.cube_cycles[b]; });
    auto cubes = rep.cubes;
    auto states = rep.cube_states;
    auto cc = g.cube_cycles;
    for (std::size_t i = 0; i < order.size(); ++i) {
      rep.cubes[i] = cubes[order[i]];
      if (order[i] < states.size() && i < rep.cube_states.size()) rep.cube_states[i] = states[order[i]];
      g.cube_cycles[i] = cc[order[i]];
    }
    times.push_back(std::move(g));
  }
  // Reports (and gaps) by time spent.
  std::vector<std::size_t> order(times.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return times[a].cycles > times[b].cycles; });
  {
    auto reps = r.coverage;
    auto ts = times;
    for (std::size_t i = 0; i < order.size(); ++i) {
      r.coverage[i] = reps[order[i]];
      times[i] = ts[order[i]];
    }
  }

  // The coverage-gap findings: cycles in the message, the costliest cubes as notes, and the
  // findings in the slots they held, reordered by time.
  std::vector<std::size_t> slots;
  for (std::size_t i = 0; i < r.diagnostics.size(); ++i) {
    auto& d = r.diagnostics[i];
    if (d.code != "coverage-gap") continue;
    slots.push_back(i);
    auto t = std::find_if(times.begin(), times.end(), [&](auto& g) { return g.set == d.subject; });
    if (t == times.end()) continue;
    auto rep = std::find_if(r.coverage.begin(), r.coverage.end(), [&](auto& c) { return c.set == d.subject; });
    d.message += t->set_cycles == 0
                     ? fmt::format("; the runs were never in {}", t->set)
                     : fmt::format("; the runs spent {} robot-cycles there, {} of the {} in {}",
                                   t->cycles, pct(t->share()), t->set_cycles, t->set);
    for (std::size_t k = 0; k < t->cube_cycles.size() && k < 3; ++k) {
      if (t->cube_cycles[k] == 0) break;
      d.notes.push_back({d.pos, fmt::format("{} robot-cycles ({} of {}'s) in: {}", t->cube_cycles[k],
                                            pct(t->set_cycles ? double(t->cube_cycles[k]) / t->set_cycles : 0),
                                            t->set, cube_text(rep->cubes[k]))});
    }
  }
  {
    std::vector<diagnostic> gaps;
    for (auto i : slots) gaps.push_back(r.diagnostics[i]);
    auto cycles_of = [&](const diagnostic& d) {
      for (auto& g : times)
        if (g.set == d.subject) return g.cycles;
      return 0L;
    };
    std::stable_sort(gaps.begin(), gaps.end(),
                     [&](auto& a, auto& b) { return cycles_of(a) > cycles_of(b); });
    for (std::size_t k = 0; k < slots.size(); ++k) r.diagnostics[slots[k]] = std::move(gaps[k]);
  }

  // never-fired: members of visited sets that won no cycle in any of them.
  for (std::size_t b = 0; b < m.behaviors.size(); ++b) {
    const auto& beh = m.behaviors[b];
    std::string visited;
    long won = 0;
    for (const auto& set : m.sets) {
      if (std::find(set.members.begin(), set.members.end(), static_cast<int>(b)) == set.members.end())
        continue;
      const long n = runs.set_cycles(set.name);
      if (n == 0) continue;
      won += runs.behavior_cycles(set.name, beh.id);
      visited += fmt::format("{}{} {} robot-cycles", visited.empty() ? "" : ", ", set.name, n);
    }
    if (visited.empty() || won > 0) continue;
    r.diagnostics.push_back(lint_diag(m, beh.pos, severity::note, "never-fired",
                                      fmt::format("{} never won a cycle in the runs (its sets: {})", beh.id, visited),
                                      beh.id));
  }
  return times;
}

void add_runs_json(nlohmann::json& coverage, const std::string& file, const std::vector<gap_time>& times) {
  for (auto& entry : coverage) {
    if (!entry.is_object() || entry.value("file", std::string()) != file) continue;
    for (const auto& g : times) {
      if (entry.value("set", std::string()) != g.set) continue;
      entry["cycles"] = g.cycles;
      entry["set_cycles"] = g.set_cycles;
      entry["share"] = g.share();
      entry["cube_cycles"] = g.cube_cycles;
      if (g.other_cycles) entry["other_cycles"] = g.other_cycles;
    }
  }
}

}  // namespace sbs
