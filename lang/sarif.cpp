#include "sarif.hpp"

#include <cctype>
#include <fmt/format.h>

namespace sbs {

namespace {
struct rule_info {
  const char* id;
  const char* level;
  const char* text;
};
// docs/language.md, "What sbs lint finds".
constexpr rule_info rules[] = {
    {"syntax", "error", "The text does not parse."},
    {"unknown-name", "error", "A state, action, set, group, situation or primitive that is not declared."},
    {"duplicate", "error", "A name or behavior ID defined twice."},
    {"unit", "error", "A quantity with a unit the parameter does not take, or an unknown parameter."},
    {"cycle", "error", "extends chains that loop."},
    {"situation-gap", "error", "The situations miss an (M, T) combination."},
    {"situation-overlap", "error", "The situations doubly cover an (M, T) combination."},
    {"unsatisfiable", "warning", "A behavior's IF part is false in every feasible state."},
    {"dead-rule", "warning", "A satisfiable behavior that never wins in a set, because others always take precedence."},
    {"coverage-gap", "warning", "Feasible states of a set where no behavior applies and the default runs."},
    {"unused", "warning", "A state, action or group declared and never used."},
    {"tie", "note", "Two behaviors with the same number of propositions can both apply; the smaller ID wins."},
    {"never-fired", "note", "With --runs: a behavior that never won a cycle in the runs given."},
    {"speed-limit", "warning", "An action's wheel speed exceeds the robot model's top speed (--model)."},
    {"sensor-range", "warning", "A raw threshold no reading of the robot model reaches, or every reading does (--model)."},
    {"proximity-range", "error", "A threshold in mm lies where the robot model's proximity curve reads 0 (--model)."},
    {"flapping", "warning", "With --runs traces: a robot's situation went A -> B -> A, the stay shorter than t_M, more than N times."},
    {"oscillation", "warning", "With --runs traces: a robot's behavior alternated A, B, A, B cycle by cycle for more than k cycles."},
};

const char* level_of(severity s) {
  switch (s) {
    case severity::error: return "error";
    case severity::warning: return "warning";
    case severity::note: return "note";
  }
  return "error";
}

nlohmann::json location(const std::string& file, source_pos pos) {
  // SARIF regions start at line 1; a finding without a place points at the file's start.
  int line = pos.known() ? pos.line : 1;
  int column = pos.known() ? std::max(pos.column, 1) : 1;
  return {{"physicalLocation",
           {{"artifactLocation", {{"uri", sarif_uri(file)}}},
            {"region", {{"startLine", line}, {"startColumn", column}}}}}};
}
}  // namespace

std::string sarif_uri(const std::string& path) {
  std::string out = !path.empty() && path[0] == '/' ? "file://" : "";
  for (unsigned char c : path) {
    bool plain = std::isalnum(c) || c == '-' || c == '.' || c == '_' || c == '~' || c == '/';
    if (c == '\\') out += '/';
    else if (plain) out += static_cast<char>(c);
    else out += fmt::format("%{:02X}", c);
  }
  return out;
}

nlohmann::json sarif_log(const diagnostics& ds, const std::string& tool_version,
                         const diagnostics& failures) {
  nlohmann::json rule_list = nlohmann::json::array();
  for (auto& r : rules)
    rule_list.push_back({{"id", r.id},
                         {"name", r.id},
                         {"shortDescription", {{"text", r.text}}},
                         {"defaultConfiguration", {{"level", r.level}}}});
  nlohmann::json results = nlohmann::json::array();
  for (auto& d : ds) {
    nlohmann::json res = {{"ruleId", d.code},
                          {"level", level_of(d.severity)},
                          {"message", {{"text", d.message}}},
                          {"locations", nlohmann::json::array({location(d.file, d.pos)})}};
    for (std::size_t i = 0; i < std::size(rules); ++i)
      if (d.code == rules[i].id) res["ruleIndex"] = i;
    if (!d.subject.empty()) res["properties"] = {{"subject", d.subject}};
    // lint gave up on the analysis behind it (budget): say so, with the sampled share.
    if (!d.exact) res["properties"]["exact"] = false;
    if (d.estimate) {
      // A named object: items() of a temporary would dangle inside the loop.
      nlohmann::json est{{"share", d.estimate->share},
                         {"interval", {d.estimate->low, d.estimate->high}},
                         {"samples", d.estimate->samples}};
      for (auto& [k, v] : est.items()) res["properties"][k] = v;
    }
    if (!d.notes.empty()) {
      nlohmann::json rel = nlohmann::json::array();
      int id = 0;
      for (auto& n : d.notes) {
        auto l = location(d.file, n.pos);
        l["id"] = id++;
        l["message"] = {{"text", n.message}};
        rel.push_back(std::move(l));
      }
      res["relatedLocations"] = std::move(rel);
    }
    results.push_back(std::move(res));
  }
  nlohmann::json notifications = nlohmann::json::array();
  for (auto& f : failures)
    notifications.push_back({{"level", "error"},
                             {"message", {{"text", f.message}}},
                             {"descriptor", {{"id", f.code}}},
                             {"locations", nlohmann::json::array({{{"physicalLocation",
                                                                   {{"artifactLocation", {{"uri", sarif_uri(f.file)}}}}}}})}});
  nlohmann::json invocation = {{"executionSuccessful", failures.empty()}};
  if (!failures.empty()) invocation["toolExecutionNotifications"] = std::move(notifications);
  return {{"version", "2.1.0"},
          {"$schema", "https://json.schemastore.org/sarif-2.1.0.json"},
          {"runs",
           nlohmann::json::array({{{"tool",
                                    {{"driver",
                                      {{"name", "sbs"},
                                       {"version", tool_version},
                                       {"rules", rule_list}}}}},
                                   {"invocations", nlohmann::json::array({invocation})},
                                   {"columnKind", "utf8CodeUnits"},
                                   {"results", results}}})}};
}

}  // namespace sbs
