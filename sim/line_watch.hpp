#pragma once
// Line events over a run: a line (sim/line_finder.hpp) at a box is one event from its onset
// while it holds, counted once it has held line_spec::min_hold_s; gaps up to break_s do not end
// it. It is followed by a side-push when a robot that was in it selects the side-push action
// while it holds or within side_push_within_s after it ended. Fed once a cycle boundary, in the
// run's serial part, so that the counts are the same for any thread count.
#include <cstddef>
#include <map>
#include <set>
#include <vector>

#include "sim/line_finder.hpp"
#include "sim/scenario.hpp"

namespace sbs::sim {

/// One counted line.
struct line_event {
  std::size_t box = 0;              ///< the box its head pushed
  double start_s = 0;               ///< the first boundary it was seen at, simulated s
  double end_s = 0;                 ///< the last, s
  bool side_push = false;           ///< a side-push followed it
  std::vector<std::size_t> robots;  ///< every robot that was in it, by index
};

/// The lines of one cycle boundary that belong to a counted line (what a replay draws).
struct line_frame {
  double time_s = 0;                ///< the boundary, simulated s
  std::vector<line_chain> chains;
};

/// The counter.
class line_watch {
 public:
  explicit line_watch(const line_spec& spec);

  /// The boundary at `time_s` (increasing): the lines found there, and the robots that selected
  /// the side-push action in the cycle that ended there (robot indices).
  void update(double time_s, const std::vector<line_chain>& found, const std::vector<std::size_t>& side_pushers);
  /// The run ended: every open line closes where it was last seen.
  void finish();

  /// Of the last update's lines, those of counted lines (held min_hold_s): the ones to mark.
  const std::vector<line_chain>& counted_now() const { return counted_now_; }
  /// The counted lines, in order of onset; an open one's end_s and robots are as of the last update.
  const std::vector<line_event>& events() const { return events_; }
  /// Events followed by a side-push.
  long side_push_events() const;
  /// Time the counted lines held, summed, s (each from its first to its last boundary).
  double held_s() const;

 private:
  struct open_line {
    double start_s = 0, last_s = 0;
    bool side_push = false;
    std::set<std::size_t> robots;
    long event = -1;  ///< index into events_ once counted
  };
  void close(open_line& l);

  line_spec spec_;
  std::map<std::size_t, open_line> open_;  ///< per box
  std::vector<line_event> events_;
  std::vector<std::size_t> recent_;        ///< closed events still within the side-push window
  std::vector<line_chain> counted_now_;
};

}  // namespace sbs::sim
