#include "recognizer.hpp"

namespace sbs {

void recognizer::reset(const model& m, double t_s) {
  s_ = {};
  if (m.initial_situation < 0) return;
  const auto& c = m.situations[static_cast<size_t>(m.initial_situation)].condition;
  // The first (M, T) the initial situation covers, the most ignorant first.
  for (state_vector v : {0u, 2u, 1u, 3u})
    if (c.eval(v)) {
      s_.M = v & 1u;
      s_.T = v & 2u;
      break;
    }
  if (s_.M) s_.last_M_s = t_s;
}

recognizer_events recognizer::update(const recognizer_params& p, const percept_result& r,
                                     double t_s, double mm_per_pulse) {
  recognizer_events e;
  // M: a reading changed while our wheels were still (percepts saw a robot appear, or a
  // shadow cross the lamp). not-M: t_M without that since M was last set.
  if (r.robot_appeared || r.light_changed) {
    e.M_set = true;
    s_.M = true;
    s_.last_M_s = t_s;
  } else if (s_.M && t_s - s_.last_M_s >= p.t_M_s - 1e-9) {
    s_.M = false;
    e.M_expired = true;
  }

  // T: an unbroken forward contact during which both wheels advance, for push-cycles cycles
  // and more wheel travel than the gap an object within the threshold can have had: a wall
  // being approached stops the wheels before that, a robot passing by leaves before that.
  bool contact = r.forward_max >= p.object_threshold;
  // A push shows on every straight-ahead sensor; a wall slid along at a slant does not
  // (docs/runtime.md).
  bool pushing_contact = r.front_min >= p.object_threshold;
  bool advancing = r.has_previous && r.encoder_delta[0] >= p.stall_threshold &&
                   r.encoder_delta[1] >= p.stall_threshold;
  if (pushing_contact && advancing) {
    // The travel of the cycle in which the contact began was made before it was seen: the
    // object may still have been ~20 mm away then. Count from the next cycle on.
    if (s_.push_count > 0) s_.push_travel_mm += 0.5 * (r.encoder_delta[0] + r.encoder_delta[1]) * mm_per_pulse;
    ++s_.push_count;
  } else {
    s_.push_count = 0;
    s_.push_travel_mm = 0;
  }
  if (s_.push_count >= p.push_cycles && s_.push_travel_mm > p.push_travel_mm) {
    if (!s_.T) e.push_seen = true;
    s_.T = true;
    s_.collisions = 0;
  }

  // not-T: t_T collisions in a row (stalls with an object in front) without a push between.
  bool colliding = contact && r.stalled;
  if (colliding && !s_.in_collision) {
    e.collision = true;
    ++s_.collisions;
    if (s_.T && s_.collisions >= p.t_T) {
      s_.T = false;
      e.T_cleared = true;
    }
    if (s_.collisions >= p.t_T) s_.collisions = 0;
  }
  s_.in_collision = colliding;
  return e;
}

}  // namespace sbs
