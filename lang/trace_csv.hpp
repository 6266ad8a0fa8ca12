#pragma once
// The one reader of an `sbs run --trace` CSV (runtime/trace.hpp's columns) as the run tools
// read it: coverage (run_coverage.hpp) and flapping (lint_flapping.hpp) take their rows from it,
// so a trace is refused alike by both, with FILE:LINE (a coverage_error).
#include <initializer_list>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "csv.hpp"
#include "model.hpp"

namespace sbs {

/// A trace CSV of the rules `m`, row by row. Its header must name each of `required` and have
/// a column for every state of `m` (a trace of other rules, or with a column renamed or
/// dropped, would count in the wrong states); each row has as many fields as the header.
class trace_csv {
 public:
  /// Reads the header (an empty text has none: next() is then false). The text, `m` and
  /// `file` (the name messages give) must outlive the reader.
  trace_csv(std::string_view csv, const model& m, const std::string& file,
            std::initializer_list<const char*> required);
  /// The next row; false at the end.
  bool next();
  /// The line, 1-based, the present row began on.
  int line() const { return reader_.line(); }
  /// The column named `name`, or npos when the header has none.
  std::size_t column(std::string_view name) const;
  /// The present row's field in column `c` (one of column()'s).
  const std::string& cell(std::size_t c) const { return cells_[c]; }
  /// The present row's field in column `name`, which must be a required one.
  const std::string& cell(std::string_view name) const { return cells_[column(name)]; }
  /// The present row's states: bit i where state i's column is "1"; "0" or empty is false,
  /// anything else an error.
  state_vector states() const;
  /// Throws coverage_error "FILE:LINE: what" at the present row.
  [[noreturn]] void fail(const std::string& what) const;

 private:
  bool read();
  csv_reader reader_;
  const model& m_;
  const std::string& file_;
  std::vector<std::string> cells_;
  std::map<std::string, std::size_t, std::less<>> col_;
  std::vector<std::pair<std::size_t, int>> state_cols_;  ///< column, state index
  std::size_t columns_ = 0;
  bool empty_ = false;
};

}  // namespace sbs
