#include "sim/box2d_step_timer.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>

#include <box2d/b2_timer.h>

namespace sbs::sim {
namespace {
thread_local box2d_step_timer* step_timer = nullptr;  // experiments step worlds on several threads


double wall_now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

double cpu_now() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}
}  // namespace

box2d_step_timer::box2d_step_timer() : outer_(step_timer) {
  std::vector<double> d(101);
  for (auto& x : d) {
    const double t0 = cpu_now();
    x = cpu_now() - t0;
  }
  cpu_read_s_ = median(d);
  step_timer = this;
}
box2d_step_timer::~box2d_step_timer() { step_timer = outer_; }
box2d_step_timer* box2d_step_timer::current() { return step_timer; }

void box2d_step_timer::start_cycle() {
  sampling_ = cycles_++ % cpu_stride == 0;
  if (!sampling_) return;
  between_s_ = 0;
  cycle_steps_ = 0;
  cpu0_ = cpu_now();
  mark_ = wall_now();
}

void box2d_step_timer::start() {
  wall0_ = wall_now();
  if (sampling_) between_s_ += wall0_ - mark_;
}

void box2d_step_timer::stop() {
  const double now = wall_now();
  wall_s_ += now - wall0_;
  ++steps_;
  if (sampling_) mark_ = now, ++cycle_steps_;
}

void box2d_step_timer::stop_cycle() {
  if (!sampling_) return;
  between_s_ += wall_now() - mark_;
  const double cpu = cpu_now() - cpu0_;
  sampling_ = false;
  if (cycle_steps_ == 0) return;
  sampled_cpu_s_ += cpu - cpu_read_s_;
  sampled_steps_ += cycle_steps_;
  ++samples_;
  between_per_step_s_.push_back(between_s_ / static_cast<double>(cycle_steps_));
}

double box2d_step_timer::cpu_seconds() const {
  if (samples_ == 0) return 0;
  const double in_steps = sampled_cpu_s_ - median(between_per_step_s_) * static_cast<double>(sampled_steps_);
  return std::max(0.0, in_steps) / static_cast<double>(sampled_steps_) * static_cast<double>(steps_);
}

// Box2D profiles every b2World::Step (gettimeofday() about a dozen times a step); on the
// 4-robot run those clock reads were a third of the run's time.
box2d_clock_off::box2d_clock_off() : was_on_(b2Timer::IsClockEnabled()) { b2Timer::SetClockEnabled(false); }
box2d_clock_off::~box2d_clock_off() { b2Timer::SetClockEnabled(was_on_); }

}  // namespace sbs::sim
