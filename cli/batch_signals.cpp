#include "batch_signals.hpp"

#include "lab/batch_stop.hpp"

namespace sbs::cli {
namespace {
extern "C" void raise_batch_stop(int) { sbs::sim::batch_stop_flag().store(true); }
}  // namespace

batch_signal_guard::batch_signal_guard() {
  sim::batch_stop_flag().store(false);
  old_int_ = std::signal(SIGINT, raise_batch_stop);
  old_term_ = std::signal(SIGTERM, raise_batch_stop);
}

batch_signal_guard::~batch_signal_guard() {
  std::signal(SIGINT, old_int_);
  std::signal(SIGTERM, old_term_);
}

}  // namespace sbs::cli
