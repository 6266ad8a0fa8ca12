#include "rule_watcher.hpp"

#include <sys/stat.h>

#include <fmt/core.h>

namespace sbs {

rule_watcher::rule_watcher(std::string path) : path_(std::move(path)) { stat_changed(); }

bool rule_watcher::stat_changed() {
  struct stat st {};
  if (::stat(path_.c_str(), &st) != 0) return false;
  std::int64_t mtime = static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
  std::int64_t ctime = static_cast<std::int64_t>(st.st_ctim.tv_sec) * 1000000000 + st.st_ctim.tv_nsec;
  std::int64_t size = static_cast<std::int64_t>(st.st_size);
  // The inode: an editor that saves by writing a new file and renaming it over the old one
  // can leave mtime and size as they were (same second on a coarse clock, same length); the
  // ctime: a same-size edit within one mtime tick, or a touch that set mtime back.
  std::uint64_t dev = static_cast<std::uint64_t>(st.st_dev), ino = static_cast<std::uint64_t>(st.st_ino);
  regular_ = S_ISREG(st.st_mode);
  bool changed = mtime != mtime_ns_ || size != size_ || ctime != ctime_ns_ || ino != inode_ || dev != device_;
  mtime_ns_ = mtime;
  ctime_ns_ = ctime;
  size_ = size;
  inode_ = ino;
  device_ = dev;
  return changed;
}

std::optional<compile_output> rule_watcher::poll() {
  if (!stat_changed()) return std::nullopt;
  if (!regular_) {  // a FIFO's open would wait for a writer, and the run with it
    compile_output out;
    out.diagnostics.push_back({path_, {}, severity::error, "file",
                               fmt::format("cannot read `{}`: not a regular file", path_), path_, {}});
    return out;
  }
  return compile_file(path_);
}

}  // namespace sbs
