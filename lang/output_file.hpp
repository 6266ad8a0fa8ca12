#pragma once
// Every file the tools write goes through output_file: the bytes go to a temporary beside the
// final path and are renamed over it only when every write, flush and close succeeded, so a
// full disk or a vanished directory is an error naming the file and the OS reason, and no
// partial file is left under the final name. Paths that are not regular files (/dev/stdout,
// /dev/full, a FIFO) are written in place: they cannot be renamed over. A symlink is written
// through: its target is replaced, the link stays. The temporary is `.tmp-XXXXXX`, shorter than
// most final names, so any name the file system takes as final is taken.
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace sbs {

/// A write that failed: what() is "cannot write `PATH`: OS REASON".
class output_error : public std::runtime_error {
 public:
  output_error(const std::string& path, const std::string& reason);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// One output file, opened at construction (so a bad path is seen before any work) and made
/// visible under its name by commit(). Destroyed without commit(), it removes its temporary.
class output_file {
 public:
  /// Creates the temporary beside `path` (or opens `path` itself when it exists and is not a
  /// regular file). Throws output_error when that fails.
  explicit output_file(std::string path);
  ~output_file();
  output_file(const output_file&) = delete;
  output_file& operator=(const output_file&) = delete;

  /// The stream to write to; a failed write sets its badbit and is reported by check().
  std::ostream& stream();
  /// Throws output_error if a write so far failed.
  void check() const;
  /// Writes the buffered bytes out; throws output_error on failure.
  void flush();
  /// Flushes, closes and renames the temporary over the final path; throws output_error.
  void commit();
  /// The final path.
  const std::string& path() const { return path_; }

 private:
  struct impl;
  std::string path_;
  std::unique_ptr<impl> impl_;
};

/// Writes `text` to `path` through an output_file (checked, then renamed). Throws output_error.
void write_output_file(const std::string& path, std::string_view text);

}  // namespace sbs
