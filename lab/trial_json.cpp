#include "trial_json.hpp"

#include "lang/seconds.hpp"

namespace sbs::sim {

using nlohmann::json;

json trial_to_json(const trial_result& t, bool lines) {
  json j = {{"situation", t.situation},
            {"index", t.index},
            {"seed", t.seed},
            {"success", t.success},
            {"success_s", t.success_s < 0 ? t.success_s : exact_seconds(t.success_s)},
            {"end_s", exact_seconds(t.end_s)},
            {"robot_s", exact_seconds(t.robot_s)},
            {"true_s", exact_seconds(t.true_s)},
            {"fired", t.fired},
            {"world", t.world}};
  if (lines) j.update({{"line_events", t.line_events}, {"line_side_push", t.line_side_push}, {"line_s", exact_seconds(t.line_s)}});
  return j;
}

trial_result trial_from_json(const json& t, const std::string& file, bool lines) {
  trial_result r;
  r.situation = json_key<std::string>(t, "situation", file);
  r.index = json_key<int>(t, "index", file);
  r.seed = json_key<std::uint64_t>(t, "seed", file);
  r.success = json_key<bool>(t, "success", file);
  r.success_s = json_key<double>(t, "success_s", file);
  r.end_s = json_key<double>(t, "end_s", file);
  r.robot_s = json_key<double>(t, "robot_s", file);
  r.true_s = json_key<double>(t, "true_s", file);
  r.fired = json_key<std::map<std::string, long>>(t, "fired", file);
  if (t.contains("world")) r.world = json_key<std::uint64_t>(t, "world", file);
  if (lines) {
    r.line_events = json_key<long>(t, "line_events", file);
    r.line_side_push = json_key<long>(t, "line_side_push", file);
    r.line_s = json_key<double>(t, "line_s", file);
  }
  return r;
}

}  // namespace sbs::sim
