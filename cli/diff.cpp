// `sbs diff OLD.sbs NEW.sbs [--set NAME] [--format text|json]`: the feasible states whose
// decision (behavior or action) changed, per set, and every definition that differs (actions,
// states, groups, recognizer parameters, situations, initial, default). Exit codes as docs/commands.md:
// 0 nothing differs, 1 something differs or a file has errors, 2 usage.
#include <fmt/core.h>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "files.hpp"
#include "number_options.hpp"
#include "lang/compile.hpp"
#include "lang/diagnostic_printer.hpp"
#include "lang/lint.hpp"
#include "lang/lint_report.hpp"
#include "lang/semantic_diff.hpp"

namespace {

struct diff_args {
  std::string before, after, set, format = "text";
  std::size_t max_cubes = 1000;
};

std::string show(const sbs::decision_ref& d) {
  return d.behavior.empty() ? fmt::format("default {}", d.action) : fmt::format("{} {}", d.behavior, d.action);
}

nlohmann::json json_of(const sbs::decision_ref& d) {
  return {{"behavior", d.behavior.empty() ? nlohmann::json(nullptr) : nlohmann::json(d.behavior)},
          {"action", d.action}};
}

int run_diff(const diff_args& a) {
  std::optional<sbs::compiled_rules> rules[2];
  const std::string* paths[2] = {&a.before, &a.after};
  for (auto* p : paths)
    if (!sbs::cli::check_input_file(*p)) return sbs::cli::exit_usage;  // the [file] diagnostic
  for (int i = 0; i < 2; ++i) {
    auto out = sbs::compile_file(*paths[i]);
    if (!out.rules || sbs::has_errors(out.diagnostics)) {
      fmt::print(stderr, "{}", sbs::format_diagnostics(out.diagnostics, out.source));
      bool unreadable = false;  // over the size limit, or gone since the check
      for (auto& d : out.diagnostics) unreadable |= d.code == "file";
      if (unreadable) return sbs::cli::exit_usage;
      fmt::print(stderr, "sbs diff: '{}' has errors\n", *paths[i]);
      return sbs::cli::exit_failure;  // docs/commands.md: the input has errors
    }
    rules[i] = std::move(out.rules);
  }
  std::optional<std::string> only;
  if (!a.set.empty()) {
    if (rules[0]->model.find_set(a.set) < 0 && rules[1]->model.find_set(a.set) < 0) {
      fmt::print(stderr, "sbs diff: error: no set '{}' in either file\n", a.set);
      return sbs::cli::exit_usage;
    }
    only = a.set;
  }
  sbs::semantic_diff_result r;
  try {
    r = sbs::semantic_diff(rules[0]->model, rules[1]->model, only, a.max_cubes);
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "sbs diff: error: {}\n", e.what());
    return sbs::cli::exit_usage;
  }
  if (a.format == "json") {
    nlohmann::json sets = nlohmann::json::array();
    for (auto& s : r.sets) {
      nlohmann::json changes = nlohmann::json::array();
      for (auto& c : s.changes)
        changes.push_back({{"cube", c.cube},
                           {"states", sbs::count_json(c.states)},
                           {"before", json_of(c.before)},
                           {"after", json_of(c.after)}});
      nlohmann::json j = {{"set", s.set},
                          {"feasible", sbs::count_json(s.feasible)},
                          {"changed", sbs::count_json(s.changed)},
                          {"changes", changes}};
      if (s.truncated) j["truncated"] = true;
      sets.push_back(std::move(j));
    }
    nlohmann::json defs = nlohmann::json::array();
    auto opt = [](const std::optional<std::string>& s) {
      return s ? nlohmann::json(*s) : nlohmann::json(nullptr);
    };
    for (auto& d : r.definitions)
      defs.push_back({{"kind", d.kind}, {"name", d.name}, {"before", opt(d.before)}, {"after", opt(d.after)}});
    fmt::print("{}\n", nlohmann::json{{"definitions", defs},
                                      {"sets", sets},
                                      {"added_sets", r.added_sets},
                                      {"removed_sets", r.removed_sets},
                                      {"changed", r.changed()}}
                           .dump(2));
  } else {
    for (auto& d : r.definitions) {
      std::string what = d.name.empty() ? d.kind : fmt::format("{} {}", d.kind, d.name);
      if (!d.before) fmt::print("{}: added: {}\n", what, *d.after);
      else if (!d.after) fmt::print("{}: removed (was {})\n", what, *d.before);
      else fmt::print("{}: {} -> {}\n", what, *d.before, *d.after);
    }
    for (auto& s : r.removed_sets) fmt::print("{}: removed\n", s);
    for (auto& s : r.added_sets) fmt::print("{}: added\n", s);
    for (auto& s : r.sets) {
      if (s.changed == 0) continue;
      fmt::print("{}: {} of {} feasible states decide differently\n", s.set,
                 sbs::count_to_string(s.changed), sbs::count_to_string(s.feasible));
      for (auto& c : s.changes) {
        std::string cube;
        for (std::size_t i = 0; i < c.cube.size(); ++i) cube += (i ? " and " : "") + c.cube[i];
        if (cube.empty()) cube = "every state";
        fmt::print("  [{}] ({} state{}): {} -> {}\n", cube, sbs::count_to_string(c.states),
                   c.states == 1 ? "" : "s", show(c.before), show(c.after));
      }
      if (s.truncated) fmt::print("  ... (more than {} cubes)\n", a.max_cubes);
    }
  }
  return r.changed() ? sbs::cli::exit_failure : sbs::cli::exit_ok;
}

const sbs::cli::command_registration diff_command{"diff", [](CLI::App& app, int& result) {
  auto args = std::make_shared<diff_args>();
  auto* cmd = app.add_subcommand("diff", "the states in which two rule files decide differently");
  cmd->footer(  // the page's DESCRIPTION, EXAMPLES, OUTPUT and FILES (cli/docgen.cpp)
      "Compares two rule files by what they decide, not by their text: for each behavior set of both, the feasible states (those the recognizer can produce) in which the winning behavior or its action differs, grouped as conjunctions of states (cubes). A reordered or reformatted file shows no difference; a new behavior shows exactly the states it takes over. Sets only one file has, and changed definitions (states, actions, thresholds), are listed too.\n"
      "Examples:\n"
      "Reformatting changes no decision (exit 0):\n"
      "  cp rules/yamada-saito.sbs my.sbs && sbs fmt my.sbs\n"
      "  sbs diff rules/yamada-saito.sbs my.sbs\n"
      "What adding B-6 to the paper's rules changes (exit 1: they differ), then for SBS-3 only, as JSON:\n"
      "  sbs diff rules/yamada-saito.sbs rules/experiments/yamada-saito-b6.sbs || echo \"exit $?: they differ\"\n"
      "  sbs diff rules/yamada-saito.sbs rules/experiments/yamada-saito-b6.sbs --set SBS-3 --format json > b6.json || true\n"
      "Output:\n"
      "text: per set \"SET: N of M feasible states decide differently\", then one line per cube: \"[conditions] (K states): OLD-BEHAVIOR OLD-ACTION -> NEW-BEHAVIOR NEW-ACTION\" (\"default\" where no behavior applies); at most --max-cubes cubes a set, the counts stay exact. json: {\"changed\": bool, \"sets\": [{\"set\", \"feasible\", \"changed\", \"changes\": [{\"cube\", \"states\", \"before\", \"after\"}]}], \"added_sets\", \"removed_sets\", \"definitions\"}. Exit 0 when the files decide alike in every state, 1 when they differ (as diff(1) does).");
  cmd->add_option("old", args->before, "the old .sbs file")->required();
  cmd->add_option("new", args->after, "the new .sbs file")->required();
  cmd->add_option("--set", args->set, "compare only this set (default: every set)");
  cmd->add_option("--format", args->format, "text or json, on stdout (default text)")->check(CLI::IsMember({"text", "json"}));
  sbs::cli::add_integer_option(cmd, "--max-cubes", args->max_cubes, 1, 100000000, "most cubes listed per set, at least 1 (default 1000; the counts stay exact)");
  cmd->callback([args, &result] { result = run_diff(*args); });
}};

}  // namespace
