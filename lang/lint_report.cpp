#include "lint_report.hpp"

#include "diagnostic_json.hpp"
#include "diagnostic_printer.hpp"

#include <fmt/format.h>

namespace sbs {

nlohmann::json count_json(lint_bdd::count_t n) {
  if (n <= static_cast<lint_bdd::count_t>(UINT64_MAX)) return static_cast<std::uint64_t>(n);
  return static_cast<double>(n);
}

void append_lint_json(const lint_result& r, const std::string& file, nlohmann::json& diagnostics,
                      nlohmann::json& coverage) {
  for (auto& d : r.diagnostics) diagnostics.push_back(diagnostic_json(d, file));
  for (auto& c : r.coverage) {
    nlohmann::json cubes = nlohmann::json::array();
    for (auto& cube : c.cubes) cubes.push_back(cube);
    nlohmann::json states = nlohmann::json::array();
    for (auto n : c.cube_states) states.push_back(count_json(n));
    nlohmann::json j = {{"file", file},
                        {"set", c.set},
                        {"feasible", count_json(c.feasible)},
                        {"uncovered", count_json(c.uncovered)},
                        {"cubes", cubes},
                        {"cube_states", states}};
    if (c.truncated) j["truncated"] = true;
    if (!c.exact) {
      // Not exact counts: null, never a number that looks exact; the estimate beside it.
      j["exact"] = false;
      j["uncovered"] = nullptr;
      if (!c.feasible_exact) j["feasible"] = nullptr;
      j["reason"] = "the analysis gave up " + c.gave_up;
      if (c.estimate) {
        j["share"] = c.estimate->share;
        j["interval"] = {c.estimate->low, c.estimate->high};
        j["samples"] = c.estimate->samples;
        j["uncovered_samples"] = c.estimate->hits;
      }
    }
    coverage.push_back(std::move(j));
  }
}

}  // namespace sbs
