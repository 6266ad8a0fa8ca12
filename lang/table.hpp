#pragma once
// Compiled decision tables: state vector -> winning behavior, without walking any syntax.
// `sbs table` prints them; the runtime calls decide() once per robot per cycle.
#include <cstdint>
#include <utility>
#include <vector>

#include "model.hpp"

namespace sbs {

/// The decision function of one behavior set.
class decision_table {
 public:
  /// Compiles set `set` of `m`. Agrees with reference_decide() on every state vector.
  static decision_table compile(const model& m, int set);

  /// The winning behavior (index into model::behaviors) in state `s`, or -1 (the default).
  int decide(state_vector s) const noexcept {
    if (!flat_.empty()) return flat_[static_cast<size_t>(s & mask_)];
    return decide_slow(s);
  }

  int set() const { return set_; }

 private:
  int decide_slow(state_vector s) const noexcept;
  int set_ = -1;
  state_vector mask_ = 0;
  std::vector<std::int16_t> flat_;  ///< one entry per state vector, when the states are few
  /// Self-contained (no pointer into the model, which may move): members in precedence order.
  std::vector<std::pair<expr, int>> ranked_;
};

}  // namespace sbs
