#pragma once
// Box2D's step inside sim/: the wall and CPU time of b2World::Step for benchmarks (box2d_step_timer),
// and Box2D's profiling clock off while a world steps (box2d_clock_off).
#include <vector>

namespace sbs::sim {

/// RAII: while alive, the worlds stepped on this thread time each b2World::Step into it: its
/// wall time (two steady-clock reads a step) and, in one cycle of cpu_stride, the CPU time of
/// the whole process (all threads: the islands' solves may run on a pool) over the cycle's
/// steps. For benchmarks, which say so. Nestable: the innermost counts.
class box2d_step_timer {
 public:
  /// One cycle in this many reads the process's CPU clock, once before its steps and once
  /// after (a system call of about 1 us, as long as a small world's whole step: over a
  /// cycle's 8 steps it weighs less); the wall time between the steps (the robots' drives) is
  /// taken off, at its median over the sampled cycles (a preempted one is an outlier).
  static constexpr long cpu_stride = 7;
  /// Measures the CPU clock's own cost (what an empty interval reads), taken off each sample.
  box2d_step_timer();
  ~box2d_step_timer();
  box2d_step_timer(const box2d_step_timer&) = delete;
  box2d_step_timer& operator=(const box2d_step_timer&) = delete;
  /// Called before a cycle's first step.
  void start_cycle();
  /// Called after its last step.
  void stop_cycle();
  /// Called just before a b2World::Step.
  void start();
  /// Called just after it.
  void stop();
  /// Wall seconds spent in b2World::Step so far.
  double seconds() const { return wall_s_; }
  /// CPU seconds of this process (all its threads) spent in b2World::Step so far, estimated
  /// from the sampled cycles (their steps' CPU time times steps / steps sampled); 0 before
  /// the first sample.
  double cpu_seconds() const;
  /// Steps timed so far.
  long steps() const { return steps_; }
  /// This thread's innermost live timer, or null.
  static box2d_step_timer* current();

 private:
  double wall_s_ = 0;     // every step's wall time, s
  double cpu_read_s_ = 0;  // an empty interval of the CPU clock, s
  long steps_ = 0, cycles_ = 0;
  // The sampled cycles: their CPU time, steps and wall time between steps.
  double sampled_cpu_s_ = 0;
  long sampled_steps_ = 0, samples_ = 0;
  std::vector<double> between_per_step_s_;  // each sample's wall time outside its steps / its steps
  double wall0_ = 0, cpu0_ = 0, mark_ = 0, between_s_ = 0;
  long cycle_steps_ = 0;
  bool sampling_ = false;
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
