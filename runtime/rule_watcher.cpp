#include "rule_watcher.hpp"

#include <sys/stat.h>

namespace sbs {

rule_watcher::rule_watcher(std::string path) : path_(std::move(path)) { stat_changed(); }

bool rule_watcher::stat_changed() {
  struct stat st {};
  if (::stat(path_.c_str(), &st) != 0) return false;
  std::int64_t mtime = static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
  std::int64_t size = static_cast<std::int64_t>(st.st_size);
  bool changed = mtime != mtime_ns_ || size != size_;
  mtime_ns_ = mtime;
  size_ = size;
  return changed;
}

std::optional<compile_output> rule_watcher::poll() {
  if (!stat_changed()) return std::nullopt;
  return compile_file(path_);
}

}  // namespace sbs
