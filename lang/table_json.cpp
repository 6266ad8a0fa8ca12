#include "table_json.hpp"

#include "disassembly.hpp"

namespace sbs {
namespace {
std::string action_name(const model& m, int a) { return a >= 0 ? m.actions[static_cast<size_t>(a)].name : "?"; }
}  // namespace

nlohmann::json set_table_json(const compiled_rules& r, int set) {
  auto& m = r.model;
  auto& bs = m.sets[static_cast<size_t>(set)];
  auto& t = r.tables[static_cast<size_t>(set)];
  auto names = state_names(m);
  nlohmann::json j;
  j["name"] = bs.name;
  j["description"] = bs.description;
  j["extends"] = bs.extends >= 0 ? nlohmann::json(m.sets[static_cast<size_t>(bs.extends)].name) : nlohmann::json();
  j["form"] = t.form();
  j["size"] = t.size();
  j["members"] = nlohmann::json::array();
  for (int b : bs.members) {
    auto& bd = m.behaviors[static_cast<size_t>(b)];
    j["members"].push_back({{"id", bd.id},
                            {"propositions", bd.propositions.size()},
                            {"condition", expr_text(bd.condition, names)},
                            {"action", action_name(m, bd.action)}});
  }
  bool truncated = false;
  j["rows"] = nlohmann::json::array();
  for (auto& rg : winning_regions(m, set, truncated))
    for (size_t k = 0; k < rg.cubes.size(); ++k) {
      int a = rg.behavior < 0 ? m.default_action : m.behaviors[static_cast<size_t>(rg.behavior)].action;
      j["rows"].push_back(
          {{"conditions", cube_literals(rg.cubes[k], names)},
           {"behavior", rg.behavior < 0 ? nlohmann::json() : nlohmann::json(m.behaviors[static_cast<size_t>(rg.behavior)].id)},
           {"action", action_name(m, a)},
           {"states", rg.feasible[k]}});
    }
  if (truncated) j["truncated"] = true;
  return j;
}

}  // namespace sbs
