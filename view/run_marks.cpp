#include "run_marks.hpp"

#include <algorithm>
#include <cmath>

namespace sbs::sim {

std::vector<run_mark> run_marks(const scenario& s, const run_result& r) {
  std::vector<run_mark> marks;
  std::vector<event_spec> events = s.events;
  std::stable_sort(events.begin(), events.end(), [](const event_spec& a, const event_spec& b) { return a.time_s < b.time_s; });
  for (const auto& e : events) {
    if (e.time_s > r.end_s + 1e-9) continue;
    std::string what;
    switch (e.action) {
      case event_action::add_robot: what = "+" + e.target; break;
      case event_action::remove_robot: what = "-" + e.target; break;
      case event_action::break_robot: what = "x " + e.target; break;
      case event_action::add_box: what = e.target.empty() ? "+box" : "+box " + e.target; break;
      case event_action::remove_box: what = e.target.empty() ? "-box" : "-box " + e.target; break;
    }
    if (!marks.empty() && std::abs(marks.back().time_s - e.time_s) < 1e-9)
      marks.back().label += " " + what;
    else
      marks.push_back({e.time_s, what});
  }
  return marks;
}

}  // namespace sbs::sim
