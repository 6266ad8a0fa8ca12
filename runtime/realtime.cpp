#include "realtime.hpp"

#include <chrono>
#include <thread>

namespace sbs {
namespace {
// Stops the motors however the loop ends.
struct motor_guard {
  robot& r;
  ~motor_guard() {
    try {
      r.stop();
    } catch (...) {
    }
  }
};
}  // namespace

realtime_result run_realtime(robot& r, controller& c, const realtime_options& o) {
  using clock = std::chrono::steady_clock;
  motor_guard guard{r};
  realtime_result res;
  const auto start = clock::now();
  auto next = start;
  for (;;) {
    if (o.stop && o.stop->load()) {
      res.stopped = true;
      break;
    }
    double elapsed = std::chrono::duration<double>(clock::now() - start).count();
    if (o.duration_s > 0 && elapsed >= o.duration_s) break;
    if (o.at_boundary) o.at_boundary(c);
    auto rec = run_cycle(r, c);
    ++res.cycles;
    if (o.on_cycle && !o.on_cycle(rec, c)) {
      res.stopped = true;
      break;
    }
    double cycle = o.cycle_s > 0 ? o.cycle_s : c.rules().model.params.cycle_s;
    next += std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(cycle));
    auto now = clock::now();
    if (now > next) {
      ++res.overruns;
      next = now;  // do not try to catch up: a late cycle is not made good by a short one
    } else {
      // Sleep in short slices so that the stop flag is honoured within ~20 ms.
      while (clock::now() < next) {
        if (o.stop && o.stop->load()) break;
        std::this_thread::sleep_until(std::min(next, clock::now() + std::chrono::milliseconds(20)));
      }
    }
  }
  res.elapsed_s = std::chrono::duration<double>(clock::now() - start).count();
  return res;
}

}  // namespace sbs
