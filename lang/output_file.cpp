#include "output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <streambuf>
#include <vector>

#include <fmt/format.h>

namespace sbs {

output_error::output_error(const std::string& path, const std::string& reason)
    : std::runtime_error("cannot write `" + path + "`: " + reason), path_(path) {}

namespace {

// A stream buffer over a file descriptor that remembers the first failed write's errno.
class fd_buffer : public std::streambuf {
 public:
  explicit fd_buffer(int fd) : fd_(fd), buf_(1 << 16) { setp(buf_.data(), buf_.data() + buf_.size()); }
  int error() const { return error_; }
  bool drain() {
    const char* p = pbase();
    std::size_t n = static_cast<std::size_t>(pptr() - pbase());
    while (n > 0 && !error_) {
      ssize_t w = ::write(fd_, p, n);
      if (w < 0) {
        if (errno == EINTR) continue;
        error_ = errno;
        break;
      }
      if (w == 0) {
        error_ = EIO;
        break;
      }
      p += w;
      n -= static_cast<std::size_t>(w);
    }
    setp(buf_.data(), buf_.data() + buf_.size());
    return !error_;
  }

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  int fd_;
  std::vector<char> buf_;
  int error_ = 0;
};

// The file a chain of symlinks at `path` ends at (relative links read from their own folder);
// `path` itself when it is no symlink. A loop or a chain longer than 40 is left to open() to refuse.
std::filesystem::path final_target(const std::string& path) {
  std::filesystem::path p(path);
  for (int hops = 0; hops < 40; ++hops) {
    std::error_code ec;
    if (!std::filesystem::is_symlink(std::filesystem::symlink_status(p, ec))) return p;
    auto next = std::filesystem::read_symlink(p, ec);
    if (ec) return p;
    p = next.is_absolute() ? next : p.parent_path() / next;
  }
  return p;
}

}  // namespace

struct output_file::impl {
  int fd = -1;
  std::string temp;    // "" when writing in place
  std::string target;  // what the temporary is renamed to: path_, or the file its symlinks name
  fd_buffer buf;
  std::ostream os;
  bool done = false;
  explicit impl(int f) : fd(f), buf(f), os(&buf) {}
};

output_file::output_file(std::string path) : path_(std::move(path)) {
  if (path_.empty()) throw output_error(path_, "empty file name");
  struct stat st {};
  int fd = -1;
  std::string temp;
  if (::stat(path_.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) throw output_error(path_, "is a directory");
  if (::stat(path_.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    fd = ::open(path_.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
    if (fd < 0) throw output_error(path_, std::strerror(errno));
  } else {
    // A symlink is written through: the temporary goes beside its target and replaces that.
    std::filesystem::path p = final_target(path_);
    std::string dir = p.has_parent_path() ? p.parent_path().string() : ".";
    // A short fixed name, not NAME's: a final name near NAME_MAX (255) must still work.
    std::string tmpl = dir + "/.tmp-XXXXXX";
    std::vector<char> name(tmpl.begin(), tmpl.end());
    name.push_back('\0');
    fd = ::mkostemp(name.data(), O_CLOEXEC);
    // The file is written beside its name and renamed into place: say so, or ENOENT for a
    // file that exists (/proc/version) would read as nonsense.
    if (fd < 0) throw output_error(path_, fmt::format("cannot create a file in `{}`: {}", dir, std::strerror(errno)));
    temp = name.data();
    // A replaced file keeps its permissions; a new one gets the usual 0666 & ~umask.
    struct stat old {};
    if (::stat(path_.c_str(), &old) == 0) {
      ::fchmod(fd, old.st_mode & 07777);
    } else {
      mode_t mask = ::umask(0);
      ::umask(mask);
      ::fchmod(fd, 0666 & ~mask);
    }
  }
  impl_ = std::make_unique<impl>(fd);
  impl_->temp = temp;
  impl_->target = temp.empty() ? path_ : final_target(path_).string();
}

output_file::~output_file() {
  if (!impl_ || impl_->done) return;
  ::close(impl_->fd);
  if (!impl_->temp.empty()) ::unlink(impl_->temp.c_str());
}

std::ostream& output_file::stream() { return impl_->os; }

void output_file::check() const {
  if (impl_->buf.error()) throw output_error(path_, std::strerror(impl_->buf.error()));
  if (!impl_->os) throw output_error(path_, "the stream failed");
}

void output_file::flush() {
  impl_->os.flush();
  check();
}

void output_file::commit() {
  if (impl_->done) return;
  flush();
  impl_->done = true;
  int fd = impl_->fd;
  if (::close(fd) != 0) {
    int e = errno;
    if (!impl_->temp.empty()) ::unlink(impl_->temp.c_str());
    throw output_error(path_, std::strerror(e));
  }
  if (!impl_->temp.empty() && ::rename(impl_->temp.c_str(), impl_->target.c_str()) != 0) {
    int e = errno;
    ::unlink(impl_->temp.c_str());
    throw output_error(path_, std::strerror(e));
  }
}

void write_output_file(const std::string& path, std::string_view text) {
  output_file f(path);
  f.stream().write(text.data(), static_cast<std::streamsize>(text.size()));
  f.commit();
}

}  // namespace sbs
