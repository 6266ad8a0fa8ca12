// `sbs run FILE --robot DEVICE [--model M] [--baud B] [--time S] [--trace CSV] [--watch]
// [--time-scale X]`: the same controller and real-time loop as on the simulator, on a Khepera
// or an e-puck over its serial port. Every way out commands D,0,0 first and says what happened;
// errors exit non-zero.
#include <signal.h>

#include <fmt/core.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>
#include <optional>

#include "command.hpp"
#include "diagnostics_output.hpp"
#include "files.hpp"
#include "model_option.hpp"
#include "robot/serial_dialect.hpp"
#include "robot/serial_robot.hpp"
#include "run_options.hpp"
#include "runtime/realtime.hpp"
#include "runtime/rule_watcher.hpp"
#include "runtime/trace.hpp"

namespace sbs::cli {
namespace {

std::atomic<bool> g_robot_stop{false};
volatile sig_atomic_t g_robot_signal = 0;
extern "C" void on_robot_signal(int sig) {
  g_robot_signal = sig;
  g_robot_stop.store(true);
}

// Installs SIGINT/SIGTERM handlers for the run, restores the old ones after.
struct signal_scope {
  struct sigaction old_int {}, old_term {};
  signal_scope() {
    struct sigaction sa {};
    sa.sa_handler = on_robot_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
  }
  ~signal_scope() {
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
  }
};

// Says whether the motors were stopped; false if D,0,0 was not acknowledged.
bool report_motors(serial_robot& k) {
  if (!k.stopped() && !k.hung_up()) k.stop();
  if (k.stopped()) {
    fmt::print(stderr, "sbs run: motors stopped (D,0,0 acknowledged)\n");
    return true;
  }
  fmt::print(stderr, "sbs run: could not stop the motors: {}\n",
             k.last_stop_error().value_or(k.hung_up() ? "the line has hung up" : "unknown"));
  return false;
}

}  // namespace

int run_on_robot(const run_options& o) {
  g_robot_stop = false;
  g_robot_signal = 0;
  int compile_code = exit_failure;
  auto compiled = compile_and_report(o.rules_file, &compile_code);
  if (!compiled) return compile_code;
  auto rules = std::make_shared<const compiled_rules>(std::move(*compiled));
  int model_code = exit_usage;
  auto model = load_model_option("run", o.model, model_code);
  if (!model) return model_code;
  const serial_dialect dialect = model->dialect;
  const int baud = o.baud > 0 ? o.baud : model->default_baud;
  if (!dialect_baud(dialect, baud) || !supported_baud(baud)) {
    fmt::print(stderr, "sbs run: --baud {}: {} talks at {}\n", baud, facts(dialect).a_robot,
               dialect_bauds_text(dialect));
    return exit_usage;
  }
  if (std::abs(model->control_cycle_s - rules->model.params.cycle_s) > 1e-9) {
    fmt::print(stderr, "sbs run: {}: the rules' cycle is {:g} ms, the robot model's {:g} ms\n", o.rules_file,
               rules->model.params.cycle_s * 1000, model->control_cycle_s * 1000);
    return exit_failure;
  }
  const double scale = o.time_scale > 0 ? o.time_scale : 1;
  const double cycle_s = rules->model.params.cycle_s / scale;  // wall seconds

  // The same exit rule as the simulator path (cli/run.cpp): a trace that cannot be created
  // is exit 2 before the robot moves; a failed write stops the run, exit 1.
  std::unique_ptr<output_file> trace_file;
  if (!o.trace.empty() && !(trace_file = open_output("run", o.trace))) return exit_usage;
  std::optional<trace_writer> trace;
  if (trace_file) trace.emplace(trace_file->stream(), *rules);

  signal_scope signals;
  std::optional<serial_robot> k;
  try {
    serial_robot_options ko;
    ko.time_scale = scale;
    // The line's rate against the rules' cycle in robot time: with --time-scale the device is
    // an emulator's pty, whose line takes no time unless it paces itself.
    ko.light_every = recommended_light_every(baud, rules->model.params.cycle_s, dialect);
    ko.model = *model;
    k.emplace(serial_port::open(o.robot, baud, facts(dialect).stop_bits), ko);
    k->handshake();
  } catch (const port_busy_error& e) {  // another driver has the robot: leave it alone
    fmt::print(stderr, "sbs run: {}; nothing was sent\n", e.what());
    return exit_usage;
  } catch (const wrong_dialect_error& e) {
    // The wrong --model: nothing but D,0,0, which both dialects take, goes to the robot.
    fmt::print(stderr, "sbs run: {}: try --model {}\n", e.what(), to_string(e.found()));
    k->stop();
    return report_motors(*k) ? exit_usage : exit_failure;
  } catch (const robot_error& e) {
    fmt::print(stderr, "sbs run: {}\n", e.what());
    fmt::print(stderr, "sbs run: no motor command was sent\n");  // none before the handshake's end
    return exit_failure;
  }
  fmt::print(stderr,
             "sbs run: {} on {} at {} baud ({}); cycle {:.0f} ms{}, "
             "light read every {} cycle(s), reply timeout {:.0f} ms; Ctrl-C stops\n",
             facts(dialect).robot, o.robot, baud,
             dialect == serial_dialect::epuck
                 ? fmt::format("firmware \"{}\"", k->version().bios)
                 : fmt::format("BIOS {}, protocol {}", k->version().bios, k->version().protocol),
             cycle_s * 1000, scale != 1 ? fmt::format(" (time scale {})", scale) : std::string(),
             recommended_light_every(baud, rules->model.params.cycle_s, dialect), k->timeout_s() * 1000);

  controller c(rules, k->model());  // the driver's robot model (--model; a Khepera I by default)
  std::optional<rule_watcher> watcher;
  if (o.watch) watcher.emplace(o.rules_file);
  realtime_options ro;
  ro.stop = &g_robot_stop;
  ro.duration_s = o.time_s / scale;
  ro.cycle_s = cycle_s;
  auto last_poll = std::chrono::steady_clock::now();
  ro.at_boundary = [&](controller& ctl) {
    if (!watcher) return;
    auto now = std::chrono::steady_clock::now();
    if (now - last_poll < std::chrono::milliseconds(200)) return;
    last_poll = now;
    if (auto out = watcher->poll()) {
      if (out->rules) {
        ctl.set_rules(std::make_shared<const compiled_rules>(std::move(*out->rules)));
        fmt::print(stderr, "sbs run: reloaded {}\n", o.rules_file);
      } else {
        compile_and_report(o.rules_file);  // prints the diagnostics; the old rules stay
        fmt::print(stderr, "sbs run: {} has errors; keeping the rules in use\n", o.rules_file);
      }
    }
  };
  long cycles = 0;  // counted here too: a run that ends in an error returns no result
  ro.on_cycle = [&](const cycle_record& rec, const controller& ctl) {
    ++cycles;
    if (trace) trace->write("robot", rec, ctl.rules(), std::nullopt);
    if (trace_file) trace_file->check();  // output_error: the motors are stopped below
    return true;
  };

  realtime_result res;
  const auto started = std::chrono::steady_clock::now();
  std::optional<std::string> failure;
  try {
    res = run_realtime(*k, c, ro);
  } catch (const robot_error& e) {
    failure = e.what();
  } catch (const output_error& e) {
    failure = fmt::format("error: {}", e.what());
  } catch (const std::exception& e) {
    failure = fmt::format("internal error: {}", e.what());
  }
  if (trace_file && !failure) {
    try {
      trace_file->commit();
    } catch (const output_error& e) {
      failure = e.what();
    }
  }
  if (failure) res.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const auto& st = k->stats();
  if (failure) fmt::print(stderr, "sbs run: {}\n", *failure);
  else if (g_robot_signal)
    fmt::print(stderr, "sbs run: stopped by {}\n", g_robot_signal == SIGINT ? "SIGINT" : "SIGTERM");
  fmt::print(stderr,
             "sbs run: {} cycles in {:.1f} s ({} overran {:.0f} ms); {} exchanges, {} retries, "
             "{} resyncs, {} timeouts\n",
             cycles, res.elapsed_s, res.overruns, cycle_s * 1000, st.exchanges, st.retries,
             st.resyncs, st.timeouts);
  bool stopped = report_motors(*k);
  return failure || !stopped ? exit_failure : exit_ok;
}

}  // namespace sbs::cli
