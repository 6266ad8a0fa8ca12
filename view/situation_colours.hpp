#pragma once
// One colour per situation index, the paper's four first: the SVG plot and its timeline use
// these (view/replay_player.js holds the same list for the browser).
#include <cstddef>

namespace sbs::sim {

/// The colour of situation `i` (index into run_result::situation_names), "#rrggbb"; black for
/// -1 (no situation: the situations do not cover M, T).
inline const char* situation_colour(int i) {
  static const char* c[] = {"#1f77b4", "#2ca02c", "#d62728", "#7f7f7f", "#9467bd", "#8c564b"};
  return i < 0 ? "#000000" : c[static_cast<std::size_t>(i) % 6];
}

}  // namespace sbs::sim
