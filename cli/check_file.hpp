#pragma once
// What `sbs check` finds in one file, shared with the Python module's sbs.check(): the
// compiler's diagnostics, then, when it compiled, per robot model the thresholds written in mm
// beyond its proximity curve and the raw levels no reading of it reaches.
#include <string>
#include <vector>

#include "lang/compile.hpp"
#include "runtime/robot_model.hpp"

namespace sbs::cli {

/// One file's check.
struct file_check {
  diagnostics found;        ///< in order: the compiler's, then each model's
  bool unreadable = false;  ///< the file could not be read (exit 2: usage)
  bool compiled = false;    ///< no compile error
};

/// Checks `out` (the compiled `text`) on each of `robots`; a threshold beyond a model's curve
/// has severity `beyond`.
file_check check_compiled(const compile_output& out, const std::string& text, const std::vector<robot_model>& robots,
                          severity beyond);

}  // namespace sbs::cli
