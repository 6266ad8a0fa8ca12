// See sim/box2d_clock.hpp. This object is part of the link whenever world.cpp is (world.cpp
// uses box2d_clock_mute), so the executable's gettimeofday() is the one libbox2d.so binds to.
#include "sim/box2d_clock.hpp"

#include <sys/time.h>
#include <time.h>

namespace sbs::sim {
namespace {
thread_local int mute_depth = 0;
}
box2d_clock_mute::box2d_clock_mute() { ++mute_depth; }
box2d_clock_mute::~box2d_clock_mute() { --mute_depth; }
bool box2d_clock_muted() { return mute_depth > 0; }
}  // namespace sbs::sim

extern "C" int gettimeofday(struct timeval* __restrict tv, void* __restrict /*tz*/) noexcept {
  if (sbs::sim::box2d_clock_muted()) {
    tv->tv_sec = 0;
    tv->tv_usec = 0;
    return 0;
  }
  timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  tv->tv_sec = ts.tv_sec;
  tv->tv_usec = static_cast<suseconds_t>(ts.tv_nsec / 1000);
  return 0;
}
