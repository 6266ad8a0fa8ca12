#include "pty_server.hpp"

#include <poll.h>
#include <unistd.h>

#include <fmt/core.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>
#include <stdexcept>

namespace sbs {

namespace {

double now_s() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

// Wall seconds between checks for a stale exclusive flag: a later driver waits at most this.
constexpr double stale_check_s = 0.25;

struct pending_reply {
  double release_s;
  std::string bytes;
};

struct channel_state {
  std::deque<pending_reply> out;
  double line_busy_until = 0;
};

// Writes what the master takes; a full buffer means nobody reads the device: drop the rest,
// as a cable with no one at the other end would.
long write_or_drop(int fd, const std::string& bytes, long& dropped) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    break;
  }
  dropped += static_cast<long>(bytes.size() - done);
  return static_cast<long>(done);
}

}  // namespace

pty_server_stats serve_ptys(const std::vector<pty_channel>& channels,
                            const pty_server_options& o) {
  pty_server_stats stats;
  std::vector<channel_state> state(channels.size());
  std::vector<pollfd> fds;
  const double tick = o.tick_s > 0 ? o.tick_s : 0.01;
  double next_tick = now_s() + tick;
  double next_stale_check = now_s();
  char buf[512];
  for (;;) {
    if (o.should_stop && o.should_stop()) return stats;
    double now = now_s();
    // Ticks due: step the world; when far behind, skip ahead instead of spiralling.
    if (now >= next_tick) {
      if (now - next_tick > 10 * tick) {
        long skipped = static_cast<long>((now - next_tick) / tick);
        stats.late_ticks += skipped;
        next_tick += skipped * tick;
      }
      while (now >= next_tick) {
        if (o.tick) o.tick();
        for (auto& c : channels) c.emulator->world_advanced();
        ++stats.ticks;
        next_tick += tick;
      }
    }
    if (now >= next_stale_check) {  // a driver that died holding TIOCEXCL (pty.hpp)
      for (auto& c : channels) c.port->release_stale_exclusive();
      next_stale_check = now + stale_check_s;
    }
    // Replies due.
    double wake = std::min(next_tick, next_stale_check);
    for (std::size_t i = 0; i < channels.size(); ++i) {
      auto& q = state[i].out;
      while (!q.empty() && q.front().release_s <= now) {
        stats.bytes_out += write_or_drop(channels[i].port->master(), q.front().bytes,
                                         stats.bytes_dropped);
        q.pop_front();
      }
      if (!q.empty()) wake = std::min(wake, q.front().release_s);
    }
    fds.clear();
    for (auto& c : channels) fds.push_back({c.port->master(), POLLIN, 0});
    if (o.eof_fd >= 0) fds.push_back({o.eof_fd, POLLIN, 0});
    // ppoll: pacing needs better than poll's millisecond (a reply at 38400 baud is ~4 ms).
    double wait = std::max(0.0, wake - now_s());
    timespec ts{static_cast<time_t>(wait), static_cast<long>((wait - std::floor(wait)) * 1e9)};
    int r = ::ppoll(fds.data(), fds.size(), &ts, nullptr);
    if (r < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(fmt::format("emulator: poll failed: {}", std::strerror(errno)));
    }
    if (r == 0) continue;
    now = now_s();
    for (std::size_t i = 0; i < channels.size(); ++i) {
      if (!(fds[i].revents & POLLIN)) continue;
      ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
      if (n <= 0) continue;  // EAGAIN; we hold a slave fd, so no hang-up here
      stats.bytes_in += n;
      std::string reply = channels[i].emulator->receive(std::string_view(buf, std::size_t(n)));
      if (o.pace_baud <= 0) {
        if (!reply.empty())
          stats.bytes_out += write_or_drop(fds[i].fd, reply, stats.bytes_dropped);
        continue;
      }
      // The command's bytes and the reply's share the line's time (half duplex in practice:
      // a driver waits for each reply).
      auto& s = state[i];
      double start = std::max(now, s.line_busy_until);
      s.line_busy_until =
          start + double(std::size_t(n) + reply.size()) * channels[i].emulator->bits_per_char() / o.pace_baud;
      if (!reply.empty()) s.out.push_back({s.line_busy_until, std::move(reply)});
    }
    if (o.eof_fd >= 0) {
      auto& f = fds.back();
      if (f.revents & (POLLIN | POLLHUP)) {
        ssize_t n = ::read(o.eof_fd, buf, sizeof buf);
        if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) {
          stats.why = pty_server_stats::reason::eof;
          return stats;
        }
      }
    }
  }
}

}  // namespace sbs
