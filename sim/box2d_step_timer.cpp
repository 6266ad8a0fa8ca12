#include "sim/box2d_step_timer.hpp"

#include <box2d/b2_timer.h>

namespace sbs::sim {
namespace {
thread_local box2d_step_timer* step_timer = nullptr;  // experiments step worlds on several threads
}  // namespace

box2d_step_timer::box2d_step_timer() : outer_(step_timer) { step_timer = this; }
box2d_step_timer::~box2d_step_timer() { step_timer = outer_; }
box2d_step_timer* box2d_step_timer::current() { return step_timer; }

// Box2D profiles every b2World::Step (gettimeofday() about a dozen times a step); on the
// 4-robot run those clock reads were a third of the run's time.
box2d_clock_off::box2d_clock_off() : was_on_(b2Timer::IsClockEnabled()) { b2Timer::SetClockEnabled(false); }
box2d_clock_off::~box2d_clock_off() { b2Timer::SetClockEnabled(was_on_); }

}  // namespace sbs::sim
