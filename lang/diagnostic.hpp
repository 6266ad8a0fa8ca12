#pragma once
// Diagnostics: what check and lint say about a file. Printed GCC style by diagnostic_printer.
#include <string>
#include <vector>

#include "source.hpp"

namespace sbs {

enum class severity { error, warning, note };

/// A note attached to a diagnostic ("first defined here", "taken by B-18").
struct diagnostic_note {
  source_pos pos;       ///< may be unknown
  std::string message;
};

/// One finding. `code` is the bracketed code of language.md: syntax, unknown-name, duplicate,
/// unit, cycle, situation-gap, situation-overlap, unsatisfiable, dead-rule, coverage-gap,
/// unused, tie.
struct diagnostic {
  std::string file;
  source_pos pos;
  sbs::severity severity = severity::error;
  std::string code;
  std::string message;
  std::string subject;                 ///< behavior ID or name the finding is about
  std::vector<diagnostic_note> notes;  ///< related places, printed under the finding
};

using diagnostics = std::vector<diagnostic>;

inline bool has_errors(const diagnostics& ds) {
  for (auto& d : ds)
    if (d.severity == severity::error) return true;
  return false;
}

}  // namespace sbs
