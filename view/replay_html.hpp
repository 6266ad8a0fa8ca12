#pragma once
// A replay of one simulated run that a browser plays: one self-contained HTML file (no
// network, no library) holding the run's poses, one per robot and box per 100 ms cycle, and
// a small player: play / pause, speed, a time slider, the boxes at the goal (and when each
// arrived), each robot coloured by its situation with the behavior that ran, boxes turning,
// the lamp and the goal wall, trails, and lines of robots (a head pushing a box, robots
// queued behind it) marked while they hold.
#include <ostream>
#include <string>
#include <vector>

#include "lang/model.hpp"

#include "sim/runner.hpp"
#include "sim/scenario.hpp"

namespace sbs::sim {

/// Writes the replay of `r` (run with run_options::keep_paths) on `s`'s table; a run that also
/// watched lines (run_options::watch_lines) has its lines marked while they hold. `title` heads
/// the page (e.g. "S3 - yamada-saito.sbs - seed 1"). About 25 bytes a body a cycle: 1800 s
/// with four robots and a box is ~2 MB.
/// `actions[b]` is the action behavior r.behavior_ids[b] runs (behavior_actions), shown beside it.
void write_replay_html(std::ostream& out, const scenario& s, const run_result& r, const std::string& title,
                       const std::vector<std::string>& actions = {});

/// The action each of `r.behavior_ids` runs in `m`, by index ("" for an id `m` lacks).
std::vector<std::string> behavior_actions(const model& m, const run_result& r);

}  // namespace sbs::sim
