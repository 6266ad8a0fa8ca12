#pragma once
// Box2D 2.4.1 profiles every b2World::Step with b2Timer (gettimeofday() about a dozen times a
// step); nothing here reads that profile, and on this machine the clock reads were a third of
// the 4-robot run's time. While a box2d_clock_mute is alive on a thread, b2Timer on that thread
// reads no clock (Reset stores 0, GetMilliseconds returns 0); everywhere else (other threads,
// outside the scope) it is Box2D's own gettimeofday timer. sim/box2d_clock.cpp defines the
// b2Timer members, which interpose the library's (it calls them through its PLT).
namespace sbs::sim {

/// RAII: mutes Box2D's profiling clock on this thread for the scope (nestable).
class box2d_clock_mute {
 public:
  box2d_clock_mute();
  ~box2d_clock_mute();
  box2d_clock_mute(const box2d_clock_mute&) = delete;
  box2d_clock_mute& operator=(const box2d_clock_mute&) = delete;
};

}  // namespace sbs::sim
