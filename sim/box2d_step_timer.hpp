#pragma once
// Box2D's step inside sim/: the wall time of b2World::Step for benchmarks (box2d_step_timer),
// and Box2D's profiling clock off while a world steps (box2d_clock_off).

namespace sbs::sim {

/// RAII: while alive, the worlds stepped on this thread add the wall time of each
/// b2World::Step to it (two clock reads a step: for benchmarks, which say so). Nestable: the
/// innermost counts.
class box2d_step_timer {
 public:
  box2d_step_timer();
  ~box2d_step_timer();
  box2d_step_timer(const box2d_step_timer&) = delete;
  box2d_step_timer& operator=(const box2d_step_timer&) = delete;
  /// Seconds spent in b2World::Step so far.
  double seconds() const { return seconds_; }
  /// Adds `s` seconds of b2World::Step.
  void add(double s) { seconds_ += s; }
  /// This thread's innermost live timer, or null.
  static box2d_step_timer* current();

 private:
  double seconds_ = 0;
  box2d_step_timer* outer_;
};

/// RAII: Box2D's profiling timers read no clock on this thread for the scope (b2World's
/// profile, which nothing here reads, holds zeros); the previous setting comes back after.
class box2d_clock_off {
 public:
  box2d_clock_off();
  ~box2d_clock_off();
  box2d_clock_off(const box2d_clock_off&) = delete;
  box2d_clock_off& operator=(const box2d_clock_off&) = delete;

 private:
  bool was_on_;
};

}  // namespace sbs::sim
