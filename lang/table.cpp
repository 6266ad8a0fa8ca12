#include "table.hpp"

#include <bit>

#include "cubes.hpp"

namespace sbs {

decision_table decision_table::compile(const model& m, int set) {
  decision_table t;
  t.set_ = set;
  for (int b : m.sets[static_cast<size_t>(set)].members) {
    auto& bd = m.behaviors[static_cast<size_t>(b)];
    for (int v : bd.propositions) t.relevant_ |= state_vector{1} << v;
    if (auto cubes = to_cubes(bd.condition, 256)) {
      for (auto& c : *cubes) t.tests_.push_back({c.mask, c.value, b, -1});
    } else {
      t.tests_.push_back({0, 0, b, static_cast<int>(t.fallback_.size())});
      t.fallback_.push_back(bd.condition);
    }
  }
  const int k = std::popcount(t.relevant_);
  if (k > max_flat_states || (std::size_t{1} << k) * (t.tests_.size() + 1) > (std::size_t{1} << 28))
    return t;  // cube form

  // Flat form. When every relevant bit is below bit 16, index by the low bits directly (one
  // AND, one load; entries repeat over the irrelevant bits); else gather the relevant bits.
  const int span = 64 - std::countl_zero(t.relevant_);  // highest relevant bit + 1
  if (span <= max_flat_states) {
    t.mask_ = span == 0 ? 0 : (state_vector{1} << span) - 1;
    t.flat_.resize(std::size_t{1} << span);
    for (std::size_t i = 0; i < t.flat_.size(); ++i)
      t.flat_[i] = static_cast<std::int16_t>(t.decide_cubes(static_cast<state_vector>(i)));
    return t;
  }
  std::vector<int> bits;  // positions of the relevant bits, ascending
  for (int i = 0; i < 64; ++i)
    if ((t.relevant_ >> i) & 1u) bits.push_back(i);
  {
    for (unsigned byte = 0; byte < 8; ++byte) {
      if (((t.relevant_ >> (8 * byte)) & 0xffu) == 0) continue;
      gather_byte g;
      g.shift = 8 * byte;
      for (unsigned v = 0; v < 256; ++v) {
        std::uint16_t idx = 0;
        for (int j = 0; j < k; ++j) {
          int b = bits[static_cast<size_t>(j)];
          if (b >= static_cast<int>(8 * byte) && b < static_cast<int>(8 * byte + 8) &&
              ((v >> (b - 8 * byte)) & 1u))
            idx |= static_cast<std::uint16_t>(1u << j);
        }
        g.lut[v] = idx;
      }
      t.gather_.push_back(g);
    }
  }
  t.flat_.resize(std::size_t{1} << k);
  for (std::size_t i = 0; i < t.flat_.size(); ++i) {
    state_vector s = 0;
    for (int j = 0; j < k; ++j)
      if ((i >> j) & 1u) s |= state_vector{1} << bits[static_cast<size_t>(j)];
    t.flat_[i] = static_cast<std::int16_t>(t.decide_cubes(s));
  }
  return t;
}

int decision_table::decide_cubes(state_vector s) const noexcept {
  for (auto& x : tests_)
    if ((s & x.mask) == x.value &&
        (x.fallback < 0 || fallback_[static_cast<size_t>(x.fallback)].eval(s)))
      return x.behavior;
  return -1;
}

}  // namespace sbs
