#pragma once
// Compiled decision tables: state vector -> winning behavior, without walking any syntax.
// `sbs table` prints them; the runtime calls decide() once per robot per cycle.
//
// Two forms, chosen per set at compile time:
// - flat: when the set's behaviors mention at most `max_flat_states` states: an array
//   indexed by the low bits directly when all of them lie below bit 16 (one AND, one load),
//   else by the relevant bits gathered into an index with per-byte look-up tables.
// - cubes: every member's condition in disjunctive normal form, in precedence order; the
//   first cube with (s & mask) == value gives the winner. Conditions whose normal form would
//   be too large keep their expression and are evaluated (rare: hand-written files are small).
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "model.hpp"

namespace sbs {

/// The decision function of one behavior set. Self-contained: holds no pointer into the model.
class decision_table {
 public:
  /// Relevant states up to which the flat form is used (2^16 entries of 2 bytes = 128 KiB).
  static constexpr int max_flat_states = 16;

  /// Compiles set `set` of `m`. Agrees with reference_decide() on every state vector.
  static decision_table compile(const model& m, int set);

  /// The winning behavior (index into model::behaviors) in state `s`, or -1 (the default).
  int decide(state_vector s) const noexcept {
    if (!flat_.empty()) {
      std::size_t i;
      if (gather_.empty()) {
        i = static_cast<std::size_t>(s & mask_);
      } else {
        i = 0;
        for (auto& g : gather_) i |= g.lut[(s >> g.shift) & 0xffu];
      }
      return flat_[i];
    }
    return decide_cubes(s);
  }

  int set() const { return set_; }
  /// "flat" or "cubes".
  const char* form() const { return flat_.empty() ? "cubes" : "flat"; }
  /// Entries of the flat array, or cube tests of the cube list.
  std::size_t size() const { return flat_.empty() ? tests_.size() : flat_.size(); }
  /// Flat form indexed through the per-byte gather tables (relevant bits above bit 15).
  bool gathered() const { return !gather_.empty(); }
  /// The states (bits) the set's behaviors mention.
  state_vector relevant() const { return relevant_; }

 private:
  struct gather_byte {
    unsigned shift = 0;                     ///< 8 * byte index
    std::array<std::uint16_t, 256> lut{};   ///< byte value -> its relevant bits, compacted
  };
  struct test {
    state_vector mask = 0, value = 0;
    int behavior = -1;
    int fallback = -1;  ///< index into fallback_: evaluate that expression too
  };
  int decide_cubes(state_vector s) const noexcept;

  int set_ = -1;
  state_vector relevant_ = 0;
  state_vector mask_ = 0;
  std::vector<gather_byte> gather_;
  std::vector<std::int16_t> flat_;
  std::vector<test> tests_;   ///< cube form, in precedence order
  std::vector<expr> fallback_;
};

}  // namespace sbs
