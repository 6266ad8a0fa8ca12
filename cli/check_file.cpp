#include "check_file.hpp"

#include "runtime/robot_fit.hpp"

namespace sbs::cli {

file_check check_compiled(const compile_output& out, const std::string& text, const std::vector<robot_model>& robots,
                          severity beyond) {
  file_check c;
  c.found = out.diagnostics;
  for (auto& d : out.diagnostics) c.unreadable |= d.code == "file" && d.severity == severity::error;
  c.compiled = out.rules.has_value();
  if (!out.rules) return c;
  for (auto& robot : robots) {
    auto ds = threshold_diagnostics(out.rules->model, robot, true, beyond);
    auto readings = reading_diagnostics(out.rules->model, robot, text);  // levels no reading reaches
    c.found.insert(c.found.end(), ds.begin(), ds.end());
    c.found.insert(c.found.end(), readings.begin(), readings.end());
  }
  return c;
}

}  // namespace sbs::cli
