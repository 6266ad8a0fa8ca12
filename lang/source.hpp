#pragma once
// Where a thing stands in a .sbs file.
#include <string>

namespace sbs {

/// A position in a source file: 1-based line and column (column counts bytes).
struct source_pos {
  int line = 0;    ///< 1-based line; 0 = no position (built in, or generated)
  int column = 0;  ///< 1-based byte column
  bool known() const { return line > 0; }
};

}  // namespace sbs
