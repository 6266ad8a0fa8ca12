// `sbs compare A B [--situation S|all] [--trials N] [--seed N] [--jobs N] [--shard K/N]
// [--json OUT] [--svg OUT] [--time S] [--scenarios DIR]`: both rule files on the same worlds, paired trial
// by trial (docs/evidence.md). A and B are .sbs files, or the JSON results of `sbs experiment` /
// `sbs merge` for them (a batch run elsewhere, e.g. sharded on a cluster).
#include <unistd.h>

#include <memory>
#include <sstream>

#include <fmt/core.h>

#include "batch_signals.hpp"
#include "command.hpp"
#include "diagnostics_output.hpp"
#include "files.hpp"
#include "overwrite_guard.hpp"
#include "lang/file_reader.hpp"
#include "number_options.hpp"
#include "physics_option.hpp"
#include "lab/compare.hpp"
#include "lab/experiment.hpp"
#include "lab/experiment_report.hpp"
#include "lab/part_records.hpp"
#include "view/compare_svg.hpp"

namespace sbs::cli {
namespace {

struct compare_options {
  std::string a, b, situation = "all", json, csv, scenarios;
  std::string svg;  ///< --svg OUT: the two side by side with the paired difference ("" = none)
  int shard_index = 0, shard_count = 1;
  int trials = 30;
  std::uint64_t seed = 1;
  unsigned jobs = 0;
  double time_s = 0;
  std::vector<sim::physics_override> physics;
};

/// One side's file, read once and bounded (a results JSON can be larger than a rule file);
/// nullopt with the `[file]` diagnostic printed when it cannot be read.
std::optional<std::string> read_side(const std::string& file) {
  std::string why;
  auto text = read_whole_file(file, why, max_results_bytes);
  if (!text)
    report({{file, {}, severity::error, "file", fmt::format("cannot read `{}`: {}", file, why), file, {}}}, "");
  return text;
}

/// The batch of one side: `text` is a results JSON, or rules to run on the simulator.
std::optional<sim::experiment_data> batch(const std::string& file, const std::string& text,
                                          const sim::experiment_config& base, unsigned jobs, int& exit) {
  auto first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && text[first] == '{') {
    try {
      auto d = sim::parse_json_text(text, file);
      sim::check_part_records(d, file);  // as sbs merge checks its parts
      return d;
    } catch (const sim::experiment_error& e) {
      fmt::print(stderr, "sbs compare: {}\n", e.what());
      exit = exit_failure;
      return std::nullopt;
    }
  }
  auto out = compile_source(text, file);
  report(out.diagnostics, text);
  auto compiled = std::move(out.rules);
  if (!compiled) {
    exit = exit_failure;
    return std::nullopt;
  }
  auto rules = std::make_shared<const compiled_rules>(std::move(*compiled));
  for (const auto& s : base.situations)
    if (rules->model.find_situation(sim::rule_situation(rules->model, s)) < 0) {  // by its (M, T) condition
      fmt::print(stderr, "sbs compare: {} declares no situation {}\n", file, s);
      exit = exit_failure;
      return std::nullopt;
    }
  sim::experiment_config c = base;
  c.rules_file = file;
  c.rules_hash = sim::rules_hash(text);
  c.coverage = false;  // not reported here; the paired outcomes are
  const bool tty = isatty(STDERR_FILENO);
  try {
    return sim::run_experiment(rules, c, jobs, [&](std::size_t k, std::size_t n) {
      if (tty) fmt::print(stderr, "\r{}: {}/{} runs ", file, k, n);
      if (tty && k == n) fmt::print(stderr, "\n");
    });
  } catch (const std::exception& e) {
    fmt::print(stderr, "sbs compare: {}\n", e.what());
    exit = exit_failure;
    return std::nullopt;
  }
}

int run_compare(const compare_options& o) {
  sim::experiment_config c;
  c.seed = o.seed;
  c.trials = o.trials;
  c.time_limit_s = o.time_s;
  c.scenario_dir = find_scenario_dir(o.scenarios);
  if (c.scenario_dir.empty()) {  // missing input: before any work
    fmt::print(stderr, "{}", scenario_dir_note("compare", o.scenarios));
    return exit_usage;
  }
  c.physics_overrides = o.physics;
  if (o.situation != "all") {
    c.situations = {o.situation};
    c.transitions = false;
  }
  c.shard_index = o.shard_index;
  c.shard_count = o.shard_count;
  // Opened before the runs (a bad path is refused before them), committed after: a full
  // disk or a signal never leaves a partial file under the name (lang/output_file.hpp).
  batch_signal_guard signals;  // before the output: Ctrl-C drops its temporary (batch_signals.hpp)
  std::unique_ptr<output_file> json_out, csv_out, svg_out;
  if (!o.json.empty() && !(json_out = open_output("compare", o.json))) return exit_usage;
  if (!o.csv.empty() && !(csv_out = open_output("compare", o.csv))) return exit_usage;
  if (!o.svg.empty() && !(svg_out = open_output("compare", o.svg))) return exit_usage;
  int exit = exit_ok;
  auto text_a = read_side(o.a), text_b = read_side(o.b);  // both judged before any run
  if (!text_a || !text_b) return exit_usage;
  // --physics is judged on both files' rules before either batch runs (a results JSON ran already).
  for (const auto& [file, text] : {std::pair{&o.a, &*text_a}, std::pair{&o.b, &*text_b}}) {
    auto first = text->find_first_not_of(" \t\r\n");
    if (first != std::string::npos && (*text)[first] == '{') continue;
    auto out = compile_source(*text, *file);
    if (out.rules && !physics_fits("compare", batch_scenario_files(c.scenario_dir, c.situations, c.transitions),
                                   o.physics, *out.rules))
      return exit_usage;
  }
  auto a = batch(o.a, *text_a, c, o.jobs, exit);
  if (!a) return exit;
  auto b = batch(o.b, *text_b, c, o.jobs, exit);
  if (!b) return exit;
  try {
    auto cmp = sim::compare_batches(*a, *b);
    fmt::print("{}", sim::format_comparison(cmp));
    if (json_out) {
      json_out->stream() << sim::comparison_json(cmp);
      if (!commit_output("compare", *json_out)) return exit_failure;
    }
    if (csv_out) {  // A's trials, then B's: the same worlds, paired by situation and index
      csv_out->stream() << sim::trials_csv(*a, "A") << sim::trials_csv(*b, "B", false);
      if (!commit_output("compare", *csv_out)) return exit_failure;
    }
    if (svg_out) {
      sim::write_comparison_svg(svg_out->stream(), *a, *b, cmp);
      if (!commit_output("compare", *svg_out)) return exit_failure;
    }
  } catch (const sim::experiment_error& e) {
    fmt::print(stderr, "sbs compare: {}\n", e.what());
    return exit_failure;
  }
  return exit_ok;
}

const command_registration compare_command{"compare", [](CLI::App& app, int& result) {
  auto* cmd = app.add_subcommand("compare", "two rule files on the same worlds: paired difference, interval, p-value");
  cmd->footer(  // the page's DESCRIPTION, EXAMPLES, OUTPUT and FILES (cli/docgen.cpp)
      "Runs two rule files on the same worlds (trial i of a situation has the same start for A and for B) and says whether B does better than A, by how much and how sure that is: per situation the paired difference in success rate with its 95% interval (Newcombe's method for paired proportions) and McNemar's exact p-value on the trials where only one file succeeded. Pairing is what makes 30 trials enough to see a difference that unpaired rates would need far more for. A and B may also be sbs experiment --json results of the same seed and trials, so a batch run once is reused. docs/evidence.md.\n"
      "Examples:\n"
      "The paper's rules against the steady-push variant on S1, 10 paired trials:\n"
      "  sbs compare rules/yamada-saito.sbs rules/steady-push.sbs --situation S1 --trials 10\n"
      "Side by side on S1 to S3, with the figure:\n"
      "  sbs compare rules/yamada-saito.sbs rules/steady-push.sbs --situation S3 --trials 5 --svg s3.svg\n"
      "Output:\n"
      "The files (A, B), the seed, the trials and the time limit used, then one row per situation:\n"
      "  A successes, B successes   successes of each (rate)\n"
      "  B - A 95% interval         the difference in points (percentage points) and its interval\n"
      "  p                          McNemar's exact p-value (1: no evidence of a difference)\n"
      "  median s A / B             median simulated s to success of each\n"
      "  verdict                    \"B better\" or \"B worse\" (p below 0.05), else \"no difference found at N trials\"\n"
      "then a line for a situation no run can succeed in (as sbs experiment says it), and the trials by outcome per situation: both / only A / only B / neither succeeded.\n"
      "Files:\n"
      "--json: the comparison (every trial of both, the statistics per situation: docs/evidence.md).\n"
      "--csv: one row per trial of A and of B.\n"
      "--svg: A and B side by side per situation, the paired difference and the changes.");
  auto o = std::make_shared<compare_options>();
  cmd->add_option("A", o->a, "the first .sbs file (or its sbs experiment --json results)")->required();
  cmd->add_option("B", o->b, "the second .sbs file (or its results); differences are B - A")->required();
  cmd->add_option("--situation", o->situation, "S1, S2, S3, S4 or all (all adds the 12 changes; default: all)")
      ->check(CLI::IsMember({"S1", "S2", "S3", "S4", "all"}));
  add_trials_option(cmd, o->trials, "random initial positions per situation (default 30)");
  add_seed_option(cmd, "--seed", o->seed, "base seed (default 1); trial i of a situation is the same world for A and B");
  add_jobs_option(cmd, o->jobs, "parallel runs (default 0: all cores)");
  add_shard_option(cmd, o->shard_index, o->shard_count, "K/N: only every N-th run starting at K (0 <= K < N), for both files");
  add_output_option(cmd, "--json", o->json, "write the comparison as JSON");
  add_output_option(cmd, "--csv", o->csv, "write one row per trial of A and of B as CSV (docs/experiments.md)");
  add_output_option(cmd, "--svg", o->svg, "write a figure: A and B side by side, the paired difference, the changes");
  add_time_option(cmd, o->time_s, "time limit per static trial, simulated s, greater than 0 (default: the scenario's)");
  add_physics_option(cmd, o->physics);
  cmd->add_option("--scenarios", o->scenarios,
                  "folder of s1.toml .. s4-to-s3.toml, or a shipped one's name (e-puck) (default: the shipped ones)");
  register_input(cmd, "A", &o->a, "the first file");
  register_input(cmd, "B", &o->b, "the second file");
  register_input(cmd, "--scenarios", &o->scenarios, "the batch", input_kind::scenario_dir);
  cmd->callback([&result, o, cmd] { result = refuse_overwriting_inputs(cmd) ? run_compare(*o) : exit_usage; });
}};

}  // namespace
}  // namespace sbs::cli
