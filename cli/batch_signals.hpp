#pragma once
// Ctrl-C and SIGTERM during a batch (experiment, compare, improve): the handler only raises
// the batch's stop flag (lab/batch_stop.hpp), the batch throws batch_interrupted, and the
// command returns through its usual error path, so every output_file drops its temporary
// and the exit code is the README's (1: the batch did not finish), never death by signal.
#include <csignal>
#include <string>

namespace sbs::cli {

/// Installs the handlers (and lowers the flag) for its lifetime; the old handlers come back
/// after. Create it before the outputs are opened, so no signal finds a temporary unguarded.
class batch_signal_guard {
 public:
  batch_signal_guard();
  ~batch_signal_guard();
  batch_signal_guard(const batch_signal_guard&) = delete;
  batch_signal_guard& operator=(const batch_signal_guard&) = delete;

 private:
  void (*old_int_)(int);
  void (*old_term_)(int);
};

/// Runs `cmd` with /bin/sh in a process group of its own and waits for it, like std::system,
/// but watches the stop flag: when Ctrl-C or SIGTERM raises it, the command's whole group gets
/// SIGTERM (SIGKILL after `grace_s`) and batch_interrupted is thrown. Returns the wait status,
/// -1 when the command could not be started.
int run_stoppable_command(const std::string& cmd, double grace_s = 5);

}  // namespace sbs::cli
