#pragma once
// The studio's look at its rule file. A save is taken only once it is whole: its stat (size,
// modification and status-change times, inode) has stayed the same for a quiet interval, so an
// editor's truncate-then-write is never run half-written. Only a regular file is ever opened
// (a FIFO or a device put in its place is refused unread), and a save is read once: the bytes
// that are checked are the bytes that run. A file deleted is a version too: "gone".
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

namespace sbs::studio {

/// What stat says about a path; equal when nothing about the file changed.
struct file_signature {
  bool exists = false, regular = false;
  std::int64_t size = -1, mtime_ns = -1, ctime_ns = -1;
  std::uint64_t inode = 0, device = 0;
  bool operator==(const file_signature&) const = default;
};
file_signature stat_signature(const std::string& path);

/// The quiet-interval rule alone, on times given by the caller (so it can be tested without
/// a clock): a signature is ready once it has been seen unchanged for `quiet`.
class save_debounce {
 public:
  using time_point = std::chrono::steady_clock::time_point;
  save_debounce(file_signature taken, std::chrono::steady_clock::duration quiet)
      : taken_(taken), quiet_(quiet) {}
  /// `now_seen` is the file's signature at `now`: true when it differs from the last one
  /// taken and has not changed for the quiet interval.
  bool ready(const file_signature& now_seen, time_point now);
  /// The version is taken (or refused for good): it is not offered again.
  void take(const file_signature& s) { taken_ = s, candidate_.reset(); }
  /// It changed while it was read: start its quiet interval again.
  void restart() { candidate_.reset(); }

 private:
  file_signature taken_;
  std::chrono::steady_clock::duration quiet_;
  std::optional<std::pair<file_signature, time_point>> candidate_;  ///< seen, since when
};

/// A save of the rule file: its text, or why it cannot be read.
struct rules_save {
  std::optional<std::string> text;
  std::string error;  ///< "not a regular file", the OS's reason, "file too large: ..."
  bool gone = false;  ///< the file is not there (deleted, or moved away)
};

class save_watcher {
 public:
  /// Takes the file as it is now as seen; `quiet_s` is the quiet interval.
  save_watcher(std::string path, double quiet_s);
  /// A new whole save, read once; nothing while the file is unchanged or still changing. A
  /// file that is gone is said (`gone`) once it has stayed gone for the quiet interval (an
  /// editor that replaces the file comes back sooner); when it is back it is a new save.
  std::optional<rules_save> poll(std::chrono::steady_clock::time_point now);
  /// Reads the file as it is now (the first load); a non-regular file is refused unread.
  static rules_save read_now(const std::string& path);

 private:
  std::string path_;
  save_debounce debounce_;
};

}  // namespace sbs::studio
