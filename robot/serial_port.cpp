#include "serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <fmt/core.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <iterator>
#include <string>
#include <thread>
#include <utility>

namespace sbs {

namespace {

/// The rates a port can be set to, baud, with termios' constants: the one list (serial_port.hpp).
constexpr std::pair<int, speed_t> port_rates[] = {
    {9600, B9600}, {19200, B19200}, {38400, B38400}, {57600, B57600}, {115200, B115200}};

speed_t speed_constant(int baud) {
  for (const auto& [rate, constant] : port_rates)
    if (rate == baud) return constant;
  return 0;
}

/// The rates for a message: "9600, 19200, 38400, 57600 or 115200".
std::string port_rates_text() {
  std::string out;
  const std::size_t n = std::size(port_rates);
  for (std::size_t i = 0; i < n; ++i) out += fmt::format("{}{}", i == 0 ? "" : i + 1 == n ? " or " : ", ", port_rates[i].first);
  return out;
}

double now_s() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

int poll_ms(double s) { return s <= 0 ? 0 : static_cast<int>(std::ceil(s * 1000.0)); }

port_busy_error busy(const std::string& path) {
  return port_busy_error(fmt::format("{} is in use by another process", path));
}

// The advisory lock; a second try after 10 ms, because the emulator holds it for a moment when
// it checks for a driver that died (pty::release_stale_exclusive).
bool lock_exclusive(int fd) {
  for (int attempt = 0; attempt < 2; ++attempt) {
    if (attempt > 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    int r;
    while ((r = ::flock(fd, LOCK_EX | LOCK_NB)) != 0 && errno == EINTR) {
    }
    if (r == 0 || errno != EWOULDBLOCK) return true;  // locked, or no locks here (TIOCEXCL still holds)
  }
  return false;
}

}  // namespace

bool supported_baud(int baud) { return speed_constant(baud) != 0; }

bool make_raw(int fd, int baud, int stop_bits) {
  termios t{};
  if (tcgetattr(fd, &t) != 0) return false;
  cfmakeraw(&t);
  t.c_cflag &= ~(PARENB | CSIZE | CRTSCTS);
  t.c_cflag |= CS8 | CLOCAL | CREAD;  // 8 data bits, no parity, ignore modem lines
  if (stop_bits == 2) t.c_cflag |= CSTOPB;
  else t.c_cflag &= ~CSTOPB;
  t.c_iflag &= ~(IXON | IXOFF | IXANY);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  if (baud != 0) {
    speed_t s = speed_constant(baud);
    if (s == 0) {
      errno = EINVAL;
      return false;
    }
    cfsetispeed(&t, s);
    cfsetospeed(&t, s);
  }
  return tcsetattr(fd, TCSANOW, &t) == 0;
}

serial_port serial_port::open(const std::string& path, int baud, int stop_bits) {
  if (!supported_baud(baud))
    throw robot_error(fmt::format("{}: {} baud is not a supported rate ({})", path, baud, port_rates_text()));
  int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0 && errno == EBUSY) throw busy(path);  // another process set TIOCEXCL
  if (fd < 0)
    throw robot_error(fmt::format("{}: cannot open: {}", path, std::strerror(errno)));
  if (!isatty(fd)) {
    ::close(fd);
    throw robot_error(fmt::format("{}: not a serial port or terminal", path));
  }
  // One driver per robot, before the line is touched. Root passes TIOCEXCL, so the lock is what
  // stops a second `sbs run`; TIOCEXCL stops programs that do not lock.
  if (!lock_exclusive(fd)) {
    ::close(fd);
    throw busy(path);
  }
  const bool exclusive = ioctl(fd, TIOCEXCL) == 0;
  auto fail = [&](const std::string& what) {
    if (exclusive) ioctl(fd, TIOCNXCL);
    ::close(fd);
    throw robot_error(what);
  };
  if (!make_raw(fd, baud, stop_bits)) {
    int e = errno;
    fail(fmt::format("{}: cannot set raw 8N{} at {} baud: {}", path, stop_bits, baud, std::strerror(e)));
  }
  tcflush(fd, TCIOFLUSH);
  serial_port p(fd, path, baud);
  p.exclusive_ = exclusive;
  return p;
}

serial_port::serial_port(int fd, std::string name, int baud)
    : fd_(fd), name_(std::move(name)), baud_(baud) {
  int fl = fcntl(fd_, F_GETFL);
  if (fl >= 0) fcntl(fd_, F_SETFL, fl | O_NONBLOCK);
}

serial_port::serial_port(serial_port&& o) noexcept
    : fd_(o.fd_), name_(std::move(o.name_)), baud_(o.baud_), exclusive_(o.exclusive_) {
  o.fd_ = -1;
}

serial_port& serial_port::operator=(serial_port&& o) noexcept {
  if (this != &o) {
    close();
    fd_ = o.fd_;
    name_ = std::move(o.name_);
    baud_ = o.baud_;
    exclusive_ = o.exclusive_;
    o.fd_ = -1;
  }
  return *this;
}

serial_port::~serial_port() { close(); }

void serial_port::close() {
  if (fd_ < 0) return;
  if (exclusive_) ioctl(fd_, TIOCNXCL);
  ::close(fd_);
  fd_ = -1;
}

serial_port::read_result serial_port::read_some(char* buf, std::size_t cap, double timeout_s) {
  double deadline = now_s() + timeout_s;
  for (;;) {
    pollfd p{fd_, POLLIN, 0};
    int r = ::poll(&p, 1, poll_ms(deadline - now_s()));
    if (r < 0) {
      if (errno == EINTR) {
        // A signal (Ctrl-C) wakes us: let the caller look at its stop flag.
        return {};
      }
      throw robot_error(fmt::format("{}: poll failed: {}", name_, std::strerror(errno)));
    }
    if (r == 0) return {};
    if (p.revents & POLLIN) {
      ssize_t n = ::read(fd_, buf, cap);
      if (n > 0) return {static_cast<std::size_t>(n), false};
      if (n == 0) return {0, true};
      if (errno == EAGAIN || errno == EINTR) continue;
      if (errno == EIO) return {0, true};  // a pty whose master closed
      throw robot_error(fmt::format("{}: read failed: {}", name_, std::strerror(errno)));
    }
    if (p.revents & (POLLHUP | POLLERR | POLLNVAL)) return {0, true};
  }
}

void serial_port::write_all(std::string_view bytes, double timeout_s) {
  double deadline = now_s() + timeout_s;
  while (!bytes.empty()) {
    ssize_t n = ::write(fd_, bytes.data(), bytes.size());
    if (n > 0) {
      bytes.remove_prefix(static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno != EAGAIN)
      throw robot_error(fmt::format("{}: write failed ({}): the line hung up?", name_,
                                    std::strerror(errno)));
    double left = deadline - now_s();
    if (left <= 0)
      throw robot_error(fmt::format("{}: write timed out after {:.0f} ms with {} bytes unsent",
                                    name_, timeout_s * 1000, bytes.size()));
    pollfd p{fd_, POLLOUT, 0};
    int r = ::poll(&p, 1, poll_ms(left));
    if (r > 0 && (p.revents & (POLLHUP | POLLERR)) && !(p.revents & POLLOUT))
      throw robot_error(fmt::format("{}: the line hung up while writing", name_));
  }
}

std::string serial_port::drain(double quiet_s, double max_s) {
  std::string dropped;
  double end = now_s() + max_s;
  char buf[256];
  while (now_s() < end) {
    auto r = read_some(buf, sizeof buf, quiet_s);
    if (r.hangup) throw robot_error(fmt::format("{}: the line hung up", name_));
    if (r.n == 0) break;
    if (dropped.size() < 4096) dropped.append(buf, r.n);
  }
  return dropped;
}

}  // namespace sbs
