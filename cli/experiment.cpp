// `sbs experiment FILE [--situation S1|S2|S3|S4|all] [--trials N] [--seed N] [--jobs N]
// [--shard K/N] [--json OUT] [--csv OUT] [--time S] [--scenarios DIR] [--svg-dir DIR [--window S]]`: the paper's
// experiments (section IV) as one batch; the table on stdout, progress on stderr (a terminal
// only), the JSON (docs/experiments.md) to OUT.
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <map>

#include <fmt/core.h>

#include "batch_signals.hpp"
#include "command.hpp"
#include "diagnostics_output.hpp"
#include "files.hpp"
#include "overwrite_guard.hpp"
#include "number_options.hpp"
#include "physics_option.hpp"
#include "lab/batch_stop.hpp"
#include "lab/experiment.hpp"
#include "lab/experiment_report.hpp"
#include "view/replay_html.hpp"
#include "view/summary_svg.hpp"
#include "view/trajectory_svg.hpp"

namespace sbs::cli {
namespace {

namespace fs = std::filesystem;

struct experiment_options {
  std::string rules_file, situation = "all", json, csv, scenarios, svg_dir;
  int shard_index = 0, shard_count = 1;
  int trials = 30;
  std::uint64_t seed = 1;
  unsigned jobs = 0;
  double time_s = 0;
  double svg_window_s = 0;  ///< --window S: the plots' last S seconds in full, s; 0 = fade with age
  bool no_coverage = false;
  std::vector<sim::physics_override> physics;
};

/// Progress on stderr: "[#####.....] 45/132 trials  0:12 left".
class progress_bar {
 public:
  explicit progress_bar(bool on) : on_(on), start_(std::chrono::steady_clock::now()) {}
  void operator()(std::size_t done, std::size_t count) {
    if (!on_) return;
    double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    double left = done ? el / done * (count - done) : 0;
    const int width = 30;
    int fill = count ? static_cast<int>(width * done / count) : width;
    fmt::print(stderr, "\r[{}{}] {}/{} runs  {}:{:02d} left ", std::string(fill, '#'),
               std::string(width - fill, '.'), done, count, int(left) / 60, int(left) % 60);
    if (done == count) fmt::print(stderr, "\n");
  }

 private:
  bool on_;
  std::chrono::steady_clock::time_point start_;
};

int run_experiment_command(const experiment_options& o) {
  sim::experiment_config c;
  c.rules_file = o.rules_file;
  c.seed = o.seed;
  c.trials = o.trials;
  c.time_limit_s = o.time_s;
  c.scenario_dir = find_scenario_dir(o.scenarios);
  if (c.scenario_dir.empty()) {  // missing input: before any work
    fmt::print(stderr, "{}", scenario_dir_note("experiment", o.scenarios));
    return exit_usage;
  }
  c.physics_overrides = o.physics;
  c.coverage = !o.no_coverage;
  if (o.situation != "all") {
    c.situations = {o.situation};
    c.transitions = false;
  }
  c.shard_index = o.shard_index;
  c.shard_count = o.shard_count;
  int compile_code = exit_failure;
  std::string source;
  auto compiled = compile_and_report(o.rules_file, &compile_code, &source);
  if (!compiled) return compile_code;
  c.rules_hash = sim::rules_hash(source);
  auto rules = std::make_shared<const compiled_rules>(std::move(*compiled));
  for (const auto& s : c.situations)
    if (rules->model.find_situation(sim::rule_situation(rules->model, s)) < 0) {  // by its (M, T) condition
      fmt::print(stderr, "sbs experiment: {} declares no situation {}\n", o.rules_file, s);
      return exit_failure;
    }
  if (!physics_fits("experiment", batch_scenario_files(c.scenario_dir, c.situations, c.transitions), o.physics, *rules))
    return exit_usage;

  // Every output is opened before the batch (lang/output_file.hpp): a bad path is refused
  // before hours of runs; a failed write after them is exit 1. Ctrl-C and SIGTERM stop the
  // batch and drop the temporaries (batch_signals.hpp): the guard comes first.
  batch_signal_guard signals;
  std::unique_ptr<output_file> json_out, csv_out;
  if (!o.json.empty() && !(json_out = open_output("experiment", o.json))) return exit_usage;
  if (!o.csv.empty() && !(csv_out = open_output("experiment", o.csv))) return exit_usage;
  std::map<std::string, std::pair<std::unique_ptr<output_file>, std::unique_ptr<output_file>>> plots;
  std::unique_ptr<output_file> summary;  // DIR/summary.svg: the batch's figure
  if (!o.svg_dir.empty()) {
    std::error_code ec;
    fs::create_directories(o.svg_dir, ec);
    if (ec) {
      fmt::print(stderr, "sbs experiment: error: cannot create `{}`: {}\n", o.svg_dir, ec.message());
      return exit_usage;
    }
    for (const auto& s : c.situations) {
      auto& [svg, html] = plots[s];
      if (!(svg = open_output("experiment", (fs::path(o.svg_dir) / (s + ".svg")).string())) ||
          !(html = open_output("experiment", (fs::path(o.svg_dir) / (s + ".html")).string())))
        return exit_usage;
    }
    if (!(summary = open_output("experiment", (fs::path(o.svg_dir) / "summary.svg").string()))) return exit_usage;
  }

  progress_bar bar(isatty(STDERR_FILENO));
  auto start = std::chrono::steady_clock::now();
  sim::experiment_data d;
  try {
    d = sim::run_experiment(rules, c, o.jobs, [&](std::size_t k, std::size_t n) { bar(k, n); });
  } catch (const std::exception& e) {
    fmt::print(stderr, "sbs experiment: {}\n", e.what());
    return exit_failure;
  }
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  fmt::print("{}", sim::format_table(d));
  if (json_out) {
    json_out->stream() << sim::to_json_text(d);
    if (!commit_output("experiment", *json_out)) return exit_failure;
  }
  if (csv_out) {
    csv_out->stream() << sim::trials_csv(d);
    if (!commit_output("experiment", *csv_out)) return exit_failure;
  }

  // One plot per situation: its first trial in this shard, run again with paths kept
  // (deterministic, so it is the run that the table counts).
  if (!o.svg_dir.empty())
    for (const auto& s : c.situations) {
      const sim::trial_result* first = nullptr;
      for (const auto& t : d.trials)
        if (t.situation == s) {
          first = &t;
          break;
        }
      if (!first) continue;
      try {
        auto scen = sim::load_task_scenario(c.scenario_dir, c.physics_overrides, s);
        sim::run_options ro;
        ro.keep_paths = true;
        ro.watch_lines = true;  // the replay marks the lines the JSON counts
        ro.time_limit_s = c.time_limit_s;
        ro.stop = &sim::batch_stop_flag();
        auto res = sim::run_scenario(*rules, scen, first->seed, ro);
        if (res.interrupted) {  // the JSON is whole; a cut-short plot is not written
          fmt::print(stderr, "sbs experiment: interrupted (Ctrl-C or SIGTERM) while plotting {}: its plot not written\n", s);
          return exit_failure;
        }
        auto& [svg, html] = plots.at(s);
        std::string path = svg->path(), replay_path = html->path();
        const std::string caption = sim::run_caption(s, o.rules_file, first->seed, first->index);
        sim::write_trajectory_svg(svg->stream(), scen, res, {o.svg_window_s, caption});
        if (!commit_output("experiment", *svg)) return exit_failure;
        sim::write_replay_html(html->stream(), scen, res, caption, sim::behavior_actions(rules->model, res));
        if (!commit_output("experiment", *html)) return exit_failure;
        fmt::print(stderr, "sbs experiment: {} trial {} (seed {}) plotted in {} and {}\n", s, first->index,
                   first->seed, path, replay_path);
      } catch (const std::exception& e) {
        fmt::print(stderr, "sbs experiment: plot of {}: {}\n", s, e.what());
        return exit_failure;
      }
    }
  if (summary) {
    sim::write_summary_svg(summary->stream(), d,
                           fmt::format("{} - seed {}, {} trials per situation", o.rules_file, o.seed, o.trials));
    if (!commit_output("experiment", *summary)) return exit_failure;
  }
  fmt::print(stderr, "sbs experiment: {} runs in {:.1f} s wall\n",
             d.trials.size() + d.transitions.size(), wall);
  return exit_ok;
}

const command_registration experiment_command{"experiment", [](CLI::App& app, int& result) {
  auto* cmd = app.add_subcommand("experiment",
                                 "the paper's experiments: N random starts per situation, the 12 changes");
  auto o = std::make_shared<experiment_options>();
  cmd->footer(  // the page's DESCRIPTION, EXAMPLES, OUTPUT and FILES (cli/docgen.cpp)
      "Runs FILE's robots from random starts in each situation's scenario (s1.toml .. s4.toml), the paper's Table I, and with --situation all also the 12 changes of situation (s1-to-s2.toml ..), in which the world changes at 120 s and the robots must notice it. A trial succeeds when every box is at the goal within the time limit. The same seed gives the same results for any --jobs; --shard splits a batch over machines (sbs merge joins their JSON). The whole batch (30 trials each, 132 runs) takes about half a minute on two cores. docs/experiments.md.\n"
      "Examples:\n"
      "S1 only, five trials:\n"
      "  sbs experiment rules/yamada-saito.sbs --situation S1 --trials 5\n"
      "Every situation and change, with the files for analysis and a plot and replay per situation:\n"
      "  sbs experiment rules/yamada-saito.sbs --trials 10 --json all.json --csv all.csv --svg-dir plots\n"
      "Output:\n"
      "The header: the rules file, the seed, the trials and the time limit used (\"time limit 1800 s (the scenario's)\", or \"(--time)\"). Then one row per situation:\n"
      "  trials               trials run\n"
      "  success, rate        trials that brought every box to the goal in the time limit\n"
      "  95% Wilson           the rate's Wilson score interval\n"
      "  to success s         median [min - max] simulated s over the successful trials\n"
      "  in true sit.         share of robot-time spent in the scenario's own situation\n"
      "A situation no run can succeed in, because all its robots together cannot push its box (S4's one robot and heavy box, by the paper's design), gets a line under the table that says so with the forces. Then the behaviors fired per situation (and the members never selected, with their line), the lines of robots (a head pushing a box, three or more queued behind it), the runtime coverage per set (robot-cycles, states seen, cycles in which the default ran), and per change of situation the delay until each robot recognized the new one (\"*\": it already was in it).\n"
      "Files:\n"
      "--json: the whole batch (docs/experiments.md: per situation its counts, interval, times, behaviors; every trial; the changes; the physics used), which sbs merge, sbs compare, sbs lint --runs and sbs explain --runs read.\n"
      "--csv: one row per static trial (rules_hash, situation, index, seed, world, success, success_s, end_s, robot_s, true_s, true_share, the line counts, then each physics key in effect).\n"
      "--svg-dir DIR: S1.svg .. S4.svg (the first trial's paths), S1.html .. S4.html (its replay) and summary.svg (the batch's figure).");
  cmd->add_option("FILE", o->rules_file, ".sbs rules")->required();
  cmd->add_option("--situation", o->situation, "S1, S2, S3, S4 or all (all adds the 12 changes; default: all)")
      ->check(CLI::IsMember({"S1", "S2", "S3", "S4", "all"}));
  add_trials_option(cmd, o->trials, "random initial positions per situation (default and paper: 30)");
  add_seed_option(cmd, "--seed", o->seed, "base seed (default 1); trial i's seed derives from (seed, situation, i)");
  add_jobs_option(cmd, o->jobs, "parallel runs (default 0: all cores)");
  add_shard_option(cmd, o->shard_index, o->shard_count,
                   "K/N: run only every N-th run starting at K (0 <= K < N)");
  add_output_option(cmd, "--json", o->json, "write the results as JSON (mergeable with sbs merge)");
  add_output_option(cmd, "--csv", o->csv, "write one row per trial as CSV (for pandas, R: docs/experiments.md)");
  add_time_option(cmd, o->time_s, "time limit per static trial, simulated s, greater than 0 (default: the scenario's)");
  add_physics_option(cmd, o->physics);
  cmd->add_option("--scenarios", o->scenarios,
                  "folder of s1.toml .. s4-to-s3.toml, or a shipped one's name (e-puck) (default: the shipped ones)");
  cmd->add_flag("--no-coverage", o->no_coverage,
                "do not count robot-cycles per set and state (the JSON then has no 'coverage')");
  auto* svg_dir = add_output_option(cmd, "--svg-dir", o->svg_dir, "write one trajectory plot (S.svg) and one browser replay (S.html) per situation (its first trial), and the batch's figure (summary.svg)", "DIR");
  add_positive_option(cmd, "--window", o->svg_window_s,
                      "the plots draw each robot's last S seconds in full, the rest faint (default: trails fade with age)", "S")
      ->needs(svg_dir);
  register_input(cmd, "FILE", &o->rules_file, "the rule file");
  register_input(cmd, "--scenarios", &o->scenarios, "the batch", input_kind::scenario_dir);
  register_output_dir(cmd, "--svg-dir", &o->svg_dir, [o](const fs::path& name) {  // S.svg, S.html, summary.svg
    if (name == "summary.svg") return true;
    for (const char* s : {"S1", "S2", "S3", "S4"})
      if ((o->situation == "all" || o->situation == s) && (name == std::string(s) + ".svg" || name == std::string(s) + ".html"))
        return true;
    return false;
  });
  cmd->callback([&result, o, cmd] { result = refuse_overwriting_inputs(cmd) ? run_experiment_command(*o) : exit_usage; });
}};

}  // namespace

}  // namespace sbs::cli
