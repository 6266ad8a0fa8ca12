#pragma once
// CSV as RFC 4180 has it, the one writer and the one reader of every CSV file sbs writes or
// reads (run traces, experiment and compare --csv, sbs table --format csv): a field with a
// comma, a double quote or a line break is quoted and its quotes doubled, so a robot named
// `r,1 "q"` stays one field.
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace sbs {

/// `s` as one CSV field: as it is, or in double quotes with each quote doubled when it holds a
/// comma, a double quote, a CR or an LF.
std::string csv_field(std::string_view s);

/// A CSV text that does not parse (a quote left open, text after a closing quote).
struct csv_error : std::runtime_error {
  csv_error(int line, const std::string& what) : std::runtime_error(what), line(line) {}
  int line;  ///< the line, 1-based, where the bad record began
};

/// Reads the records of a CSV text in turn: fields split at commas outside quotes, quoted
/// fields unquoted (doubled quotes, commas and line breaks kept). A record ends at LF or CRLF
/// outside quotes; blank lines are skipped. The text must outlive the reader.
class csv_reader {
 public:
  explicit csv_reader(std::string_view text) : text_(text) {}
  /// The next record's fields into `fields`; false at the end of the text. Throws csv_error.
  bool next(std::vector<std::string>& fields);
  /// The line, 1-based, on which the record last read began.
  int line() const { return record_line_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int line_ = 1, record_line_ = 0;
};

}  // namespace sbs
