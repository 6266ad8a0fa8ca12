#include "behavior_runs.hpp"

#include <algorithm>

#include <fmt/core.h>

namespace sbs {

namespace {
state_vector vector_of(const model& m, const std::vector<std::string>& true_states) {
  state_vector s = 0;
  for (const auto& name : true_states) {
    int i = m.find_state(name);
    if (i < 0)
      throw coverage_error(fmt::format("the runs have a state `{}` that {} does not declare (runs of another version?)",
                                       name, m.file));
    s |= state_vector{1} << i;
  }
  return s;
}
}  // namespace

std::vector<std::pair<std::string, long>> behavior_in_runs::beaten_by_most() const {
  std::vector<std::pair<std::string, long>> by(beaten_by.begin(), beaten_by.end());
  std::stable_sort(by.begin(), by.end(), [](auto& x, auto& y) { return x.second > y.second; });
  return by;
}

set_in_runs behaviors_in_runs(const compiled_rules& rules, int set, const run_coverage& runs) {
  const model& m = rules.model;
  const auto& def = m.sets[static_cast<size_t>(set)];
  set_in_runs r;
  r.set = set;
  for (int b : def.members) {
    behavior_in_runs row;
    row.behavior = b;
    r.members.push_back(row);
  }
  for (const auto& [set_name, states] : runs.sets) {
    const bool active = set_name == def.name;
    for (const auto& [names, cell] : states) {
      const state_vector s = vector_of(m, names);
      r.all_cycles += cell.cycles;
      if (active) r.set_cycles += cell.cycles;
      bool any = false;
      for (auto& row : r.members) {
        const auto& bd = m.behaviors[static_cast<size_t>(row.behavior)];
        if (!bd.condition.eval(s)) continue;
        row.held_any_set += cell.cycles;
        if (!active) continue;
        any = true;
        row.held += cell.cycles;
        if (cell.winner == bd.id) row.won += cell.cycles;
        else row.beaten_by[cell.winner.empty() ? "default" : cell.winner] += cell.cycles;
      }
      if (active && !any) r.default_cycles += cell.cycles;
    }
  }
  return r;
}

nlohmann::json behaviors_in_runs_json(const compiled_rules& rules, const set_in_runs& r) {
  const model& m = rules.model;
  nlohmann::json j;
  j["set"] = m.sets[static_cast<size_t>(r.set)].name;
  j["set_cycles"] = r.set_cycles;
  j["all_cycles"] = r.all_cycles;
  j["default_cycles"] = r.default_cycles;
  j["behaviors"] = nlohmann::json::array();
  for (const auto& row : r.members) {
    const auto& bd = m.behaviors[static_cast<size_t>(row.behavior)];
    nlohmann::json beaten = nlohmann::json::array();
    for (const auto& [id, n] : row.beaten_by_most()) beaten.push_back({{"id", id}, {"cycles", n}});
    j["behaviors"].push_back({{"id", bd.id},
                              {"action", m.actions[static_cast<size_t>(bd.action)].name},
                              {"held", row.held},
                              {"won", row.won},
                              {"won_share", row.won_share()},
                              {"held_any_set", row.held_any_set},
                              {"beaten_by", beaten}});
  }
  return j;
}

}  // namespace sbs
