#pragma once
// Hot reload: notices that a .sbs file changed (modification time, size, inode or status-change
// time) and recompiles it.
// The caller swaps the tables at a cycle boundary (controller::set_rules) when the new text
// compiles, and keeps the old ones, printing the diagnostics, when it does not.
#include <cstdint>
#include <optional>
#include <string>

#include "lang/compile.hpp"

namespace sbs {

class rule_watcher {
 public:
  /// Watches `path`, taking its present modification time, size, inode and ctime as "seen".
  explicit rule_watcher(std::string path);

  /// Looks at the file (a stat, cheap enough for every cycle; callers may poll every ~0.2 s).
  /// When it changed since the last look, recompiles it and returns the result; else nothing.
  /// A file that vanished counts as unchanged until it comes back (editors replace files).
  /// Anything but a regular file is refused unopened (a `[file]` diagnostic).
  std::optional<compile_output> poll();

  const std::string& path() const { return path_; }

 private:
  bool stat_changed();
  std::string path_;
  std::int64_t mtime_ns_ = -1;
  std::int64_t ctime_ns_ = -1;
  std::int64_t size_ = -1;
  std::uint64_t inode_ = 0, device_ = 0;
  bool regular_ = true;
};

}  // namespace sbs
