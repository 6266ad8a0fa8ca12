#include "pty.hpp"

#include <fcntl.h>
#include <stdlib.h>
#include <unistd.h>

#include <fmt/core.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "serial_port.hpp"

namespace sbs {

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

}  // namespace sbs
