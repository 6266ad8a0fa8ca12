#include "diagnostic_json.hpp"

#include "diagnostic_printer.hpp"

namespace sbs {

nlohmann::json diagnostic_json(const diagnostic& d, const std::string& file) {
  nlohmann::json j = {{"file", d.file.empty() ? file : d.file},
                      {"line", d.pos.line},
                      {"column", d.pos.column},
                      {"severity", severity_name(d.severity)},
                      {"code", d.code},
                      {"message", d.message},
                      {"subject", d.subject}};
  nlohmann::json notes = nlohmann::json::array();
  for (auto& n : d.notes) notes.push_back({{"line", n.pos.line}, {"column", n.pos.column}, {"message", n.message}});
  j["notes"] = notes;
  if (!d.exact) j["exact"] = false;
  if (d.estimate) {
    j["share"] = d.estimate->share;
    j["interval"] = {d.estimate->low, d.estimate->high};
    j["samples"] = d.estimate->samples;
  }
  return j;
}

}  // namespace sbs
