#include "save_watcher.hpp"

#include <sys/stat.h>

#include "lang/file_reader.hpp"

namespace sbs::studio {

file_signature stat_signature(const std::string& path) {
  file_signature s;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return s;
  s.exists = true;
  s.regular = S_ISREG(st.st_mode);
  s.size = static_cast<std::int64_t>(st.st_size);
  s.mtime_ns = static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
  s.ctime_ns = static_cast<std::int64_t>(st.st_ctim.tv_sec) * 1000000000 + st.st_ctim.tv_nsec;
  s.inode = static_cast<std::uint64_t>(st.st_ino);
  s.device = static_cast<std::uint64_t>(st.st_dev);
  return s;
}

bool save_debounce::ready(const file_signature& seen, time_point now) {
  if (seen == taken_) {
    candidate_.reset();
    return false;
  }
  if (!candidate_ || !(candidate_->first == seen)) {
    candidate_ = std::make_pair(seen, now);
    return false;
  }
  return now - candidate_->second >= quiet_;
}

save_watcher::save_watcher(std::string path, double quiet_s)
    : path_(std::move(path)),
      debounce_(stat_signature(path_), std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                           std::chrono::duration<double>(quiet_s))) {}

rules_save save_watcher::read_now(const std::string& path) {
  rules_save r;
  r.text = read_whole_file(path, r.error, read_options{max_rules_bytes, true});
  return r;
}

std::optional<rules_save> save_watcher::poll(std::chrono::steady_clock::time_point now) {
  auto seen = stat_signature(path_);
  if (!debounce_.ready(seen, now)) return std::nullopt;
  if (!seen.exists) {
    debounce_.take(seen);
    rules_save gone;
    gone.gone = true;
    gone.error = "the file is gone (deleted or moved away); the rules in use keep running, and it is loaded "
                 "again when it is back";
    return gone;
  }
  auto save = read_now(path_);
  if (save.text && !(stat_signature(path_) == seen)) {  // written to while it was read
    debounce_.restart();
    return std::nullopt;
  }
  debounce_.take(seen);
  return save;
}

}  // namespace sbs::studio
