#pragma once
// A batch stopped by the user (Ctrl-C, SIGTERM): the command's signal handler raises the flag;
// parallel_for then starts no further job, every run in progress ends at its next cycle, and
// the batch throws batch_interrupted. Part of a batch is never reported as the whole of it.
#include <atomic>
#include <stdexcept>

namespace sbs::sim {

/// The process's one stop flag (lock-free, so a signal handler may set it).
std::atomic<bool>& batch_stop_flag();

/// Thrown by a batch that the stop flag ended before its last run.
class batch_interrupted : public std::runtime_error {
 public:
  batch_interrupted();
};

/// Throws batch_interrupted when the flag is up.
void throw_if_stopped();

}  // namespace sbs::sim
