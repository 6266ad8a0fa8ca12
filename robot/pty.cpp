#include "pty.hpp"

#include <fcntl.h>
#include <stdlib.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <fmt/core.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "serial_port.hpp"

namespace sbs {

namespace {
// A number from a /proc file; -1 when there is none (not Linux, no /proc).
long long proc_number(const char* path) {
  std::ifstream f(path);
  long long v = -1;
  if (!(f >> v)) return -1;
  return v;
}
}  // namespace

void reserve_ptys(std::size_t n) {
  const long long max = proc_number("/proc/sys/kernel/pty/max"), used = proc_number("/proc/sys/kernel/pty/nr");
  if (max >= 0 && used >= 0 && static_cast<long long>(n) > max - used)
    throw std::runtime_error(fmt::format(
        "{} robots need {} pseudo-terminals; the system allows {} more (kernel.pty.max = {}, {} in use; "
        "raise it with sysctl)", n, n, std::max(0LL, max - used), max, used));
  const rlim_t want = static_cast<rlim_t>(2 * n + 64);  // ours, plus stdio, files and a margin
  rlimit r{};
  if (getrlimit(RLIMIT_NOFILE, &r) != 0 || r.rlim_cur >= want) return;
  if (r.rlim_max != RLIM_INFINITY && r.rlim_max < want)
    throw std::runtime_error(fmt::format("{} robots need about {} open files (two a pseudo-terminal); the limit is "
                                         "{} (ulimit -n)", n, want, r.rlim_max));
  r.rlim_cur = want;
  if (setrlimit(RLIMIT_NOFILE, &r) != 0)
    throw std::runtime_error(fmt::format("cannot raise the limit on open files to {}: {}", want, std::strerror(errno)));
}

pty pty::open() {
  auto fail = [](const char* what) {
    throw std::runtime_error(fmt::format("cannot create a pseudo-terminal: {}: {}", what,
                                         std::strerror(errno)));
  };
  pty p;
  p.master_ = posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (p.master_ < 0) fail("posix_openpt");
  if (grantpt(p.master_) != 0) fail("grantpt");
  if (unlockpt(p.master_) != 0) fail("unlockpt");
  char name[128];
  if (ptsname_r(p.master_, name, sizeof name) != 0) fail("ptsname");
  p.path_ = name;
  // Holding a slave fd keeps the master from reporting POLLHUP (and EIO on read) whenever no
  // driver has the device open.
  p.slave_ = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC | O_NONBLOCK);
  if (p.slave_ < 0) fail("open slave");
  if (!make_raw(p.slave_, 38400)) fail("raw mode");
  int fl = fcntl(p.master_, F_GETFL);
  if (fl < 0 || fcntl(p.master_, F_SETFL, fl | O_NONBLOCK) != 0) fail("O_NONBLOCK");
  return p;
}

pty::pty(pty&& o) noexcept : master_(o.master_), slave_(o.slave_), path_(std::move(o.path_)) {
  o.master_ = o.slave_ = -1;
}

pty& pty::operator=(pty&& o) noexcept {
  if (this != &o) {
    close();
    master_ = o.master_;
    slave_ = o.slave_;
    path_ = std::move(o.path_);
    o.master_ = o.slave_ = -1;
  }
  return *this;
}

pty::~pty() { close(); }

void pty::close() {
  if (master_ >= 0) ::close(master_);
  if (slave_ >= 0) ::close(slave_);
  master_ = slave_ = -1;
}

bool pty::release_stale_exclusive() {
  int exclusive = 0;
  if (slave_ < 0 || ioctl(slave_, TIOCGEXCL, &exclusive) != 0 || !exclusive) return false;
  if (flock(slave_, LOCK_EX | LOCK_NB) != 0) return false;  // a driver is there
  ioctl(slave_, TIOCNXCL);
  flock(slave_, LOCK_UN);
  return true;
}

}  // namespace sbs
