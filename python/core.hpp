#pragma once
// The pieces of sbs._core (python/core_*.cpp), each registering its functions on the module,
// and the failures they raise as the Python exceptions of python/sbs/errors.py.
#include <pybind11/pybind11.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "lang/compile.hpp"
#include "sim/scenario.hpp"

namespace sbs::py {

/// A rule file that does not compile (or cannot be read): sbs.RuleError with the diagnostics.
struct rule_failure : std::runtime_error {
  rule_failure(std::string text, std::string diagnostics_json)
      : std::runtime_error(std::move(text)), json(std::move(diagnostics_json)) {}
  std::string json;  ///< {"diagnostics": [...]}, as `sbs check --format json`
};

/// A scenario that cannot be found, read or set up: sbs.ScenarioError; what() is the
/// scenario_error's text ("FILE:LINE:COL: key 'K': message") or where the name was looked for.
struct scenario_failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A rule file compiled: what Python's sbs.Rules holds.
struct rules_handle {
  std::string path;    ///< as given (reports name it so, as `sbs run FILE` does)
  std::string source;  ///< the text compiled
  std::shared_ptr<const compiled_rules> rules;
};

/// Compiles `path`; throws rule_failure when it has errors or cannot be read.
rules_handle load_rules(const std::string& path);

/// --physics from Python: (key, TOML value text) pairs, checked on the default physics;
/// throws scenario_failure naming the key.
std::vector<sim::physics_override> physics_overrides(const std::vector<std::pair<std::string, std::string>>& kv);

/// A scenario file or a shipped one's name, loaded with `physics` set; throws scenario_failure.
sim::scenario load_run_scenario(const std::string& scenario, const std::vector<sim::physics_override>& physics,
                                const compiled_rules& rules);

/// The scenario folder of a batch (a folder, a shipped one's name, "" = the shipped ones);
/// throws scenario_failure saying where it was looked for.
std::string batch_scenario_dir(const std::string& given, const char* cmd);

void register_diagnostics(pybind11::module_& m);
void register_rules(pybind11::module_& m);
void register_run(pybind11::module_& m);
void register_batch(pybind11::module_& m);

}  // namespace sbs::py
