#pragma once
// A serial line (or the slave side of a pseudo-terminal) in raw 8N2 mode, read and written
// with timeouts through poll(2). Knows bytes only; the protocol is khepera_protocol.hpp's.
#include <cstddef>
#include <string>
#include <string_view>

#include "runtime/robot.hpp"

namespace sbs {

/// The device is held by another process (a second driver, a terminal program): nothing was
/// sent. what() reads "/dev/pts/3 is in use by another process".
class port_busy_error : public robot_error {
 public:
  using robot_error::robot_error;
};

/// True for the rates a port can be set to: 9600, 19200, 38400 (the Khepera's), 57600 and
/// 115200 baud (the e-puck's); which one a robot talks at is its dialect's (serial_dialect.hpp).
bool supported_baud(int baud);

/// Puts a terminal fd in raw mode, 8 data bits, no parity, `stop_bits` (1 or 2) stop bits, no
/// flow control, at `baud` (0 = leave the rate). A pseudo-terminal accepts the rate and ignores
/// it. Returns false with errno set if tcgetattr/tcsetattr fail.
bool make_raw(int fd, int baud, int stop_bits = 2);

/// An open serial port. Move-only; closes its fd. Errors are thrown as sbs::robot_error with
/// the device, what was attempted and the system's message.
class serial_port {
 public:
  /// Opens `path` (e.g. /dev/ttyUSB0 or a pty's /dev/pts/N) in raw 8N1 or 8N2 (`stop_bits`)
  /// at `baud`, for this process alone: an advisory lock (flock, which binds root too) and
  /// TIOCEXCL (which refuses other users' opens), both taken before the line is touched.
  /// Throws port_busy_error when another process holds the device, robot_error otherwise.
  static serial_port open(const std::string& path, int baud, int stop_bits = 2);
  /// Adopts an already open fd (tests); it is made non-blocking, not reconfigured.
  serial_port(int fd, std::string name, int baud);
  serial_port(serial_port&&) noexcept;
  serial_port& operator=(serial_port&&) noexcept;
  serial_port(const serial_port&) = delete;
  serial_port& operator=(const serial_port&) = delete;
  /// Clears TIOCEXCL if open() set it (a pty outlives its drivers, and so would the flag),
  /// then closes, which releases the lock.
  ~serial_port();

  /// What a read gave: `n` bytes (0 on a timeout), or a hang-up (the other end is gone).
  struct read_result {
    std::size_t n = 0;
    bool hangup = false;
  };
  /// Waits up to `timeout_s` seconds for bytes and reads what is there (up to `cap`).
  read_result read_some(char* buf, std::size_t cap, double timeout_s);
  /// Writes every byte, waiting up to `timeout_s` seconds in all; throws on a timeout or a
  /// hang-up.
  void write_all(std::string_view bytes, double timeout_s);
  /// Reads and discards input until the line has been quiet for `quiet_s` (or `max_s` passed);
  /// returns what was discarded. Throws on a hang-up.
  std::string drain(double quiet_s, double max_s);

  int fd() const { return fd_; }
  const std::string& name() const { return name_; }
  /// The configured rate, baud (a pty ignores it).
  int baud() const { return baud_; }

 private:
  void close();
  int fd_ = -1;
  std::string name_;
  int baud_ = 0;
  bool exclusive_ = false;  // open() set TIOCEXCL
};

}  // namespace sbs
