// `sbs explain FILE --set NAME --state LIST [--format text|json]`: one state vector through
// the paper's conflict rule: the applicable behaviors ranked, the winner, why each other one
// lost, and whether the state can occur at all.
#include <algorithm>
#include <sstream>

#include <fmt/core.h>
#include <fmt/ranges.h>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "diagnostics_output.hpp"
#include "runs_input.hpp"
#include "lang/disassembly.hpp"
#include "lang/behavior_runs.hpp"
#include "lang/lint_flapping.hpp"
#include "lang/explain.hpp"
#include "lang/suggest.hpp"

namespace {
using namespace sbs;

struct explain_options {
  std::string file, set, state, format = "text";
  std::vector<std::string> runs;  ///< --runs: experiment results or run traces
  bool state_given = false;       ///< --state was given ("" is a state: all false)
};

std::string percent(long n, long of) { return of > 0 ? fmt::format("{:.1f}%", 100.0 * double(n) / double(of)) : "-"; }

/// --runs: how each member of the set fared in the runs.
int run_in_runs(const explain_options& o, const compiled_rules& rules, const std::string& source, int set) {
  run_coverage runs;
  std::vector<run_trace> traces;
  if (!sbs::cli::load_runs("explain", o.runs, rules, source, runs, &traces)) return sbs::cli::exit_usage;
  // From traces: the set's situations that flap and its members that oscillate (lint's findings).
  diagnostics flaps;
  for (auto& d : flapping_diagnostics(rules, traces))
    if (concerns_set(rules.model, d, set)) flaps.push_back(std::move(d));
  set_in_runs r;
  try {
    r = behaviors_in_runs(rules, set, runs);
  } catch (const coverage_error& e) {
    fmt::print(stderr, "sbs explain: error: --runs: {}\n", e.what());
    return sbs::cli::exit_usage;
  }
  auto& m = rules.model;
  if (o.format == "json") {
    auto j = behaviors_in_runs_json(rules, r);
    j["flapping"] = nlohmann::json::array();
    for (const auto& d : flaps)
      j["flapping"].push_back({{"code", d.code}, {"subject", d.subject}, {"line", d.pos.line}, {"message", d.message}});
    fmt::print("{}\n", j.dump(2));
    return sbs::cli::exit_ok;
  }
  auto names = state_names(m);
  fmt::print("set {} in the runs: {} robot-cycles active, {} of all {}; the default ran in {} of them\n",
             m.sets[static_cast<size_t>(set)].name, r.set_cycles, percent(r.set_cycles, r.all_cycles),
             r.all_cycles, r.default_cycles);
  fmt::print("{:<8} {:>12} {:>12} {:>8} {:>14}  beaten by (robot-cycles)\n", "behavior", "IF held", "won",
             "won/held", "held, any set");
  for (const auto& row : r.members) {
    auto& bd = m.behaviors[static_cast<size_t>(row.behavior)];
    const auto by = row.beaten_by_most();
    std::string beaten;
    for (size_t k = 0; k < by.size() && k < 4; ++k)
      beaten += fmt::format("{}{} {}", k ? ", " : "", by[k].first, by[k].second);
    if (by.size() > 4) beaten += fmt::format(", {} more", by.size() - 4);
    fmt::print("{:<8} {:>12} {:>12} {:>8} {:>14}  {}\n", bd.id, row.held, row.won, percent(row.won, row.held),
               row.held_any_set, beaten.empty() ? "-" : beaten);
  }
  fmt::print("IF held: robot-cycles in which the set was active and the IF part true; won: those it was "
             "the winner of; held, any set: robot-cycles of every set in which the IF part was true\n");
  for (const auto& row : r.members)
    if (row.held_any_set == 0) {
      auto& bd = m.behaviors[static_cast<size_t>(row.behavior)];
      fmt::print("note: {}'s IF part ({}) never held in the runs\n", bd.id, expr_text(bd.condition, names));
    }
  for (const auto& d : flaps) fmt::print("{}: {} (line {})\n", d.code, d.message, d.pos.line);
  return sbs::cli::exit_ok;
}

std::string trim(std::string s) {
  auto b = s.find_first_not_of(" \t");
  auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

int run(const explain_options& o) {
  // Usage, before any work: exactly one of the two questions.
  if (o.runs.empty() && !o.state_given) {
    fmt::print(stderr, "sbs explain: error: give --state LIST (one decision: the true states, comma-separated) "
                       "or --runs RESULTS (how the set's behaviors fared in runs); neither was given\n");
    return sbs::cli::exit_usage;
  }
  if (!o.runs.empty() && o.state_given) {
    fmt::print(stderr, "sbs explain: error: --state and --runs ask different questions: give one of them, not both\n");
    return sbs::cli::exit_usage;
  }
  int code = sbs::cli::exit_failure;
  std::string source;
  auto rules = sbs::cli::compile_and_report(o.file, &code, &source);
  if (!rules) return code;
  auto& m = rules->model;
  auto names = state_names(m);
  int set = m.find_set(o.set);
  if (set < 0) {
    std::vector<std::string> known;
    for (auto& x : m.sets) known.push_back(x.name);
    fmt::print(stderr, "sbs explain: error: no behavior set `{}` in {}{}\n", o.set, o.file,
               did_you_mean(o.set, known));
    return sbs::cli::exit_usage;
  }
  if (!o.runs.empty()) return run_in_runs(o, *rules, source, set);
  state_vector s = 0;
  std::stringstream list(o.state);
  for (std::string item; std::getline(list, item, ',');) {
    item = trim(item);
    if (item.empty()) continue;
    int i = m.find_state(item);
    if (i < 0) {
      fmt::print(stderr, "sbs explain: error: no state `{}` in {}{}\n", item, o.file,
                 did_you_mean(item, names));
      return sbs::cli::exit_usage;
    }
    s |= state_vector{1} << i;
  }

  auto e = explain(*rules, set, s);
  int table_winner = rules->tables[static_cast<size_t>(set)].decide(s);
  if (table_winner != e.winner)  // cannot happen: the tests hold the table to the reference
    fmt::print(stderr, "sbs explain: internal error: the table says {}, the rules say {}\n",
               table_winner, e.winner);
  auto& B = m.behaviors;
  std::string action_name = e.action >= 0 ? m.actions[static_cast<size_t>(e.action)].name : "?";

  if (o.format == "json") {
    fmt::print("{}\n", explanation_json(*rules, e).dump(2));
    return sbs::cli::exit_ok;
  }

  fmt::print("set {}, state: {}\n", m.sets[static_cast<size_t>(set)].name,
             e.true_states.empty() ? std::string("(all states false)")
                                   : fmt::format("{} (all other states false)", fmt::join(e.true_states, ", ")));
  if (!e.feasible) {
    fmt::print("infeasible: no real sensor reading gives this state:\n");
    for (auto& r : e.infeasible_because) fmt::print("  - {}\n", r);
  }
  if (e.ranking.empty()) {
    fmt::print("no behavior of {} applies: the default action `{}` runs\n",
               m.sets[static_cast<size_t>(set)].name, action_name);
    return sbs::cli::exit_ok;
  }
  fmt::print("applicable behaviors, ranked (more propositions first, then smaller number):\n");
  for (size_t k = 0; k < e.ranking.size(); ++k) {
    auto& bd = B[static_cast<size_t>(e.ranking[k].behavior)];
    fmt::print("  {}. {:<6} {} prop.  if {} then {}: {}\n", k + 1, bd.id, bd.propositions.size(),
               expr_text(bd.condition, names), m.actions[static_cast<size_t>(bd.action)].name,
               e.ranking[k].why);
  }
  fmt::print("winner: {} -> {}\n", B[static_cast<size_t>(e.winner)].id, action_name);
  return sbs::cli::exit_ok;
}

const sbs::cli::command_registration explain_command{"explain", [](CLI::App& app, int& result) {
  auto* cmd = app.add_subcommand(
      "explain", "rank the applicable behaviors of a set in one state and say why the winner wins; or, with --runs, how each fared in runs");
  cmd->footer(  // the page's DESCRIPTION, EXAMPLES, OUTPUT and FILES (cli/docgen.cpp)
      "Answers \"why did the robot do that?\". With --state, the states given are true and all others false: every behavior of the set whose IF part holds is listed in the order the conflict resolution ranks them (more distinct propositions first, then the smaller number), each with why it lost to the one above, and the winner with its action; an infeasible state (one the recognizer never produces, e.g. two light directions at once) says why. With --runs, over recorded runs instead: per behavior of the set, the robot-cycles its IF part held, how many it won and which behaviors beat it.\n"
      "Examples:\n"
      "A robot in the swarm set facing a box, the light ahead, another robot behind it:\n"
      "  sbs explain rules/yamada-saito.sbs --set SBS-3 --state forward-object,forward-light,back-robot\n"
      "How each behavior of SBS-1 fared in a run of S1:\n"
      "  sbs run rules/yamada-saito.sbs --scenario s1 --seed 3 --trace s1.csv\n"
      "  sbs explain rules/yamada-saito.sbs --set SBS-1 --runs s1.csv\n"
      "Output:\n"
      "--state: the state line, the applicable behaviors ranked (\"1. B-15  3 prop.  if ... then push-straight: wins\"; the others \"loses to B-15: fewer propositions (2 < 3)\"), and \"winner: B-15 -> push-straight\" (or the default). --runs: a table with the columns behavior; IF held (robot-cycles the set was active and the IF part true); won (those it was the winner of); won/held; held, any set (robot-cycles of any set with the IF part true); beaten by (the winners of the rest, with their robot-cycles); then, from traces, the set's situations that flap. --format json: docs/commands.md, \"Machine-readable outputs\".");
  auto o = std::make_shared<explain_options>();
  cmd->add_option("FILE", o->file, ".sbs file")->required();
  cmd->add_option("--set", o->set, "the behavior set, e.g. SBS-3")->required();
  cmd->add_option("--state", o->state,
                  "comma-separated true states (the rest false), e.g. forward-object,left-light (no default: give --state or --runs)");
  cmd->add_option("--runs", o->runs,
                  "instead of --state: per behavior of the set, the robot-cycles of these runs (sbs experiment --json "
                  "results or sbs run --trace CSVs, or folders of them) its IF part held, how many it won and what "
                  "beat it; from traces, the set's situations that flap and members that oscillate (no default: give --state or --runs)");
  cmd->add_option("--format", o->format, "text or json (default text)")->check(CLI::IsMember({"text", "json"}));
  cmd->callback([&result, o, cmd] {
    o->state_given = cmd->count("--state") > 0;
    result = run(*o);
  });
}};
}  // namespace
