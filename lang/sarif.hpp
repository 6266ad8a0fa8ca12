#pragma once
// SARIF 2.1.0 output of lint, for GitHub code scanning and other SARIF viewers. The rule ids
// are the diagnostic codes of docs/language.md and never change.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "diagnostic.hpp"

namespace sbs {

/// One SARIF log with one run of tool "sbs" over `ds` (diagnostics of any number of files).
/// Every code of docs/language.md's table is listed in tool.driver.rules, in a fixed order. The
/// run's invocation records `failures` (e.g. a file that could not be read) as error
/// notifications, with executionSuccessful false, so a CI upload still gets a valid log.
nlohmann::json sarif_log(const diagnostics& ds, const std::string& tool_version,
                         const diagnostics& failures = {});

/// A path as a SARIF artifact URI: '/'-separated, reserved bytes percent-encoded; an absolute
/// path becomes a `file://` URI (SARIF requires URIs, and a relative reference cannot start
/// with '/').
std::string sarif_uri(const std::string& path);

}  // namespace sbs
