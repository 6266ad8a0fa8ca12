// See sim/box2d_clock.hpp. This object is part of the link whenever world.cpp is (world.cpp
// uses box2d_clock_mute), so the executable's b2Timer members are the ones libbox2d.so binds
// to: Box2D 2.4.1 calls them through its PLT (b2World::Step, b2World::Solve, b2Island::Solve),
// so a definition in the executable interposes the library's.
#include "sim/box2d_clock.hpp"

#include <box2d/b2_timer.h>
#include <sys/time.h>

namespace sbs::sim {
namespace {
thread_local int mute_depth = 0;  // experiments step worlds on several threads
}
box2d_clock_mute::box2d_clock_mute() { ++mute_depth; }
box2d_clock_mute::~box2d_clock_mute() { --mute_depth; }
bool box2d_clock_muted() { return mute_depth > 0; }
}  // namespace sbs::sim

// Box2D's own Linux timer (b2_timer.cpp, 2.4.1), with the clock read skipped while muted.
b2Timer::b2Timer() { Reset(); }

void b2Timer::Reset() {
  if (sbs::sim::box2d_clock_muted()) {
    m_start_sec = 0;
    m_start_usec = 0;
    return;
  }
  timeval t;
  gettimeofday(&t, nullptr);
  m_start_sec = static_cast<unsigned long long>(t.tv_sec);
  m_start_usec = static_cast<unsigned long long>(t.tv_usec);
}

float b2Timer::GetMilliseconds() const {
  if (sbs::sim::box2d_clock_muted()) return 0.0f;
  timeval t;
  gettimeofday(&t, nullptr);
  const double sec = static_cast<double>(t.tv_sec) - static_cast<double>(m_start_sec);
  const double usec = static_cast<double>(t.tv_usec) - static_cast<double>(m_start_usec);
  return static_cast<float>(1000.0 * sec + 0.001 * usec);
}
