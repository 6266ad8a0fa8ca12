#include "table.hpp"

#include "reference.hpp"

namespace sbs {

// First version: a flat array over all 2^n state vectors for n <= 20 states (the paper has 16:
// 64 Ki entries of 2 bytes). Larger files fall back to the reference walk until a compiled
// form for them exists.
decision_table decision_table::compile(const model& m, int set) {
  decision_table t;
  t.set_ = set;
  for (int b : m.sets[static_cast<size_t>(set)].members)
    t.ranked_.emplace_back(m.behaviors[static_cast<size_t>(b)].condition, b);
  const size_t n = m.states.size();
  if (n <= 20) {
    t.mask_ = (state_vector{1} << n) - 1;
    t.flat_.resize(size_t{1} << n);
    for (state_vector s = 0; s <= t.mask_; ++s)
      t.flat_[static_cast<size_t>(s)] = static_cast<std::int16_t>(reference_decide(m, set, s));
  }
  return t;
}

// members are already in precedence order, so the first that applies wins.
int decision_table::decide_slow(state_vector s) const noexcept {
  for (auto& [condition, b] : ranked_)
    if (condition.eval(s)) return b;
  return -1;
}

}  // namespace sbs
