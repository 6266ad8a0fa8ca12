#include "trace.hpp"

#include "lang/csv.hpp"
#include "lang/seconds.hpp"
#include "runtime/angles.hpp"

#include <fmt/format.h>

namespace sbs {

std::string behavior_name(const compiled_rules& rules, const cycle_record& rec) {
  if (rec.pause) return "pause";
  if (rec.behavior >= 0 && static_cast<size_t>(rec.behavior) < rules.model.behaviors.size())
    return rules.model.behaviors[static_cast<size_t>(rec.behavior)].id;
  return "default";
}

std::string action_name(const compiled_rules& rules, const cycle_record& rec) {
  if (rec.pause) return "pause";
  if (rec.action >= 0 && static_cast<size_t>(rec.action) < rules.model.actions.size())
    return rules.model.actions[static_cast<size_t>(rec.action)].name;
  return "";
}

std::string situation_name(const compiled_rules& rules, const cycle_record& rec) {
  if (rec.situation >= 0 && static_cast<size_t>(rec.situation) < rules.model.situations.size())
    return rules.model.situations[static_cast<size_t>(rec.situation)].name;
  return "?";
}

trace_writer::trace_writer(std::ostream& out, const compiled_rules& rules) : out_(out) {
  out_ << "time,robot,x,y,heading,situation,behavior,action,M,T";
  for (auto& s : rules.model.states) {
    states_.push_back(s.name);
    out_ << ',' << csv_field(s.name);
  }
  out_ << ",selected,pause,command_left_mm_s,command_right_mm_s\n";
}

void trace_writer::write(const std::string& robot, const cycle_record& rec,
                         const compiled_rules& rules, const std::optional<trace_pose>& pose) {
  // Re-resolve the columns when the rules changed (a new model may reuse the old address).
  bool same = bound_ == &rules.model && bound_names_.size() == rules.model.states.size();
  for (size_t i = 0; same && i < bound_names_.size(); ++i) same = bound_names_[i] == rules.model.states[i].name;
  if (!same) {
    bound_ = &rules.model;
    bound_names_.clear();
    for (auto& s : rules.model.states) bound_names_.push_back(s.name);
    index_.clear();
    for (auto& s : states_) index_.push_back(rules.model.find_state(s));
  }
  fmt::memory_buffer b;
  auto it = std::back_inserter(b);
  fmt::format_to(it, "{},{},", seconds_text(rec.time_s), csv_field(robot));
  if (pose)
    fmt::format_to(it, "{:.1f},{:.1f},{:.1f},", pose->x_mm, pose->y_mm, normalize_deg_rounded(pose->heading_deg, 1));
  else
    fmt::format_to(it, ",,,");
  fmt::format_to(it, "{},{},{},{:d},{:d}", csv_field(situation_name(rules, rec)), csv_field(behavior_name(rules, rec)),
                 csv_field(action_name(rules, rec)), rec.M ? 1 : 0, rec.T ? 1 : 0);
  for (int i : index_) {
    if (i < 0 || i >= 64)
      fmt::format_to(it, ",");
    else
      fmt::format_to(it, ",{}", (rec.states >> i) & 1u);
  }
  fmt::format_to(it, ",{:d},{:d},{:g},{:g}\n", rec.selected ? 1 : 0, rec.pause ? 1 : 0,
                 rec.command.left_mm_s, rec.command.right_mm_s);
  out_.write(b.data(), static_cast<std::streamsize>(b.size()));
}

}  // namespace sbs
