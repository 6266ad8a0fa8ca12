#include "batch_stop.hpp"

namespace sbs::sim {

std::atomic<bool>& batch_stop_flag() {
  static std::atomic<bool> flag{false};
  static_assert(std::atomic<bool>::is_always_lock_free);
  return flag;
}

batch_interrupted::batch_interrupted()
    : std::runtime_error("interrupted (Ctrl-C or SIGTERM) before the batch was done: no file written") {}

void throw_if_stopped() {
  if (batch_stop_flag().load()) throw batch_interrupted();
}

}  // namespace sbs::sim
