#pragma once
// One diagnostic as JSON, the shape `sbs check --format json` and `sbs lint --format json` write
// (docs/commands.md): file, line, column, severity, code, message, subject, notes, and for a
// finding that is not exact `exact`, `share`, `interval`, `samples`.
#include <nlohmann/json.hpp>
#include <string>

#include "diagnostic.hpp"

namespace sbs {

/// `d` as a JSON object; `file` names it when d.file is empty.
nlohmann::json diagnostic_json(const diagnostic& d, const std::string& file);

}  // namespace sbs
