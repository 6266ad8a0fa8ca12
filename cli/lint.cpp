// `sbs lint FILE... [--format text|json|sarif] [--werror] [--max-cubes N] [--budget SECONDS]
// [--model NAME|FILE] [--runs RESULTS... [--flap-returns N] [--flap-cycles K]]`: check, then the analyses of docs/language.md and the robot model's limits
// (speeds, proximity curve; the Khepera by default). Text goes to stderr, json and sarif to stdout.
#include <fmt/core.h>

#include <fstream>
#include <sstream>

#include "command.hpp"
#include "model_option.hpp"
#include "number_options.hpp"
#include "runs_input.hpp"
#include "lang/compile.hpp"
#include "lang/file_reader.hpp"
#include "lang/lint.hpp"
#include "lang/diagnostic_printer.hpp"
#include "lang/lint_report.hpp"
#include "lang/lint_runs.hpp"
#include "lang/compile.hpp"
#include "lang/file_reader.hpp"
#include "lang/sarif.hpp"
#include "lab/experiment.hpp"
#include "runtime/robot_fit.hpp"
#include "sbs_version.hpp"

namespace {

struct lint_args {
  std::vector<std::string> files;
  std::string format = "text";
  bool werror = false;
  std::size_t max_cubes = 1000;
  std::vector<std::string> runs;  ///< --runs: experiment results (JSON) or run traces (CSV), or folders
  sbs::flapping_options flapping;  ///< --flap-returns N, --flap-cycles K: the flapping findings' thresholds
  double budget = sbs::lint_options{}.budget_seconds;
  std::string model;  ///< --model; empty = the built-in Khepera (docs/commands.md's default)
};

int run_lint(const lint_args& a) {
  sbs::robot_model robot;  // the Khepera I
  if (!a.model.empty()) {
    int code = sbs::cli::exit_ok;
    auto m = sbs::cli::load_model_option("lint", a.model, code);
    if (!m) return code;
    robot = std::move(*m);
  }
  nlohmann::json diagnostics = nlohmann::json::array(), coverage = nlohmann::json::array();
  sbs::diagnostics all;
  bool errors = false, warnings = false;
  sbs::lint_options opt;
  opt.max_cubes = a.max_cubes;
  // A file that cannot be read gets the `[file]` diagnostic (exit 2, docs/commands.md: usage) and the
  // others are still linted; in json/sarif it is reported in the log, so a CI upload still
  // gets a valid one (SARIF: the invocation's notifications, executionSuccessful false).
  sbs::diagnostics unreadable;
  opt.budget_seconds = a.budget;
  const std::string* text_now = nullptr;  // the file being linted (reading_diagnostics' places)
  opt.extra_checks = [&robot, &text_now](const sbs::model& m) {
    auto ds = sbs::threshold_diagnostics(m, robot, false, sbs::severity::error);
    auto speeds = sbs::speed_diagnostics(m, robot);
    ds.insert(ds.end(), speeds.begin(), speeds.end());
    auto readings = sbs::reading_diagnostics(m, robot, text_now ? std::string_view(*text_now) : std::string_view());
    ds.insert(ds.end(), readings.begin(), readings.end());
    return ds;
  };
  for (auto& file : a.files) {
    std::string error;
    auto read = sbs::read_source_file(file, error);
    if (!read) {
      sbs::diagnostic d{file, {}, sbs::severity::error, "file", fmt::format("cannot read `{}`: {}", file, error), file, {}};
      fmt::print(stderr, "{}", sbs::format_diagnostics({d}, ""));
      unreadable.push_back(d);
      if (a.format == "json")
        diagnostics.push_back({{"file", file}, {"line", 0}, {"column", 0}, {"severity", "error"},
                               {"code", "file"}, {"message", d.message}, {"subject", file}});
      continue;
    }
    std::string text = std::move(*read);
    text_now = &text;
    auto r = sbs::lint_source(text, file, opt);
    std::vector<sbs::gap_time> times;
    if (!a.runs.empty()) {
      if (auto compiled = sbs::compile_source(text, file); compiled.rules) {
        sbs::run_coverage runs;
        std::vector<sbs::run_trace> traces;
        if (!sbs::cli::load_runs("lint", a.runs, *compiled.rules, text, runs, &traces)) return sbs::cli::exit_usage;
        times = sbs::rank_by_runs(r, *compiled.rules, runs);
        auto flaps = sbs::flapping_diagnostics(*compiled.rules, traces, a.flapping);
        r.diagnostics.insert(r.diagnostics.end(), flaps.begin(), flaps.end());
      }
    }
    for (auto& d : r.diagnostics) {
      errors |= d.severity == sbs::severity::error;
      warnings |= d.severity == sbs::severity::warning;
    }
    if (a.format == "text") {
      fmt::print(stderr, "{}", sbs::format_diagnostics(r.diagnostics, text));
    } else if (a.format == "json") {
      sbs::append_lint_json(r, file, diagnostics, coverage);
      sbs::add_runs_json(coverage, file, times);
    } else {
      all.insert(all.end(), r.diagnostics.begin(), r.diagnostics.end());
    }
  }
  if (a.format == "json")
    fmt::print("{}\n", nlohmann::json{{"diagnostics", diagnostics}, {"coverage", coverage}}.dump(2));
  else if (a.format == "sarif")
    fmt::print("{}\n", sbs::sarif_log(all, std::string(sbs::version), unreadable).dump(2));
  if (!unreadable.empty()) return sbs::cli::exit_usage;
  if (errors || (a.werror && warnings)) return sbs::cli::exit_failure;
  return sbs::cli::exit_ok;
}

const sbs::cli::command_registration lint_command{"lint", [](CLI::App& app, int& result) {
  auto args = std::make_shared<lint_args>();
  auto* cmd = app.add_subcommand("lint", "check, then find dead rules, coverage gaps, unused names, ties");
  cmd->footer(  // the page's DESCRIPTION, EXAMPLES, OUTPUT and FILES (cli/docgen.cpp)
      "Checks each FILE as sbs check does, then analyses each behavior set over every state the recognizer can produce (its feasible states), exactly, with BDDs: behaviors that can never win (dead or unsatisfiable), states in which no behavior applies so the default action runs (coverage gaps, as conjunctions of states, with their share), states, actions and sensor groups never used, ties that only the behaviors' numbers decide, and wheel speeds above the robot's top speed. With --runs, the gaps are ranked by the robot-time recorded runs spent in them, behaviors that never won a cycle are named, and situations that flap (A -> B -> A within t_M) and behaviors that oscillate are reported. The codes: sbs(5), \"Diagnostics\"; how the analyses stay bounded: docs/lint.md.\n"
      "Examples:\n"
      "Lint the paper's rules:\n"
      "  sbs lint rules/yamada-saito.sbs\n"
      "Rank its coverage gaps by what five S3 trials spent in them:\n"
      "  sbs experiment rules/yamada-saito.sbs --situation S3 --trials 5 --json s3.json\n"
      "  sbs lint rules/yamada-saito.sbs --runs s3.json\n"
      "For a code-scanning tool (SARIF 2.1.0):\n"
      "  sbs lint --format sarif rules/yamada-saito.sbs > lint.sarif\n"
      "Output:\n"
      "text (the default): diagnostics on standard error, as sbs check prints them, each with its code in brackets. json: one object on standard output, {\"diagnostics\": [...], \"coverage\": [...]}: each diagnostic with its file, line, column, severity, code and message, and per set (set, feasible, uncovered, cubes, cube_states) its feasible states, those where the default runs and the cubes that hold them (at most --max-cubes). sarif: the same diagnostics as a SARIF log. Exit 0 without errors (warnings too, with --werror: 1).");
  cmd->add_option("files", args->files, ".sbs files")->required();
  cmd->add_option("--format", args->format, "text (stderr; the default), json or sarif (stdout)")
      ->check(CLI::IsMember({"text", "json", "sarif"}));
  cmd->add_flag("--werror", args->werror, "exit 1 when there are warnings");
  sbs::cli::add_integer_option(cmd, "--max-cubes", args->max_cubes, 1, 100000000,
                               "most cubes listed per set in json, at least 1 (default 1000; counts stay exact)");
  auto* runs = cmd->add_option("--runs", args->runs,
                  "rank coverage gaps by the robot-time of these runs: sbs experiment --json "
                  "results or sbs run --trace CSVs, or folders of them; notes on behaviors that never won a cycle; "
                  "situations that flap (from traces and results), behaviors that oscillate (from traces); default: no runs, gaps ranked by their share of states");
  sbs::cli::add_integer_option(cmd, "--flap-returns", args->flapping.returns, 0, 1000000,
                               "with --runs: report a robot whose situation went A -> B -> A (the stay "
                               "shorter than t_M) more than N times (default 2)")
      ->type_name("N")
      ->needs(runs);
  sbs::cli::add_integer_option(cmd, "--flap-cycles", args->flapping.cycles, 2, 1000000,
                               "with --runs traces: report a robot whose behavior alternated cycle by cycle "
                               "for more than K cycles (default 10)")
      ->type_name("K")
      ->needs(runs);
  sbs::cli::add_number_option(cmd, "--budget", args->budget, 0.001, 86400,
                  "work the analyses of one file may do, in seconds of the reference machine "
                  "(default 8): 1.5M BDD steps and 500000 nodes (at most 8M) a second, counted, so "
                  "the output never depends on the machine; past it, findings say they are not "
                  "exact and coverage is estimated by sampling (a wall-clock safety net stops at "
                  "4 x SECONDS + 2 s and says so)");
  cmd->add_option("--model", args->model,
                  "robot model (robots/NAME.toml or a .toml file) whose top speed and proximity "
                  "curve the file must fit (default: the Khepera)");
  cmd->callback([args, &result] { result = run_lint(*args); });
}};

}  // namespace
