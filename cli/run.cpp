// `sbs run FILE --scenario SCEN [--seed N] [--time S] [--trace CSV] [--svg SVG [--window S]] [--html HTML] [--watch]`:
// the rules on the simulator; `sbs run FILE --robot DEVICE [--model M] [--baud B]`: on a real Khepera or e-puck.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <fstream>
#include <memory>
#include <optional>
#include <thread>

#include <fmt/core.h>

#include "command.hpp"
#include "diagnostics_output.hpp"
#include "files.hpp"
#include "overwrite_guard.hpp"
#include "number_options.hpp"
#include "physics_option.hpp"
#include "lang/compile.hpp"
#include "lang/diagnostic_printer.hpp"
#include "run_options.hpp"
#include "run_summary.hpp"
#include "runtime/rule_watcher.hpp"
#include "runtime/serial_rates.hpp"
#include "studio/session.hpp"
#include "runtime/trace.hpp"
#include "sim/runner.hpp"
#include "sim/scenario.hpp"
#include "view/replay_html.hpp"
#include "view/trajectory_svg.hpp"

namespace sbs::cli {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

// The source lines come from the text that was compiled, not from reading the file again:
// under --watch it may have changed in between.
void print_diagnostics(const compile_output& out) {
  fmt::print(stderr, "{}", format_diagnostics(out.diagnostics, out.source));
}

int run_on_simulator(const run_options& o) {
  int compile_code = exit_failure;
  auto compiled = compile_and_report(o.rules_file, &compile_code);
  if (!compiled) return compile_code;
  auto rules = std::make_shared<const compiled_rules>(std::move(*compiled));

  std::string scenario_path = resolve_scenario(o.scenario);
  if (!check_input_file(scenario_path)) {
    fmt::print(stderr, "{}", scenario_search_note(o.scenario));
    return exit_usage;
  }
  if (!physics_fits("run", {scenario_path}, o.physics, *rules)) return exit_usage;
  sim::scenario scen;
  try {
    scen = sim::load_scenario(scenario_path);
    sim::apply_physics_overrides(scen, o.physics);
  } catch (const sim::scenario_unreadable& e) {
    fmt::print(stderr, "{}\n", e.what());
    return exit_usage;
  } catch (const std::exception& e) {
    fmt::print(stderr, "{}\n", e.what());
    return exit_failure;
  }
  std::uint64_t seed = o.seed.value_or(scen.seed);

  // Every output is opened before the run (a bad path is refused before a long run) and
  // committed after it; a failed write is exit 1 (docs/commands.md: the run failed), a path that cannot
  // be created exit 2 (usage), on both paths.
  std::unique_ptr<output_file> trace_file, svg_file, html_file;
  if (!o.trace.empty() && !(trace_file = open_output("run", o.trace))) return exit_usage;
  if (!o.svg.empty() && !(svg_file = open_output("run", o.svg))) return exit_usage;
  if (!o.replay.empty() && !(html_file = open_output("run", o.replay))) return exit_usage;
  std::optional<trace_writer> trace;
  if (trace_file) trace.emplace(trace_file->stream(), *rules);
  if (scen.boxes.empty()) {
    bool box_added = false;
    for (auto& e : scen.events) box_added |= e.action == sim::event_action::add_box;
    if (!box_added) fmt::print(stderr, "sbs run: note: scenario {} has no boxes\n", scen.name);
  }

  g_stop.store(false);
  auto old_int = std::signal(SIGINT, on_signal);
  auto old_term = std::signal(SIGTERM, on_signal);

  sim::run_options ro;
  ro.time_limit_s = o.time_s;
  ro.keep_paths = !o.svg.empty() || !o.replay.empty();
  ro.watch_lines = ro.keep_paths;  // the replay marks lines; a run without pictures needs not look
  ro.stop = &g_stop;
  ro.threads = o.jobs > 0 ? static_cast<int>(o.jobs) : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (trace)
    ro.on_cycle = [&](const sim::cycle_view& v) {
      trace->write(v.name, v.record, v.ctl.rules(),
                   trace_pose{v.where.x_mm, v.where.y_mm, v.where.heading_deg});
      trace_file->check();  // a full disk stops the run at once (output_error)
    };
  // --watch: poll the file every ~0.2 s of wall time; the simulation is paced in real time so
  // that a researcher can watch it (the trace is flushed every cycle, to
  // its temporary `.tmp-XXXXXX` beside it: the file appears under its name at the end).
  std::optional<rule_watcher> watcher;
  auto wall_start = std::chrono::steady_clock::now();
  auto last_poll = wall_start;
  if (o.watch) {
    watcher.emplace(o.rules_file);
    ro.reload = [&]() -> std::shared_ptr<const compiled_rules> {
      auto now = std::chrono::steady_clock::now();
      if (now - last_poll < std::chrono::milliseconds(200)) return nullptr;
      last_poll = now;
      auto r = watcher->poll();
      if (!r) return nullptr;
      print_diagnostics(*r);
      if (!r->rules) {
        fmt::print(stderr, "sbs run: {} has errors; still running the previous rules\n", o.rules_file);
        return nullptr;
      }
      fmt::print(stderr, "sbs run: reloaded {}\n", o.rules_file);
      return std::make_shared<const compiled_rules>(std::move(*r->rules));
    };
    ro.after_step = [&](double t) {
      if (trace) trace_file->flush();
      std::this_thread::sleep_until(wall_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                     std::chrono::duration<double>(t)));
      return true;
    };
  }

  sim::run_result res;
  int code = exit_ok;
  try {
    res = sim::run_scenario(rules, scen, seed, ro);
  } catch (const std::exception& e) {
    fmt::print(stderr, "sbs run: error: {}\n", e.what());
    code = exit_failure;
  }
  std::signal(SIGINT, old_int);
  std::signal(SIGTERM, old_term);
  if (code != exit_ok) return code;
  if (trace_file && !commit_output("run", *trace_file)) return exit_failure;

  const std::string caption = sim::run_caption(scen.name, o.rules_file, seed);
  if (svg_file) {
    sim::write_trajectory_svg(svg_file->stream(), scen, res, {o.svg_window_s, caption});
    if (!commit_output("run", *svg_file)) return exit_failure;
  }
  if (html_file) {
    sim::write_replay_html(html_file->stream(), scen, res, caption, sim::behavior_actions(rules->model, res));
    if (!commit_output("run", *html_file)) return exit_failure;
  }

  fmt::print("{}", run_summary(scen.name, seed, res, o.verbose));
  // Ctrl-C or SIGTERM is the user's way to end a run, not a failure: exit 0 on both paths
  // (docs/commands.md, "Exit codes"); the summary above says "(interrupted)".
  if (res.interrupted) return exit_ok;
  return res.success ? exit_ok : exit_failure;
}

const command_registration run_command{"run", [](CLI::App& app, int& result) {
  auto* cmd = app.add_subcommand("run", "run the rules on the simulator (--scenario) or on a Khepera or an e-puck (--robot)");
  auto o = std::make_shared<run_options>();
  // Only when asked for (--help, the man page): listing reads every scenario file.
  // The page's DESCRIPTION (with the shipped scenarios), EXAMPLES, OUTPUT and FILES (cli/docgen.cpp).
  cmd->footer([] {
    std::string names;
    for (const auto& e : studio::list_scenarios(find_scenario_dir(""))) names += (names.empty() ? "" : " ") + e.name;
    return std::string(
               "Runs FILE's robots once. With --scenario, on the simulator: the scenario (a TOML file or a shipped name) places the robots and boxes (from its seed, or --seed) and the run ends when every box is at the goal wall or the time limit passes; the same seed gives the same run for any --jobs. With --robot, on a real Khepera or e-puck over its serial port (or one sbs emulate serves): the rules decide every 100 ms cycle until --time or Ctrl-C, and the motors are stopped on every way out. --watch reloads FILE when it is saved. How a cycle goes: docs/runtime.md; the world: docs/simulator.md; the robots: docs/khepera.md.") +
           "\n\nThe shipped scenarios (--scenario NAME): " + (names.empty() ? std::string("none found") : names) + ".\n" +
           "Examples:\n"
           "One run of S1 (seed 3: the box reaches the goal), with a replay to open in a browser:\n"
           "  sbs run rules/yamada-saito.sbs --scenario s1 --seed 3 --html s1.html\n"
           "Four robots and a heavy box, traced cycle by cycle and plotted:\n"
           "  sbs run rules/steady-push.sbs --scenario s3 --trace s3.csv --svg s3.svg\n"
           "On an emulated Khepera, ten times faster than real time, for 20 s of robot time:\n"
           "  sbs emulate --scenario s1 --clock 10 > ptys.txt &\n"
           "  sbs run rules/yamada-saito.sbs --robot \"$(head -n 1 ptys.txt)\" --time-scale 10 --time 20\n"
           "  kill %1\n"
           "Output:\n"
           "On the simulator: \"scenario S1 seed 3: 1 of 1 boxes at the goal after 166.1 s (task done)\" (or \"time up\"), then per robot (every robot up to 8, or with --verbose) the situations it recognized and when (\"r1: S4 at 2.5 s -> S1 at 163.1 s\"), its share of time in each, and in a swarm the cycles near another robot, those with its wheels still, and its recognizer's pause cycles. Exit 0 when every box reached the goal (or the run was stopped by Ctrl-C), 1 when the time ran out. On a robot: the connection, then cycles, exchanges, retries and timeouts, and the motors' stop.\n"
           "Files:\n"
           "--trace: CSV, one row per robot per cycle: time (s), robot, x, y (mm), heading (deg), situation, behavior (B-n, default or pause), action, M and T (0/1, the recognizer's), one 0/1 column per declared state, selected (1 in the cycle the behavior was chosen), pause, command_left_mm_s and command_right_mm_s (docs/runtime.md).\n"
           "--svg: the robots' paths on the table, boxes and goal, with a timeline of each robot's situation.\n"
           "--html: one self-contained page that replays the run.";
  });
  cmd->add_option("FILE", o->rules_file, ".sbs rules")->required();
  auto* scen = cmd->add_option("--scenario", o->scenario, "scenario TOML file, or a shipped one's name (S1, s2-to-s3, e-puck/s1, ...); no default: give --scenario or --robot");
  auto* robot = cmd->add_option("--robot", o->robot, "serial device of a Khepera or an e-puck (no default: give --scenario or --robot)");
  register_input(cmd, "FILE", &o->rules_file, "the rule file");
  register_input(cmd, "--scenario", &o->scenario, "the scenario", input_kind::scenario);
  register_input(cmd, "--model", &o->model, "the robot model", input_kind::robot_model);
  scen->excludes(robot);
  add_seed_option(cmd, "--seed", o->seed, "random seed, 0 to 2^64-1 (default: the scenario's)");
  add_time_option(cmd, o->time_s,
                  "run length, s, greater than 0 (default: the scenario's limit; on a robot until Ctrl-C)");
  add_output_option(cmd, "--trace", o->trace, "write a CSV trace, one row per robot per cycle");
  auto* svg = add_output_option(cmd, "--svg", o->svg, "write a trajectory plot with a situation timeline")->needs(scen);
  add_positive_option(cmd, "--window", o->svg_window_s,
                      "the plot draws each robot's last S seconds in full, the rest faint (default: trails fade with age)", "S")
      ->needs(svg);
  add_output_option(cmd, "--html", o->replay, "write a replay of the run that a browser plays (one HTML file)")->needs(scen);
  cmd->add_option("--baud", o->baud,
                  fmt::format("serial speed (default: the model's; Khepera {}, e-puck {})",
                              sbs::dialect_bauds_text(sbs::serial_dialect::khepera),
                              sbs::dialect_bauds_text(sbs::serial_dialect::epuck)))
      ->check(CLI::IsMember(sbs::every_dialect_baud()))
      ->needs(robot);
  cmd->add_option("--model", o->model,
                  "the robot: a shipped model's name (khepera, e-puck) or a robot model TOML file (default khepera)")
      ->type_name("NAME|FILE")
      ->needs(robot);
  cmd->add_flag("--watch", o->watch, "reload FILE when it changes (paced in real time)");
  cmd->add_flag("--verbose", o->verbose,
                fmt::format("the summary has one block per robot (given without it up to {} robots)", per_robot_summary_max))
      ->needs(scen);
  add_jobs_option(cmd, o->jobs,
                  "threads for the robots' sensors and controllers (default 0: all cores; the same run for any N)")
      ->needs(scen);
  add_physics_option(cmd, o->physics)->needs(scen);
  add_positive_option(cmd, "--time-scale", o->time_scale,
                      "robot time runs this many times faster than the wall clock (emulated robots; default 1)", "X")
      ->needs(robot);
  cmd->callback([&result, o, cmd] {
    if (!refuse_overwriting_inputs(cmd)) {
      result = exit_usage;
      return;
    }
    if (!o->robot.empty()) {
      result = run_on_robot(*o);
      return;
    }
    if (o->scenario.empty()) {
      fmt::print(stderr, "sbs run: give --scenario SCEN or --robot DEVICE\n");
      result = exit_usage;
      return;
    }
    result = run_on_simulator(*o);
  });
}};

}  // namespace
}  // namespace sbs::cli
