#pragma once
// Cubes: conjunctions of literals over the state bits, as (mask, value) pairs. An expression
// in disjunctive normal form is a list of cubes. Used by the table compiler (a cube test is
// two instructions) and by `sbs table` to print each behavior's winning region.
#include <cstddef>
#include <optional>
#include <vector>

#include "expr.hpp"

namespace sbs {

/// The states s with (s & mask) == value: bit i of mask set = state i is a literal, and
/// bit i of value says whether the literal is positive.
struct cube {
  state_vector mask = 0;
  state_vector value = 0;
  bool contains(state_vector s) const noexcept { return (s & mask) == value; }
  bool operator==(const cube&) const = default;
};

/// `e` in disjunctive normal form (contradictory cubes dropped, duplicates removed), or
/// nullopt when that takes more than `max_cubes` cubes. An empty expression gives no cube.
std::optional<std::vector<cube>> to_cubes(const expr& e, std::size_t max_cubes = 1024);

/// The states of `a` that are not in `b`, as disjoint cubes.
std::vector<cube> subtract(const cube& a, const cube& b);

/// The states of the union of `a` that are not in `b`, as cubes; stops growing at `max`.
std::vector<cube> subtract(const std::vector<cube>& a, const cube& b, std::size_t max = 100000);

/// The same states as the union of `cubes`, as pairwise disjoint cubes.
std::vector<cube> make_disjoint(const std::vector<cube>& cubes, std::size_t max = 100000);

/// Merges cubes that differ in one literal only, until none do (a cheap simplification).
void merge_adjacent(std::vector<cube>& cubes);

}  // namespace sbs
