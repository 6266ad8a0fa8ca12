// `sbs studio FILE [--scenario SCEN] [--seed N] [--host H] [--port P] [--speed X]`: the live
// page (docs/studio.md). Wiring only: the run and the server are studio/'s.
#include <atomic>
#include <charconv>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <thread>

#include <fmt/core.h>

#include "command.hpp"
#include "files.hpp"
#include "number_options.hpp"
#include "physics_option.hpp"
#include "lang/compile.hpp"
#include "studio/save_watcher.hpp"
#include "studio/server.hpp"
#include "studio/session.hpp"

namespace sbs::cli {
namespace {
namespace fs = std::filesystem;

std::atomic<bool> g_stop{false};
extern "C" void on_studio_signal(int) { g_stop.store(true); }

/// --speed: a number the studio runs at (studio/session.hpp), else a usage error naming it.
double parse_speed(const std::string& text) {
  double v = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc{} || end != text.data() + text.size() || text.empty() || !studio::speed_allowed(v))
    throw CLI::ValidationError("--speed", fmt::format("must be {}, got '{}'", studio::speed_range_text(), text));
  return v;
}

struct studio_args {
  std::string file, scenario = "s3", host = "127.0.0.1";
  std::optional<std::uint64_t> seed;
  int port = 8765;
  double speed = 1;
  std::vector<sim::physics_override> physics;
};

int run(const studio_args& a) {
  if (auto why = studio::host_refusal(a.host); !why.empty()) {  // usage, before any work
    fmt::print(stderr, "sbs studio: --host: {}\n", why);
    return exit_usage;
  }
  if (!check_input_file(a.file)) return exit_usage;
  if (!studio::stat_signature(a.file).regular) {  // a FIFO cannot be watched, and would block
    fmt::print(stderr, "{}: error: cannot read `{}`: not a regular file [file]\n", a.file, a.file);
    return exit_usage;
  }
  studio::session_options so;
  so.rules_file = a.file;
  so.scenarios = studio::list_scenarios(find_scenario_dir(""));
  so.scenario = resolve_scenario(a.scenario);  // a file, else a name ("s3", "eight-robots/s2"), as run takes it
  if (!fs::is_regular_file(so.scenario)) {
    fmt::print(stderr, "sbs studio: --scenario: no scenario file or shipped scenario '{}'\n{}", a.scenario,
               scenario_search_note(a.scenario));
    return exit_usage;
  }
  if (auto quiet = compile_file(a.file); quiet.rules && !physics_fits("studio", {so.scenario}, a.physics, *quiet.rules))
    return exit_usage;  // the session reports the file's own errors
  so.seed = a.seed;
  so.speed = a.speed;
  so.physics = a.physics;
  so.wait_for_page = true;  // a page opened late still sees the run from 0 s
  so.log = [](const std::string& line) { fmt::print(stderr, "sbs studio: {}\n", line); };
  std::unique_ptr<studio::session> session;
  try {
    session = std::make_unique<studio::session>(so);
  } catch (const studio::session_error& e) {
    // Diagnostics come with their line ends, a scenario's error without one.
    const std::string what = e.what();
    fmt::print(stderr, "{}{}", what, !what.empty() && what.back() == '\n' ? "" : "\n");
    return exit_failure;
  }
  studio::server_options wo;
  wo.host = a.host;
  wo.port = a.port;
  studio::server http(*session, wo);
  try {
    http.start();
  } catch (const std::exception& e) {
    fmt::print(stderr, "sbs studio: --host/--port: {}\n", e.what());
    return exit_usage;
  }
  session->start();
  g_stop = false;
  auto old_int = std::signal(SIGINT, on_studio_signal);
  auto old_term = std::signal(SIGTERM, on_studio_signal);
  fmt::print("{}\n", http.url());
  std::fflush(stdout);
  fmt::print(stderr, "sbs studio: {} on {}; the run starts when the page opens; Ctrl-C stops\n", a.file, session->latest()->data().scenario.empty()
                                                                        ? so.scenario : session->latest()->data().scenario);
  while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  // A signal always ends the process: should a thread not stop (it never should), exit anyway.
  std::thread([] {
    std::this_thread::sleep_for(std::chrono::seconds(10));
    fmt::print(stderr, "sbs studio: stopping took more than 10 s; exiting\n");
    std::_Exit(exit_ok);
  }).detach();
  http.stop();
  session->stop();
  std::signal(SIGINT, old_int);
  std::signal(SIGTERM, old_term);
  return exit_ok;
}

const command_registration studio_command{"studio", [](CLI::App& app, int& result) {
  auto* cmd = app.add_subcommand("studio", "the live page: the run as it happens, hot reload, explain per robot");
  cmd->footer(  // the page's DESCRIPTION, EXAMPLES, OUTPUT and FILES (cli/docgen.cpp)
      "Serves a page at the address it prints: the scenario's run as it happens, the robots with their situation and behavior, a robot's sensors and the ranking of its set when clicked. Saving FILE reloads the rules into the running robots (a file with errors is refused and the robots keep the old rules; the page says why); the page restarts, pauses, changes speed, scenario and seed. The first run waits at 0 s until a page opens. It listens on loopback only and refuses other hosts and origins. Ctrl-C or SIGTERM stops it (exit 0). docs/studio.md.\n"
      "Examples:\n"
      "S3's four robots at real speed (open the address it prints in a browser):\n"
      "  sbs studio rules/yamada-saito.sbs --scenario s3 --port 0 &\n"
      "  kill %1\n"
      "Output:\n"
      "Standard output: the page's address, http://127.0.0.1:PORT/. Standard error: the rules file and scenario served, then a line per reload (accepted, or refused with its diagnostics) and per save from the page.");
  auto a = std::make_shared<studio_args>();
  cmd->add_option("FILE", a->file, ".sbs rules (watched: saving reloads them)")->required();
  cmd->add_option("--scenario", a->scenario, "scenario TOML file or shipped name (default s3)");
  add_seed_option(cmd, "--seed", a->seed, "random seed, 0 to 2^64-1 (default: the scenario's)");
  add_physics_option(cmd, a->physics);
  cmd->add_option("--host", a->host, "loopback address to listen on: 127.0.0.1 (default), ::1 or localhost")
      ->check([](const std::string& h) { return h.empty() ? std::string("must name an address, e.g. 127.0.0.1") : std::string(); });
  cmd->add_option("--port", a->port, "port (default 8765; 0 = any free port)")->check(CLI::Range(0, 65535));
  cmd->add_option_function<std::string>(
         "--speed", [a](const std::string& s) { a->speed = parse_speed(s); },
         fmt::format("simulated seconds per second, {} (default 1)", studio::speed_range_text()))
      ->type_name("X");
  cmd->callback([&result, a] { result = run(*a); });
}};

}  // namespace
}  // namespace sbs::cli
