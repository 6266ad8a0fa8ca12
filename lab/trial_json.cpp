#include "trial_json.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

#include "lang/seconds.hpp"

namespace sbs::sim {

using nlohmann::json;

namespace {

// One robot's changes as one string, "TIME SITUATION NEAR BOX" per change, "; " between:
// "0 S4 212 -; 1.1 S1 95 h" (NEAR whole mm or "-" when alone, BOX h heavy, l light, - none).
// A string stays one line in the indented JSON: an S3 batch's histories add kilobytes, not
// megabytes.
std::string changes_text(const std::vector<trial_change>& v) {
  std::string o;
  for (const auto& c : v)
    o += fmt::format("{}{} {} {} {}", o.empty() ? "" : "; ", seconds_text(c.time_s), c.to,
                     c.near_mm < 0 ? std::string("-") : fmt::format("{}", static_cast<long>(c.near_mm)),
                     c.box == 2 ? "h" : c.box == 1 ? "l" : "-");
  return o;
}

std::vector<trial_change> changes_from_text(const std::string& text, const std::string& where) {
  std::vector<trial_change> out;
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t end = text.find("; ", at);
    if (end == std::string::npos) end = text.size();
    std::istringstream in(text.substr(at, end - at));
    std::string t, to, near, box, extra;
    in >> t >> to >> near >> box;
    trial_change c;
    auto bad = [&] { return experiment_error(fmt::format("{}: change '{}' is not 'TIME SITUATION NEAR BOX'", where, text.substr(at, end - at))); };
    if (box.empty() || (in >> extra)) throw bad();
    auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), c.time_s);
    if (ec != std::errc() || p != t.data() + t.size() || !std::isfinite(c.time_s)) throw bad();
    c.to = to;
    if (near != "-") {
      long mm = 0;
      auto [q, ec2] = std::from_chars(near.data(), near.data() + near.size(), mm);
      if (ec2 != std::errc() || q != near.data() + near.size() || mm < 0) throw bad();
      c.near_mm = static_cast<double>(mm);
    }
    if (box == "h") c.box = 2;
    else if (box == "l") c.box = 1;
    else if (box != "-") throw bad();
    out.push_back(std::move(c));
    at = end + 2;
  }
  return out;
}

}  // namespace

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
  if (!t.changes.empty()) {
    json c = json::object();
    for (const auto& [robot, v] : t.changes) c[robot] = changes_text(v);
    j["changes"] = c;
  }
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
  // Results written before the histories were kept have no `changes`: none is read.
  if (t.contains("changes")) {
    for (const auto& [robot, text] : json_key<std::map<std::string, std::string>>(t, "changes", file)) {
      auto v = changes_from_text(text, fmt::format("{}: trial {} {}: changes of '{}'", file, r.situation, r.index, robot));
      r.changes[robot] = std::move(v);
    }
  }
  return r;
}

}  // namespace sbs::sim
