#include "run_coverage.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "lang/trace_csv.hpp"

namespace sbs {

void run_coverage::add(const run_coverage& o) {
  for (const auto& [set, states] : o.sets) {
    auto& mine = sets[set];
    for (const auto& [key, cell] : states) {
      auto& c = mine[key];
      c.cycles += cell.cycles;
      if (c.winner.empty()) c.winner = cell.winner;
    }
  }
  for (const auto& [set, ids] : o.members)
    if (!members.count(set)) members[set] = ids;
}

long run_coverage::set_cycles(const std::string& set) const {
  auto it = sets.find(set);
  long n = 0;
  if (it != sets.end())
    for (const auto& [key, cell] : it->second) n += cell.cycles;
  return n;
}

long run_coverage::behavior_cycles(const std::string& set, const std::string& id) const {
  auto it = sets.find(set);
  long n = 0;
  if (it != sets.end())
    for (const auto& [key, cell] : it->second)
      if (cell.winner == id) n += cell.cycles;
  return n;
}

void coverage_counter::count(int situation, state_vector s) {
  if (situation < 0) return;
  const std::pair<int, state_vector> key{situation, s};
  if (!last_ || key != last_key_) {
    last_ = &cells_[key];
    last_key_ = key;
  }
  ++*last_;
}

run_coverage coverage_counter::named(const compiled_rules& rules) const {
  run_coverage out;
  const auto& m = rules.model;
  for (const auto& [key, n] : cells_) {
    const auto& sit = m.situations.at(static_cast<std::size_t>(key.first));
    if (sit.set < 0) continue;
    const auto& set = m.sets[static_cast<std::size_t>(sit.set)];
    std::vector<std::string> names;
    for (std::size_t i = 0; i < m.states.size() && i < 64; ++i)
      if ((key.second >> i) & 1u) names.push_back(m.states[i].name);
    auto& cell = out.sets[set.name][names];
    cell.cycles += n;
    const int w = rules.tables[static_cast<std::size_t>(sit.set)].decide(key.second);
    cell.winner = w >= 0 ? m.behaviors[static_cast<std::size_t>(w)].id : std::string();
  }
  for (const auto& [set, states] : out.sets) {
    auto& ids = out.members[set];
    const int si = m.find_set(set);
    for (int b : m.sets[static_cast<std::size_t>(si)].members)
      ids.push_back(m.behaviors[static_cast<std::size_t>(b)].id);
  }
  return out;
}

nlohmann::json coverage_to_json(const run_coverage& c) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& [set, states] : c.sets) {
    std::vector<std::pair<const std::vector<std::string>*, const coverage_cell*>> v;
    for (const auto& [key, cell] : states) v.emplace_back(&key, &cell);
    std::stable_sort(v.begin(), v.end(),
                     [](auto& a, auto& b) { return a.second->cycles > b.second->cycles; });
    nlohmann::json js = nlohmann::json::array();
    for (auto& [key, cell] : v)
      js.push_back({{"true", *key},
                    {"cycles", cell->cycles},
                    {"winner", cell->winner.empty() ? nlohmann::json(nullptr) : nlohmann::json(cell->winner)}});
    nlohmann::json behaviors = nlohmann::json::array();
    auto m = c.members.find(set);
    if (m != c.members.end())
      for (const auto& id : m->second) behaviors.push_back({{"id", id}, {"cycles", c.behavior_cycles(set, id)}});
    out.push_back({{"set", set}, {"cycles", c.set_cycles(set)}, {"states", js}, {"behaviors", behaviors}});
  }
  return out;
}

run_coverage coverage_from_json(const nlohmann::json& j, const std::string& file) {
  run_coverage out;
  auto bad = [&](const std::string& what) {
    return coverage_error(fmt::format("{}: 'coverage': {}", file, what));
  };
  if (!j.is_array()) throw bad("not an array");
  try {
    for (const auto& s : j) {
      if (!s.is_object() || !s.contains("set") || !s.contains("states"))
        throw bad("an entry without 'set' or 'states'");
      const auto set = s.at("set").get<std::string>();
      auto& states = out.sets[set];
      for (const auto& st : s.at("states")) {
        auto names = st.at("true").get<std::vector<std::string>>();
        auto& cell = states[names];
        cell.cycles += st.at("cycles").get<long>();
        if (!st.at("winner").is_null()) cell.winner = st.at("winner").get<std::string>();
      }
      auto& ids = out.members[set];
      if (s.contains("behaviors"))
        for (const auto& b : s.at("behaviors")) ids.push_back(b.at("id").get<std::string>());
    }
  } catch (const nlohmann::json::exception& e) {
    throw bad(fmt::format("wrong shape ({})", e.what()));
  }
  return out;
}

run_coverage coverage_from_trace(std::string_view csv, const compiled_rules& rules,
                                 const std::string& file) {
  const auto& m = rules.model;
  coverage_counter counter;
  long rows = 0;
  trace_csv trace(csv, m, file, {"situation"});
  const std::size_t col_situation = trace.column("situation");
  while (trace.next()) {
    const int sit = m.find_situation(trace.cell(col_situation));
    if (sit < 0) continue;
    counter.count(sit, trace.states());
    ++rows;
  }
  if (rows == 0) throw coverage_error(fmt::format("{}: an empty run: no robot-cycle to count", file));
  return counter.named(rules);
}

}  // namespace sbs
