// `sbs sweep FILE... --vary KEY=VALUES... [--physics KEY=VALUE]... [--situation S|all]
// [--trials N] [--seed N] [--jobs N] [--shard K/N] [--json OUT] [--csv OUT] [--svg OUT]
// [--max-points N] [--time S] [--scenarios DIR]`: the files on a grid of worlds over [physics]
// keys (lab/sweep.hpp); the table on stdout, progress on stderr (a terminal only).
#include <unistd.h>

#include <chrono>
#include <memory>

#include <fmt/core.h>

#include "batch_signals.hpp"
#include "command.hpp"
#include "diagnostics_output.hpp"
#include "files.hpp"
#include "number_options.hpp"
#include "overwrite_guard.hpp"
#include "physics_option.hpp"
#include "lab/sweep.hpp"
#include "lab/sweep_report.hpp"
#include "view/sweep_svg.hpp"

namespace sbs::cli {
namespace {

struct sweep_options {
  std::vector<std::string> files;
  std::vector<sim::sweep_axis> axes;
  std::vector<sim::physics_override> physics;
  std::string situation = "all", json, csv, svg, scenarios;
  int shard_index = 0, shard_count = 1;
  int trials = 30;
  std::uint64_t seed = 1;
  unsigned jobs = 0;
  double time_s = 0;
  long long max_points = 0;  // 0: the default limit
};

/// Progress on stderr: "[#####.....] 3/12 points  45/360 runs  2.1 runs/s  0:12 left".
class sweep_progress_bar {
 public:
  explicit sweep_progress_bar(bool on) : on_(on), start_(std::chrono::steady_clock::now()) {}
  void operator()(std::size_t points_done, std::size_t points, std::size_t done, std::size_t count) {
    if (!on_) return;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate = el > 0 ? done / el : 0, left = done ? el / done * (count - done) : 0;
    const int width = 24;
    const int fill = count ? static_cast<int>(width * done / count) : width;
    fmt::print(stderr, "\r[{}{}] {}/{} points  {}/{} runs  {:.1f} runs/s  {}:{:02d} left ", std::string(fill, '#'),
               std::string(width - fill, '.'), points_done, points, done, count, rate, int(left) / 60, int(left) % 60);
    if (done == count) fmt::print(stderr, "\n");
  }

 private:
  bool on_;
  std::chrono::steady_clock::time_point start_;
};

int usage(const std::string& why) {
  fmt::print(stderr, "sbs sweep: error: {}\n", why);
  return exit_usage;
}

int run_sweep_command(const sweep_options& o) {
  sim::sweep_config c;
  c.rules_files = o.files;
  c.axes = o.axes;
  c.physics = o.physics;
  c.trials = o.trials;
  c.seed = o.seed;
  c.time_limit_s = o.time_s;
  c.scenario_dir = find_scenario_dir(o.scenarios);
  if (c.scenario_dir.empty()) {  // missing input: before any work
    fmt::print(stderr, "{}", scenario_dir_note("sweep", o.scenarios));
    return exit_usage;
  }
  if (o.situation != "all") c.situations = {o.situation};
  c.shard_index = o.shard_index;
  c.shard_count = o.shard_count;
  try {
    sim::check_grid(c, o.max_points > 0 ? static_cast<std::size_t>(o.max_points) : sim::default_max_points);
  } catch (const sim::sweep_usage_error& e) {
    return usage(e.what());
  }
  if (!o.svg.empty())
    if (const auto why = sim::sweep_svg_problem(c); !why.empty()) return usage("--svg: " + why);

  std::vector<std::shared_ptr<const compiled_rules>> rules;
  for (const auto& f : o.files) {
    int code = exit_failure;
    std::string source;
    auto compiled = compile_and_report(f, &code, &source);
    if (!compiled) return code;
    c.rules_hashes.push_back(sim::rules_hash(source));
    rules.push_back(std::make_shared<const compiled_rules>(std::move(*compiled)));
    for (const auto& s : c.situations)
      if (rules.back()->model.find_situation(sim::rule_situation(rules.back()->model, s)) < 0) {  // by its (M, T)
        fmt::print(stderr, "sbs sweep: {} declares no situation {}\n", f, s);
        return exit_failure;
      }
  }
  // Every point's values against the scenarios, before any run: a value the key refuses is
  // wrong usage; a bad scenario file is an input error, as in sbs experiment.
  try {
    std::string line;
    sim::sweep_point_physics(c, sim::load_sweep_scenarios(c), line);
  } catch (const sim::sweep_usage_error& e) {
    return usage(e.what());
  } catch (const std::exception& e) {
    fmt::print(stderr, "sbs sweep: {}\n", e.what());
    return exit_failure;
  }

  // The outputs are opened before the runs and committed after (lang/output_file.hpp); Ctrl-C
  // and SIGTERM stop the runs and drop the temporaries (batch_signals.hpp): the guard first.
  batch_signal_guard signals;
  std::unique_ptr<output_file> json_out, csv_out, svg_out;
  if (!o.json.empty() && !(json_out = open_output("sweep", o.json))) return exit_usage;
  if (!o.csv.empty() && !(csv_out = open_output("sweep", o.csv))) return exit_usage;
  if (!o.svg.empty() && !(svg_out = open_output("sweep", o.svg))) return exit_usage;

  sweep_progress_bar bar(isatty(STDERR_FILENO));
  const auto start = std::chrono::steady_clock::now();
  sim::sweep_data d;
  try {
    d = sim::run_sweep(rules, c, o.jobs, [&](std::size_t pd, std::size_t p, std::size_t k, std::size_t n) { bar(pd, p, k, n); });
  } catch (const std::exception& e) {
    fmt::print(stderr, "sbs sweep: {}\n", e.what());
    return exit_failure;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  try {
    fmt::print("{}", sim::format_sweep(d));
    if (json_out) {
      json_out->stream() << sim::sweep_json(d);
      if (!commit_output("sweep", *json_out)) return exit_failure;
    }
    if (csv_out) {
      csv_out->stream() << sim::sweep_csv(d);
      if (!commit_output("sweep", *csv_out)) return exit_failure;
    }
    if (svg_out) {
      sim::write_sweep_svg(svg_out->stream(), d);
      if (!commit_output("sweep", *svg_out)) return exit_failure;
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "sbs sweep: {}\n", e.what());
    return exit_failure;
  }
  fmt::print(stderr, "sbs sweep: {} runs at {} point{} in {:.1f} s wall\n", d.trials.size(), sim::point_count(c),
             sim::point_count(c) == 1 ? "" : "s", wall);
  return exit_ok;
}

const command_registration sweep_command{"sweep", [](CLI::App& app, int& result) {
  auto* cmd = app.add_subcommand("sweep", "rule files on a grid of worlds over [physics] keys: success per point, paired");
  cmd->footer(  // the page's DESCRIPTION, EXAMPLES, OUTPUT and FILES (cli/docgen.cpp)
      "Runs rule files over a grid of worlds: each --vary KEY=VALUES is a [physics] key of the scenarios (a box's mass, a friction, a sensor's noise: docs/simulator.md) and its values, a list or lo:hi:n; the grid is their product. At every point each file runs the same trials (trial i is the same world at every point and for every file), so the files are compared pairwise at every point, and one point with another. It shows where a rule file stops working as the world changes. docs/experiments.md.\n"
      "Examples:\n"
      "The paper's rules and steady-push on S3 with a lighter and a heavier heavy box:\n"
      "  sbs sweep rules/yamada-saito.sbs rules/steady-push.sbs --vary heavy_box_mass_g=80,120 --situation S3 --trials 4\n"
      "Success on S1 as the box gets heavier, five points, with its figure:\n"
      "  sbs sweep rules/yamada-saito.sbs --vary light_box_mass_g=10:50:5 --situation S1 --trials 4 --svg mass.svg\n"
      "Output:\n"
      "The files (A is the first, the reference), seed, trials and time limit, the varied keys with their units, then one row per point, situation and file:\n"
      "  KEY                    the point's value of each varied key\n"
      "  trials, success, rate  trials run, successful ones, their share\n"
      "  95% interval           the rate's Wilson interval\n"
      "  median s               median simulated s to success\n"
      "  vs A 95% interval      the paired difference from A in points, its Newcombe interval\n"
      "  p                      McNemar's exact p-value against A\n"
      "Files:\n"
      "--json: the grid, the statistics and every run (mergeable with sbs merge).\n"
      "--csv: one row per point, file and situation.\n"
      "--svg: success against the varied key (one key), or heat maps (two keys).");
  auto o = std::make_shared<sweep_options>();
  cmd->add_option("FILE", o->files, ".sbs rules; the first is the reference of the paired differences")->required();
  cmd->add_option_function<std::vector<std::string>>(
         "--vary",
         [o](const std::vector<std::string>& texts) {
           o->axes.clear();
           try {
             for (const auto& t : texts) o->axes.push_back(sim::parse_vary(t));
           } catch (const sim::sweep_usage_error& e) {
             throw CLI::ValidationError(e.what());
           }
         },
         "a [physics] key and its values: a list (heavy_box_mass_g=80,100,120) or a range lo:hi:n (n values, both "
         "ends included); repeatable, one axis each (the grid is their product)")
      ->type_name("KEY=VALUES")
      ->required()
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  add_physics_option(cmd, o->physics);
  cmd->add_option("--situation", o->situation, "S1, S2, S3, S4 or all (the four static situations; default: all)")
      ->check(CLI::IsMember({"S1", "S2", "S3", "S4", "all"}));
  add_trials_option(cmd, o->trials, "random initial positions per situation and point (default 30)");
  add_seed_option(cmd, "--seed", o->seed, "base seed (default 1); trial i is the same world at every point and for every file");
  add_jobs_option(cmd, o->jobs, "parallel runs (default 0: all cores)");
  add_shard_option(cmd, o->shard_index, o->shard_count,
                   "K/N: run only every N-th world starting at K (0 <= K < N), every file's run of it; join with sbs merge");
  add_output_option(cmd, "--json", o->json, "write the grid, the statistics and every run as JSON (mergeable with sbs merge)");
  add_output_option(cmd, "--csv", o->csv, "write one row per point, file and situation as CSV (docs/experiments.md)");
  add_output_option(cmd, "--svg", o->svg, "draw success against the varied key (one key) or heat maps (two keys) as SVG");
  add_integer_option(cmd, "--max-points", o->max_points, 1, 1000000000,
                     "run a grid of more than 10000 points (up to N; default 10000)");
  add_time_option(cmd, o->time_s, "time limit per trial, simulated s, greater than 0 (default: the scenario's)");
  cmd->add_option("--scenarios", o->scenarios,
                  "folder of s1.toml .. s4.toml, or a shipped one's name (e-puck) (default: the shipped ones)");
  register_input(cmd, "FILE", &o->files, "a rule file");
  register_input(cmd, "--scenarios", &o->scenarios, "the batch", input_kind::scenario_dir);
  cmd->callback([&result, o, cmd] { result = refuse_overwriting_inputs(cmd) ? run_sweep_command(*o) : exit_usage; });
}};

}  // namespace
}  // namespace sbs::cli
