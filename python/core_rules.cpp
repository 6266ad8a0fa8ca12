// sbs.Rules: a compiled rule file, its tables (`sbs table --format json`'s sets) and one decision
// explained (`sbs explain --format json`); and the inputs every run shares: the rules, the
// scenario, --physics.
#include <fmt/core.h>
#include <nlohmann/json.hpp>
#include <pybind11/stl.h>

#include "core.hpp"
#include "files.hpp"
#include "lang/diagnostic_json.hpp"
#include "lang/diagnostic_printer.hpp"
#include "lang/disassembly.hpp"
#include "lang/explain.hpp"
#include "lang/suggest.hpp"
#include "lang/table_json.hpp"
#include "sim/runner.hpp"

namespace sbs::py {
namespace py = pybind11;

rules_handle load_rules(const std::string& path) {
  std::string text;
  auto out = compile_file(path, text);
  if (!out.rules) {
    nlohmann::json ds = nlohmann::json::array();
    for (auto& d : out.diagnostics) ds.push_back(diagnostic_json(d, path));
    throw rule_failure(format_diagnostics(out.diagnostics, text), nlohmann::json{{"diagnostics", ds}}.dump());
  }
  return {path, text, std::make_shared<const compiled_rules>(std::move(*out.rules))};
}

std::vector<sim::physics_override> physics_overrides(const std::vector<std::pair<std::string, std::string>>& kv) {
  std::vector<sim::physics_override> out;
  try {
    for (auto& [k, v] : kv) out.push_back(sim::parse_physics_override(k + "=" + v));
    sim::scenario probe;  // the defaults: a value out of range is refused now, not mid-batch
    sim::apply_physics_overrides(probe, out);
  } catch (const sim::scenario_error& e) {
    throw scenario_failure(e.what());
  }
  return out;
}

sim::scenario load_run_scenario(const std::string& given, const std::vector<sim::physics_override>& physics,
                                const compiled_rules& rules) {
  const std::string path = cli::resolve_scenario(given);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    auto note = cli::scenario_search_note(given);
    throw scenario_failure(note.empty() ? fmt::format("{}: cannot read the scenario: no such file", given)
                                        : note.substr(0, note.size() - 1));
  }
  sim::scenario s = sim::load_scenario(path);  // scenario_error: FILE:LINE:COL: key ...
  sim::apply_physics_overrides(s, physics);
  sim::check_cycle(rules, s);
  return s;
}

std::string batch_scenario_dir(const std::string& given, const char* cmd) {
  auto dir = cli::find_scenario_dir(given);
  if (dir.empty()) {
    auto note = cli::scenario_dir_note(cmd, given);
    throw scenario_failure(note.substr(0, note.size() - 1));
  }
  return dir;
}

namespace {
int find_set(const rules_handle& r, const std::string& name) {
  auto& m = r.rules->model;
  int s = m.find_set(name);
  if (s < 0) {
    std::vector<std::string> known;
    for (auto& x : m.sets) known.push_back(x.name);
    throw py::key_error(fmt::format("no behavior set `{}` in {}{}", name, r.path, did_you_mean(name, known)));
  }
  return s;
}

std::vector<std::string> names_of(const auto& items) {
  std::vector<std::string> out;
  for (auto& x : items) out.push_back(x.name);
  return out;
}
}  // namespace

void register_rules(py::module_& m) {
  py::class_<rules_handle>(m, "Rules")
      .def(py::init(&load_rules))
      .def_readonly("path", &rules_handle::path)
      .def_readonly("source", &rules_handle::source)
      .def_property_readonly("sets", [](const rules_handle& r) { return names_of(r.rules->model.sets); })
      .def_property_readonly("states", [](const rules_handle& r) { return state_names(r.rules->model); })
      .def_property_readonly("situations", [](const rules_handle& r) { return names_of(r.rules->model.situations); })
      .def_property_readonly("behaviors",
                             [](const rules_handle& r) {
                               std::vector<std::string> ids;
                               for (auto& b : r.rules->model.behaviors) ids.push_back(b.id);
                               return ids;
                             })
      .def("table_json", [](const rules_handle& r, const std::string& set) {
        return set_table_json(*r.rules, find_set(r, set)).dump();
      })
      .def("explain_json", [](const rules_handle& r, const std::string& set, const std::vector<std::string>& states) {
        auto& model = r.rules->model;
        int s = find_set(r, set);
        state_vector v = 0;
        for (auto& name : states) {
          int i = model.find_state(name);
          if (i < 0)
            throw py::key_error(fmt::format("no state `{}` in {}{}", name, r.path, did_you_mean(name, state_names(model))));
          v |= state_vector{1} << i;
        }
        return explanation_json(*r.rules, explain(*r.rules, s, v)).dump();
      });
}

}  // namespace sbs::py
