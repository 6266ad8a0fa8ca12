// `sbs table FILE [--set NAME] [--format text|csv|json] [--model NAME|FILE]`: the compiled
// decision tables, read back: each set's members in precedence order, then its rows
// "conditions -> behavior -> action" (the feasible states where each behavior wins, as cubes;
// see rules/README.md). Thresholds written in mm come first, with --model their raw value.
#include <bit>
#include <cmath>

#include <fmt/core.h>
#include <fmt/ranges.h>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "diagnostics_output.hpp"
#include "model_option.hpp"
#include "lang/csv.hpp"
#include "lang/disassembly.hpp"
#include "lang/suggest.hpp"
#include "lang/table_json.hpp"
#include "runtime/proximity_levels.hpp"

namespace {
using namespace sbs;

std::string action_name(const model& m, int a) {
  return a >= 0 ? m.actions[static_cast<size_t>(a)].name : "?";
}

void print_text(const compiled_rules& r, int set) {
  auto& m = r.model;
  auto& bs = m.sets[static_cast<size_t>(set)];
  auto& t = r.tables[static_cast<size_t>(set)];
  auto names = state_names(m);
  fmt::print("sbs {}{}{}\n", bs.name, bs.description.empty() ? "" : " \"" + bs.description + "\"",
             bs.extends >= 0 ? " extends " + m.sets[static_cast<size_t>(bs.extends)].name : "");
  fmt::print("  compiled: {} table, {} {} over {} of {} states\n", t.form(), t.size(),
             std::string(t.form()) == "flat" ? "entries" : "cube tests",
             std::popcount(t.relevant()), m.states.size());
  fmt::print("  members in precedence order (more propositions first, then smaller number):\n");
  int rank = 0;
  for (int b : bs.members) {
    auto& bd = m.behaviors[static_cast<size_t>(b)];
    fmt::print("    {:>3}. {:<6} {} prop.  if {} then {}\n", ++rank, bd.id, bd.propositions.size(),
               expr_text(bd.condition, names), action_name(m, bd.action));
  }
  bool truncated = false;
  auto regions = winning_regions(m, set, truncated);
  fmt::print("  rows: conditions -> behavior -> action (feasible states in the row):\n");
  for (auto& rg : regions) {
    std::string who = rg.behavior < 0 ? "default" : m.behaviors[static_cast<size_t>(rg.behavior)].id;
    std::string act = action_name(m, rg.behavior < 0 ? m.default_action
                                                     : m.behaviors[static_cast<size_t>(rg.behavior)].action);
    if (rg.cubes.empty()) {
      fmt::print("    (never wins) -> {}\n", who);
      continue;
    }
    for (size_t k = 0; k < rg.cubes.size(); ++k) {
      auto lits = cube_literals(rg.cubes[k], names);
      fmt::print("    {} -> {} -> {}   ({:g} states)\n",
                 lits.empty() ? "otherwise" : fmt::format("{}", fmt::join(lits, " and ")), who, act,
                 rg.feasible[k]);
    }
  }
  if (truncated) fmt::print("  (rows truncated: too many cubes)\n");
}

void print_csv_rows(const compiled_rules& r, int set) {
  auto& m = r.model;
  auto names = state_names(m);
  bool truncated = false;
  for (auto& rg : winning_regions(m, set, truncated))
    for (auto& c : rg.cubes) {
      auto lits = cube_literals(c, names);
      int a = rg.behavior < 0 ? m.default_action : m.behaviors[static_cast<size_t>(rg.behavior)].action;
      fmt::print("{},{},{},{}\n", csv_field(m.sets[static_cast<size_t>(set)].name),
                 csv_field(rg.behavior < 0 ? "default" : m.behaviors[static_cast<size_t>(rg.behavior)].id),
                 csv_field(action_name(m, a)), csv_field(fmt::format("{}", fmt::join(lits, " and "))));
    }
}

struct table_options {
  std::string file, set, format = "text";
  std::string model;  ///< --model: also show the thresholds in mm as this robot's raw readings
};

/// "object-threshold = 20 mm" and, on a robot, "(khepera: 450)"; none for a file without mm
/// (its output stays as it was).
std::vector<std::string> threshold_lines(const model& m, const std::optional<robot_model>& robot) {
  std::vector<std::string> out;
  for (auto& l : proximity_levels(m.params, robot ? *robot : robot_model{})) {
    std::string line = fmt::format("{} = {:g} mm", l.parameter, l.mm);
    if (robot)
      line += l.beyond ? fmt::format(" (beyond the {}'s proximity curve)", robot->name)
                       : fmt::format(" ({}: {:g})", robot->name, l.raw);
    out.push_back(line);
  }
  return out;
}

nlohmann::json thresholds_json(const model& m, const std::optional<robot_model>& robot) {
  nlohmann::json j = nlohmann::json::array();
  for (auto& l : proximity_levels(m.params, robot ? *robot : robot_model{})) {
    nlohmann::json t = {{"parameter", std::string(l.parameter)}, {"mm", l.mm}};
    if (robot) {
      t["model"] = robot->name;
      t["raw"] = l.beyond ? nlohmann::json() : nlohmann::json(l.raw);
    }
    j.push_back(t);
  }
  return j;
}

const sbs::cli::command_registration table_command{"table", [](CLI::App& app, int& result) {
  auto* cmd = app.add_subcommand("table", "print the compiled decision table of one set or of all");
  cmd->footer(  // the page's DESCRIPTION, EXAMPLES, OUTPUT and FILES (cli/docgen.cpp)
      "Prints what the compiler made of each behavior set: its members in precedence order (more propositions first, then the smaller number: the paper's conflict resolution) and the decision table as rows, each a conjunction of states with the behavior that wins there and its action. This is exactly what a robot runs: a row is looked up, no rule is evaluated at run time. Thresholds written in mm are shown as a robot's raw readings with --model.\n"
      "Examples:\n"
      "The table of the swarm set:\n"
      "  sbs table rules/yamada-saito.sbs --set SBS-3\n"
      "Every set as CSV, for a spreadsheet:\n"
      "  sbs table rules/yamada-saito.sbs --format csv > table.csv\n"
      "Output:\n"
      "text (the default): per set, \"sbs SET \"title\" extends BASE\", how it is compiled (a flat table over N states, or cubes), the members ranked (\"1. B-1  3 prop.  if ... then ACTION\"), then the rows \"conditions -> behavior -> action (feasible states in the row)\"; the default action where none applies. csv: one row per member, columns set, behavior, action, conditions. json: {\"file\", \"states\", \"default\", \"sets\": [{\"name\", \"description\", \"extends\", \"form\", \"size\", \"members\", \"rows\"}]}.");
  auto o = std::make_shared<table_options>();
  cmd->add_option("FILE", o->file, ".sbs file")->required();
  cmd->add_option("--set", o->set, "only this behavior set (default: every set)");
  cmd->add_option("--format", o->format, "text, csv or json (default text)")
      ->check(CLI::IsMember({"text", "csv", "json"}));
  cmd->add_option("--model", o->model,
                  "robot model (robots/NAME.toml or a .toml file): show thresholds given in mm "
                  "as its raw readings (default: in mm, as written)");
  cmd->callback([&result, o] {
    int code = sbs::cli::exit_failure;
    std::optional<robot_model> robot;
    if (!o->model.empty()) {
      robot = sbs::cli::load_model_option("table", o->model, code);
      if (!robot) {
        result = code;
        return;
      }
    }
    auto rules = sbs::cli::compile_and_report(o->file, &code);
    if (!rules) {
      result = code;
      return;
    }
    std::vector<int> sets;
    if (!o->set.empty()) {
      int s = rules->model.find_set(o->set);
      if (s < 0) {
        std::vector<std::string> known;
        for (auto& x : rules->model.sets) known.push_back(x.name);
        fmt::print(stderr, "sbs table: error: no behavior set `{}` in {}{}\n", o->set, o->file,
                   sbs::did_you_mean(o->set, known));
        result = sbs::cli::exit_usage;
        return;
      }
      sets.push_back(s);
    } else {
      for (size_t i = 0; i < rules->model.sets.size(); ++i) sets.push_back(static_cast<int>(i));
    }
    if (o->format == "json") {
      nlohmann::json j;
      j["file"] = o->file;
      j["states"] = sbs::state_names(rules->model);
      j["default"] = action_name(rules->model, rules->model.default_action);
      if (auto t = thresholds_json(rules->model, robot); !t.empty()) j["thresholds"] = t;
      j["sets"] = nlohmann::json::array();
      for (int s : sets) j["sets"].push_back(set_table_json(*rules, s));
      fmt::print("{}\n", j.dump(2));
    } else if (o->format == "csv") {
      fmt::print("set,behavior,action,conditions\n");
      for (int s : sets) print_csv_rows(*rules, s);
    } else {
      auto lines = threshold_lines(rules->model, robot);
      if (!lines.empty()) {
        fmt::print("recognizer thresholds in mm{}:\n", robot ? "" : " (--model shows a robot's raw readings)");
        for (auto& l : lines) fmt::print("  {}\n", l);
        fmt::print("\n");
      }
      for (size_t i = 0; i < sets.size(); ++i) {
        if (i) fmt::print("\n");
        print_text(*rules, sets[i]);
      }
    }
    result = sbs::cli::exit_ok;
  });
}};
}  // namespace
