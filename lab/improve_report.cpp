// The reports of `sbs improve` (lab/improve.hpp): text for stdout, JSON for --json.
#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "lab/improve.hpp"

namespace sbs::sim {
namespace {

std::string situations_text(const improve_config& c) {
  std::string s;
  for (const auto& x : c.situations) s += (s.empty() ? "" : ", ") + x;
  return s;
}

std::string frac(int k, int n) { return n ? fmt::format("{}/{} ({:.0f}%)", k, n, 100.0 * k / n) : "-"; }

const char* kind_name(rule_edit::kind k) {
  switch (k) {
    case rule_edit::kind::number: return "number";
    case rule_edit::kind::action: return "action";
    case rule_edit::kind::add_behavior: return "add-behavior";
  }
  return "";
}

}  // namespace

std::string format_improve(const improve_result& r) {
  const auto& c = r.config;
  std::string o = fmt::format(
      "sbs improve {}: {}; budget {} runs, seed {}; edits: {}\n", c.rules_file, situations_text(c), c.budget, c.seed,
      c.keep_conditions ? "numbers only (--keep-conditions)"
      : c.own_set     ? "behaviors of the situations' own sets only (--own-set)"
                      : "numbers, actions, behaviors for gaps");
  o += fmt::format("search: {} round{}, {} runs (blocks of {} trials per situation, up to {} candidates a round, "
                   "up to {} blocks a round)\n",
                   r.rounds.size(), r.rounds.size() == 1 ? "" : "s", r.runs, r.plan.block, r.plan.candidates,
                   c.max_blocks);
  if (!r.rounds.empty()) {
    o += fmt::format("\n{:>5} {:>10} {:>6} {:>6} {:>5} {:<16} {:<16} {}\n", "round", "candidates", "blocks",
                     "runs", "left", "best", "incumbent", "result");
    for (const auto& rd : r.rounds)
      o += fmt::format("{:>5} {:>10} {:>6} {:>6} {:>5} {:<16} {:<16} {}\n", rd.index, rd.candidates, rd.blocks,
                       rd.runs, rd.left, frac(rd.best_successes, rd.trials),
                       frac(rd.incumbent_successes, rd.incumbent_trials), rd.improved ? "improved" : "no winner");
  }
  o += fmt::format("\nedits of the best file found ({}{}):\n", r.edits.size(),
                   r.edits_found > static_cast<int>(r.edits.size())
                       ? fmt::format("; the search made {} in turn, later ones replacing earlier ones", r.edits_found)
                       : "");
  if (r.edit_text.empty()) o += "  (none: no mutant won a round)\n";
  for (std::size_t i = 0; i < r.edit_text.size(); ++i) o += fmt::format("  {}. {}\n", i + 1, r.edit_text[i]);
  o += fmt::format("\nheld-out comparison: A = {}, B = the best file found; {} trials per situation on seeds the "
                   "search never used (base {}; {} of them among the search's {} runs), {} runs\n",
                   c.rules_file, c.held_out_trials, r.held_out_seed, r.held_out_seed_collisions, r.runs,
                   r.held_out_runs);
  o += format_comparison(r.held_out);
  o += r.kept ? "\nresult: the edits are kept: B is better on the held-out seeds\n"
              : r.edits.empty() ? "\nresult: nothing to keep: FILE stays as it is\n"
                                : "\nresult: the edits are not kept: B is not better on the held-out seeds "
                                  "(NEW.sbs is FILE unedited; the JSON report has the best file found)\n";
  return o;
}

std::string improve_json(const improve_result& r) {
  using nlohmann::json;
  const auto& c = r.config;
  json rounds = json::array();
  for (const auto& rd : r.rounds) {
    json tried = json::array();
    for (const auto& e : rd.tried) tried.push_back(kind_name(e.k));
    rounds.push_back({{"round", rd.index},
                      {"candidates", rd.candidates},
                      {"blocks", rd.blocks},
                      {"runs", rd.runs},
                      {"left", rd.left},
                      {"trials", rd.trials},
                      {"best_successes", rd.best_successes},
                      {"incumbent_successes", rd.incumbent_successes},
                      {"incumbent_trials", rd.incumbent_trials},
                      {"improved", rd.improved},
                      {"tried", tried}});
  }
  json edits = json::array();
  for (std::size_t i = 0; i < r.edits.size(); ++i) {
    const auto& e = r.edits[i];
    json j = {{"kind", kind_name(e.k)}, {"target", e.target}, {"text", r.edit_text[i]}};
    if (e.k == rule_edit::kind::number) j["value"] = e.value;
    else j["action"] = e.action;
    if (e.k == rule_edit::kind::add_behavior) {
      j["id"] = e.id;
      j["condition"] = e.condition;
    }
    edits.push_back(std::move(j));
  }
  json j = {{"rules", c.rules_file},
            {"situations", c.situations},
            {"budget", c.budget},
            {"edits_found", r.edits_found},
            {"seed", c.seed},
            {"keep_conditions", c.keep_conditions},
            {"own_set", c.own_set},
            {"plan", {{"block", r.plan.block}, {"candidates", r.plan.candidates}, {"max_blocks", c.max_blocks},
                      {"alpha", c.alpha}}},
            {"runs", r.runs},
            {"rounds", rounds},
            {"edits", edits},
            {"search_seed", std::to_string(r.search_seed)},
            {"held_out_seed", std::to_string(r.held_out_seed)},
            {"held_out_trials", c.held_out_trials},
            {"held_out_runs", r.held_out_runs},
            {"held_out_seeds_used_by_search", r.held_out_seed_collisions},
            {"held_out", json::parse(comparison_json(r.held_out))},
            {"kept", r.kept},
            {"best_text", r.best_text}};
  j["rules_hash"] = rules_hash(c.text);  // FILE's provenance (experiment JSON's key)
  if (!r.held_out.physics.empty()) j["physics"] = json::parse(r.held_out.physics);  // the physics in effect
  return j.dump(2) + "\n";
}

}  // namespace sbs::sim
