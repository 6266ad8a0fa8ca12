// sbs.run: one world, as `sbs run FILE --scenario SCEN` runs it: the trace its --trace writes,
// the summary it prints and the plot its --svg draws.
#include <sstream>
#include <thread>

#include <fmt/core.h>
#include <nlohmann/json.hpp>
#include <pybind11/stl.h>

#include "core.hpp"
#include "interruptible.hpp"
#include "run_summary.hpp"
#include "runtime/trace.hpp"
#include "sim/runner.hpp"
#include "view/trajectory_svg.hpp"

namespace sbs::py {
namespace py = pybind11;

namespace {

/// A finished run and what it was run on.
struct run_handle {
  rules_handle rules;
  sim::scenario scenario;
  std::uint64_t seed = 0;
  sim::run_result result;
  std::string trace_csv;  ///< the CSV `sbs run --trace` writes
};

nlohmann::json summary_json(const run_handle& h) {
  const auto& r = h.result;
  nlohmann::json robots = nlohmann::json::array();
  for (auto& s : r.robots) {
    nlohmann::json changes = nlohmann::json::array();
    for (auto& c : s.changes) changes.push_back({{"time_s", c.time_s}, {"from", c.from}, {"to", c.to}});
    robots.push_back({{"name", s.name},
                      {"model", s.model},
                      {"active_s", s.active_s},
                      {"added_s", s.added_s},
                      {"on_table_at_end", s.on_table_at_end},
                      {"situation_s", s.situation_s},
                      {"changes", changes},
                      {"behavior_fired", s.behavior_fired},
                      {"pause_cycles", s.pause_cycles},
                      {"still_cycles", s.still_cycles},
                      {"near_cycles", s.near_cycles},
                      {"near_still_cycles", s.near_still_cycles}});
  }
  return {{"scenario", h.scenario.name},
          {"rules", h.rules.path},
          {"seed", h.seed},
          {"success", r.success},
          {"success_s", r.success_s ? nlohmann::json(*r.success_s) : nlohmann::json()},
          {"end_s", r.end_s},
          {"cycles", r.cycles},
          {"interrupted", r.interrupted},
          {"boxes_present", r.boxes_present},
          {"boxes_at_goal", r.boxes_at_goal},
          {"robots", robots}};
}

run_handle run(const rules_handle& rules, const std::string& scenario, std::optional<std::uint64_t> seed, double time_s,
               const std::vector<std::pair<std::string, std::string>>& physics, unsigned jobs, bool paths) {
  run_handle h{rules, load_run_scenario(scenario, physics_overrides(physics), *rules.rules), 0, {}, {}};
  h.seed = seed.value_or(h.scenario.seed);
  std::ostringstream csv;
  trace_writer trace(csv, *rules.rules);
  std::atomic<bool> stop{false};
  sim::run_options ro;
  ro.time_limit_s = time_s;
  ro.keep_paths = paths;
  ro.watch_lines = paths;  // as `sbs run --svg`: the plot marks the lines
  ro.stop = &stop;
  ro.threads = jobs > 0 ? static_cast<int>(jobs) : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  ro.on_cycle = [&](const sim::cycle_view& v) {
    trace.write(v.name, v.record, v.ctl.rules(), trace_pose{v.where.x_mm, v.where.y_mm, v.where.heading_deg});
  };
  run_interruptible([&] { h.result = sim::run_scenario(rules.rules, h.scenario, h.seed, ro); }, stop);
  h.trace_csv = csv.str();
  return h;
}
}  // namespace

void register_run(py::module_& m) {
  py::class_<run_handle>(m, "Run")
      .def_readonly("trace_csv", &run_handle::trace_csv)
      .def_readonly("seed", &run_handle::seed)
      .def_property_readonly("summary_json", [](const run_handle& h) { return summary_json(h).dump(); })
      .def("summary_text", [](const run_handle& h, bool verbose) {
        return cli::run_summary(h.scenario.name, h.seed, h.result, verbose);
      })
      .def("svg", [](const run_handle& h, double window_s) {
        if (h.result.robot_paths.empty() && !h.result.robots.empty())
          throw py::value_error("this run kept no paths (sbs.run(..., paths=False)): it has no plot");
        std::ostringstream out;
        sim::write_trajectory_svg(out, h.scenario, h.result,
                                  {window_s, sim::run_caption(h.scenario.name, h.rules.path, h.seed)});
        return out.str();
      });
  m.def("run", &run, py::arg("rules"), py::arg("scenario"), py::arg("seed"), py::arg("time_s"), py::arg("physics"),
        py::arg("jobs"), py::arg("paths"));
}

}  // namespace sbs::py
