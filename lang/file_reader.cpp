#include "file_reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <algorithm>
#include <cstring>

#include <fmt/core.h>

namespace sbs {
namespace {

std::string too_large(std::size_t max_bytes) {
  return fmt::format("file too large: more than the limit of {} bytes", max_bytes);
}

struct fd_closer {
  int fd;
  ~fd_closer() { ::close(fd); }
};

}  // namespace

std::optional<std::string> read_whole_file(const std::string& path, std::string& error,
                                           const read_options& options) {
  if (options.regular_only) {  // judged before opening: opening a device can do things
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
      error = S_ISDIR(st.st_mode) ? "is a directory" : "not a regular file";
      return std::nullopt;
    }
  }
  // O_NONBLOCK: a FIFO put there since the stat must not block the open itself.
  int flags = O_RDONLY | O_CLOEXEC | (options.regular_only ? O_NONBLOCK : 0);
  int fd;
  do fd = ::open(path.c_str(), flags);
  while (fd < 0 && errno == EINTR);
  if (fd < 0) {
    error = errno == EISDIR ? "is a directory" : std::strerror(errno);
    return std::nullopt;
  }
  fd_closer closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    error = std::strerror(errno);
    return std::nullopt;
  }
  if (S_ISDIR(st.st_mode)) {
    error = "is a directory";
    return std::nullopt;
  }
  if (!S_ISREG(st.st_mode) && options.regular_only) {
    error = "not a regular file";
    return std::nullopt;
  }
  if (S_ISREG(st.st_mode) && static_cast<std::uintmax_t>(st.st_size) > options.max_bytes) {
    error = fmt::format("file too large: {} bytes (the limit is {} bytes)", st.st_size, options.max_bytes);
    return std::nullopt;
  }
  std::string text;
  // A pipe's size is unknown: room for the limit + 1 up front, so the text is never copied
  // while it grows (untouched pages cost no memory).
  text.reserve(S_ISREG(st.st_mode) ? static_cast<std::size_t>(st.st_size) : options.max_bytes + 1);
  char chunk[1 << 16];
  // One byte past the limit is enough to know the input is too large.
  while (text.size() <= options.max_bytes) {
    std::size_t want = std::min(sizeof chunk, options.max_bytes + 1 - text.size());
    ssize_t n = ::read(fd, chunk, want);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      error = errno == EISDIR ? "is a directory" : std::strerror(errno);
      return std::nullopt;
    }
    if (n == 0) break;
    text.append(chunk, static_cast<std::size_t>(n));
  }
  if (text.size() > options.max_bytes) {  // grew while being read, a pipe, a device
    error = too_large(options.max_bytes);
    return std::nullopt;
  }
  return text;
}

}  // namespace sbs
