// `sbs emulate --scenario SCEN [--model M] [--seed N] [--clock X] [--baud B] [--stop-on-eof]`:
// the simulator's robots, each behind its own pseudo-terminal that speaks the Khepera protocol
// (or the e-puck's, with --model e-puck).
// Prints one device path per robot (stdout), then serves until SIGINT/SIGTERM (also when run in
// the background, `sbs emulate ... &`, whose stdin is /dev/null); with --stop-on-eof also until
// EOF on stdin. The only place where the simulator meets the serial robot code.
#include <signal.h>
#include <unistd.h>

#include <fmt/core.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "command.hpp"
#include "files.hpp"
#include "model_option.hpp"
#include "robot/epuck_emulator.hpp"
#include "robot/khepera_emulator.hpp"
#include "number_options.hpp"
#include "robot/pty_server.hpp"
#include "robot/serial_port.hpp"
#include "runtime/serial_rates.hpp"
#include "sim/emulation.hpp"
#include "sim/world.hpp"

namespace {

std::atomic<bool> stop_requested{false};
extern "C" void on_stop_signal(int) { stop_requested = true; }

struct emulate_args {
  std::string scenario;
  std::uint64_t seed = 0;
  bool seed_given = false;
  double clock = 1;
  int baud = 0;
  /// --step, s: the emulated world's step, which becomes its robots' control cycle; nullopt:
  /// sim::default_emulated_step_s.
  std::optional<double> world_step_s;
  bool stop_on_eof = false;
  std::string model;  ///< --model NAME|FILE; "" = the scenario's robot (a Khepera)
};

int emulate(const emulate_args& a) {
  std::optional<sbs::robot_model> model;
  if (!a.model.empty()) {
    int code = sbs::cli::exit_usage;
    if (!(model = sbs::cli::load_model_option("emulate", a.model, code))) return code;
  }
  std::unique_ptr<sbs::sim::world> world;
  try {
    std::string path = sbs::cli::resolve_scenario(a.scenario);
    if (!sbs::cli::check_input_file(path)) {
      fmt::print(stderr, "{}", sbs::cli::scenario_search_note(a.scenario));
      return sbs::cli::exit_usage;
    }
    auto scen = sbs::sim::load_scenario(path);
    if (model) scen.physics.robot = *model;
    try {
      sbs::sim::step_for_emulation(scen, a.world_step_s);  // sim/emulation.hpp: finer than the cycle
    } catch (const sbs::sim::emulated_step_error& e) {
      fmt::print(stderr, "sbs emulate: error: --step {}\n", e.what());
      return sbs::cli::exit_usage;
    }
    // One pty per robot present at the start: room for them first, before the world is built.
    if (scen.robots.empty()) {
      fmt::print(stderr, "sbs emulate: {}: no robot at the start, so nothing to serve (robots its events add get "
                         "no pseudo-terminal)\n", scen.path);
      return sbs::cli::exit_failure;
    }
    try {
      sbs::reserve_ptys(scen.robots.size());
    } catch (const std::runtime_error& e) {
      fmt::print(stderr, "sbs emulate: {}: {}\n", scen.path, e.what());
      return sbs::cli::exit_failure;
    }
    world = std::make_unique<sbs::sim::world>(scen, a.seed_given ? a.seed : scen.seed);
  } catch (const std::exception& e) {
    fmt::print(stderr, "sbs emulate: {}\n", e.what());
    return sbs::cli::exit_failure;
  }
  // One pty and one emulator per robot present at the start.
  const std::size_t n = world->robot_count();
  std::vector<sbs::pty> ports;
  std::vector<std::unique_ptr<sbs::serial_emulator>> emulators;
  std::vector<sbs::pty_channel> channels;
  try {
    for (std::size_t i = 0; i < n; ++i) {
      ports.push_back(sbs::pty::open());
      const auto& m = world->model(i);  // the dialect of robot i's own model
      if (m.dialect == sbs::serial_dialect::epuck) {
        sbs::epuck_emulator::options eo;
        eo.model = m;
        emulators.push_back(std::make_unique<sbs::epuck_emulator>(world->robot(i), eo));
      } else {
        sbs::khepera_emulator::options eo;
        eo.model = m;
        emulators.push_back(std::make_unique<sbs::khepera_emulator>(world->robot(i), eo));
      }
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "sbs emulate: {}\n", e.what());
    return sbs::cli::exit_failure;
  }
  for (std::size_t i = 0; i < n; ++i) channels.push_back({&ports[i], emulators[i].get()});

  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  struct sigaction old_int {}, old_term {};
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);

  for (std::size_t i = 0; i < n; ++i) fmt::print("{}\n", ports[i].slave_path());
  std::fflush(stdout);
  for (std::size_t i = 0; i < n; ++i)
    fmt::print(stderr, "sbs emulate: {} ({}) on {}\n", world->robot_name(i), world->scene().name,
               ports[i].slave_path());

  bool goal_reported = false, time_up_reported = false;
  sbs::pty_server_options o;
  o.tick_s = world->cycle_s() / a.clock;
  o.pace_baud = a.baud;
  o.eof_fd = a.stop_on_eof ? STDIN_FILENO : -1;
  o.should_stop = [] { return stop_requested.load(); };
  o.tick = [&] {
    if (world->time_up()) {
      if (!time_up_reported)
        fmt::print(stderr, "sbs emulate: t={:.1f} s: the scenario's time limit; the world is frozen\n",
                   world->time_s());
      time_up_reported = true;
      return;
    }
    world->step();
    for (auto& ev : world->events())
      fmt::print(stderr, "sbs emulate: t={:.1f} s: {} {}\n", ev.time_s, sbs::sim::to_string(ev.action),
                 ev.target);
    if (!goal_reported && world->all_boxes_at_goal()) {
      goal_reported = true;
      fmt::print(stderr, "sbs emulate: t={:.1f} s: all boxes at the goal\n", world->time_s());
    }
  };
  int code = sbs::cli::exit_ok;
  try {
    auto stats = sbs::serve_ptys(channels, o);
    fmt::print(stderr,
               "sbs emulate: stopped ({}) at t={:.1f} s after {} world steps ({} late); "
               "{} bytes in, {} out, {} unread\n",
               stats.why == sbs::pty_server_stats::reason::eof ? "end of input" : "signal",
               world->time_s(), stats.ticks, stats.late_ticks, stats.bytes_in, stats.bytes_out,
               stats.bytes_dropped);
  } catch (const std::exception& e) {
    fmt::print(stderr, "sbs emulate: {}\n", e.what());
    code = sbs::cli::exit_failure;
  }
  for (std::size_t i = 0; i < world->robot_count(); ++i) {
    auto p = world->robot_pose(i);
    fmt::print(stderr, "sbs emulate: {} at ({:.0f}, {:.0f}) mm heading {:.0f} deg", world->robot_name(i),
               p.x_mm, p.y_mm, p.heading_deg);
    // The last speeds its driver set (D), the dialect's units: "0 0" = left stopped.
    if (i < emulators.size())
      fmt::print(stderr, ", wheels {} {} after {} commands", emulators[i]->speeds()[0], emulators[i]->speeds()[1],
                 emulators[i]->commands());
    fmt::print(stderr, "\n");
  }
  for (std::size_t j = 0; j < world->box_count(); ++j) {
    if (!world->box_present(j)) continue;
    auto p = world->box_pose(j);
    fmt::print(stderr, "sbs emulate: box {} at ({:.0f}, {:.0f}) mm{}\n", world->box_name(j), p.x_mm,
               p.y_mm, world->box_at_goal(j) ? ", at the goal" : "");
  }
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  return code;
}

const sbs::cli::command_registration emulate_command{"emulate", [](CLI::App& app, int& result) {
  auto* cmd = app.add_subcommand(
      "emulate",
      "simulate a scenario's robots behind pseudo-terminals speaking the Khepera (or e-puck) serial protocol");
  cmd->footer(  // the page's DESCRIPTION, EXAMPLES, OUTPUT and FILES (cli/docgen.cpp)
      "Serves a scenario's robots on the simulator, each behind its own pseudo-terminal that answers the Khepera's serial protocol (or the e-puck's, with --model e-puck) as the real robot would, so sbs run --robot, or any driver of one's own, can be tried without hardware. It prints one device path per robot on standard output, then serves until SIGINT or SIGTERM (so that sbs emulate ... & in a script keeps serving); on standard error it reports when all boxes reach the goal and, at the end, each robot's pose and the wheel speeds its driver left. The world advances with the wall clock times --clock; a driver must then run its cycle that much faster (sbs run --time-scale). The protocols: docs/khepera.md.\n"
      "Examples:\n"
      "S1's robot on a pseudo-terminal; a run of the paper's rules on it; then stop both:\n"
      "  sbs emulate --scenario s1 --clock 10 > ptys.txt &\n"
      "  sbs run rules/yamada-saito.sbs --robot \"$(head -n 1 ptys.txt)\" --time-scale 10 --time 20\n"
      "  kill %1\n"
      "Output:\n"
      "Standard output: one device path per robot (/dev/pts/N), in the scenario's order, flushed at once. Standard error: \"r1 (S1) on /dev/pts/N\" per robot; at the end \"stopped (signal) at t=30.4 s after 3044 world steps (0 late)\" with the bytes in and out, then each robot's position, heading and last wheel speeds (\"wheels 0 0\" = stopped) and each box's position.");
  auto args = std::make_shared<emulate_args>();
  cmd->add_option("--scenario", args->scenario, "scenario file or name (S1, s2-to-s3, e-puck/s1, ...)")
      ->required();
  cmd->add_option_function<std::string>(
         "--seed", [args](const std::string& s) { args->seed = sbs::cli::parse_seed("--seed", s), args->seed_given = true; },
         "random placement seed (default: the scenario's)")
      ->type_name("N");
  sbs::cli::add_positive_option(cmd, "--clock", args->clock,
                                "simulated seconds per wall second, greater than 0 (default 1; drivers must scale to match)",
                                "X");
  cmd->add_option("--model", args->model,
                  "the robots: a shipped model's name (khepera, e-puck) or a robot model TOML file; its "
                  "dialect is the one spoken (default: the scenario's robot, a Khepera)")
      ->type_name("NAME|FILE");
  cmd->add_option("--baud", args->baud,
                  "hold replies back by the line time at this rate (a pty ignores baud; "
                  "default 0 = answer at once)")
      ->check(CLI::IsMember([] {
        std::vector<int> rates{0};  // 0: no pacing
        for (const int b : sbs::every_dialect_baud()) rates.push_back(b);
        return rates;
      }()));
  cmd->add_option_function<std::string>(
         "--step", [args](const std::string& ms) { args->world_step_s = sbs::cli::parse_positive("--step", ms) / 1000; },
         "world step, simulated ms (default 10; at most the scenario's control cycle, at least physics.step_s's "
         "minimum)")
      ->type_name("MS");
  cmd->add_flag("--stop-on-eof", args->stop_on_eof,
                "also stop at end of input on stdin (default: serve until SIGINT/SIGTERM, so that "
                "`sbs emulate ... &` keeps serving)");
  cmd->callback([args, &result] { result = emulate(*args); });
}};

}  // namespace
