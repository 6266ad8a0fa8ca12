#include "run_marks.hpp"

#include <algorithm>

namespace sbs::sim {

std::vector<run_mark> run_marks(const scenario& s, const run_result& r) {
  std::vector<run_mark> marks;
  for (const auto& e : s.events) {
    if (e.time_s > r.end_s + 1e-9) continue;
    std::string what;
    switch (e.action) {
      case event_action::add_robot: what = "+" + e.target; break;
      case event_action::remove_robot: what = "-" + e.target; break;
      case event_action::break_robot: what = "x " + e.target; break;
      case event_action::add_box: what = e.target.empty() ? "+box" : "+box " + e.target; break;
      case event_action::remove_box: what = e.target.empty() ? "-box" : "-box " + e.target; break;
    }
    marks.push_back({e.time_s, what});
  }
  std::stable_sort(marks.begin(), marks.end(), [](const run_mark& a, const run_mark& b) { return a.time_s < b.time_s; });
  return marks;
}

}  // namespace sbs::sim
