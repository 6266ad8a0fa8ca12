#pragma once
// Running one controller on one robot in real time (a serial Khepera, or a simulated robot a
// researcher watches): a fixed cycle on a monotonic clock, a stop flag, a per-cycle hook for
// the trace and for hot reload. The motors are stopped on every way out.
#include <atomic>
#include <functional>

#include "runtime/controller.hpp"
#include "runtime/robot.hpp"

namespace sbs {

struct realtime_options {
  /// Stop after this long, s; 0 = until `stop` is set (or the hook says so).
  double duration_s = 0;
  /// Set by a signal handler (SIGINT/SIGTERM) or another thread; checked every cycle.
  const std::atomic<bool>* stop = nullptr;
  /// After each cycle (the command already sent): write the trace. Return false to end the run.
  std::function<bool(const cycle_record&, const controller&)> on_cycle;
  /// At each cycle boundary, before the sensors are read: the place to swap rules
  /// (controller::set_rules) without tearing a cycle.
  std::function<void(controller&)> at_boundary;
  /// Cycle length, s; 0 = the rules' recognizer cycle (paper: 0.1 s).
  double cycle_s = 0;
};

/// How the run went.
struct realtime_result {
  long cycles = 0;     ///< cycles run
  long overruns = 0;   ///< cycles that took longer than the cycle length (the link was slow)
  double elapsed_s = 0;
  bool stopped = false;  ///< ended by the stop flag or the hook, not by duration
};

/// Runs `c` on `r` until the duration passes, the stop flag is set or on_cycle returns false.
/// Exceptions (robot_error) propagate after the motors have been stopped.
realtime_result run_realtime(robot& r, controller& c, const realtime_options& o);

}  // namespace sbs
