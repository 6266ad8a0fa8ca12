#pragma once
// Stage 2 of a control cycle: the situation recognizer of the paper's section II-E. From the
// percepts of each cycle it keeps M (another robot exists) and T (the task is easy: a box this
// robot can push alone was found) and so the situation. Procedural, not rules, as in the paper.
#include "lang/model.hpp"
#include "runtime/percepts.hpp"

namespace sbs {

/// The recognizer's memory. Plain data, so a hot reload keeps it as it is.
struct recognizer_state {
  bool M = false;
  bool T = false;
  double last_M_s = -1e300;   ///< time M was last confirmed (a robot seen appearing), s
  int push_count = 0;         ///< cycles of the current unbroken push (forward contact, wheels turning)
  double push_travel_mm = 0;  ///< wheel travel during the current unbroken push, mm
  int collisions = 0;         ///< collisions in a row with objects that did not move
  bool in_collision = false;  ///< stalled against a forward object last cycle (one collision
                              ///< lasts as long as the stall)
};

/// What changed in one update, for traces and tests.
struct recognizer_events {
  bool M_set = false;        ///< a robot appeared: M true (again)
  bool M_expired = false;    ///< t_M passed without one: M false
  bool push_seen = false;    ///< a push with turning wheels: T true
  bool collision = false;    ///< a new collision with an unmoved object began
  bool T_cleared = false;    ///< t_T collisions in a row: T false
};

class recognizer {
 public:
  /// Starts in `initial_situation` of `m` (the paper: S4 = not M, not T) at time `t_s`.
  void reset(const model& m, double t_s);

  /// One cycle. `mm_per_pulse` converts encoder pulses to wheel travel (Khepera: 0.08).
  recognizer_events update(const recognizer_params& p, const percept_result& r, double t_s,
                           double mm_per_pulse);

  const recognizer_state& state() const { return s_; }
  bool M() const { return s_.M; }
  bool T() const { return s_.T; }

 private:
  recognizer_state s_;
};

}  // namespace sbs
