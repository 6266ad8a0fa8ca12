#include "guarded_http.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace sbs::studio {
namespace {

using clock = std::chrono::steady_clock;

std::chrono::milliseconds until(clock::time_point deadline) {
  return std::max(std::chrono::milliseconds(0),
                  std::chrono::duration_cast<std::chrono::milliseconds>(deadline - clock::now()));
}

// Waits for `events` on `fd` until `deadline`; false when it passed first.
bool wait_for(int fd, short events, clock::time_point deadline) {
  for (;;) {
    pollfd p{fd, events, 0};
    int n = ::poll(&p, 1, static_cast<int>(until(deadline).count()));
    if (n < 0 && errno == EINTR) continue;
    return n > 0;
  }
}

void address_of(int fd, bool peer, std::string& ip, int& port) {
  sockaddr_storage a{};
  socklen_t len = sizeof a;
  int r = peer ? ::getpeername(fd, reinterpret_cast<sockaddr*>(&a), &len)
               : ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  if (r != 0) return;
  char text[INET6_ADDRSTRLEN] = {};
  if (a.ss_family == AF_INET) {
    auto* v4 = reinterpret_cast<sockaddr_in*>(&a);
    ::inet_ntop(AF_INET, &v4->sin_addr, text, sizeof text);
    port = ntohs(v4->sin_port);
  } else if (a.ss_family == AF_INET6) {
    auto* v6 = reinterpret_cast<sockaddr_in6*>(&a);
    ::inet_ntop(AF_INET6, &v6->sin6_addr, text, sizeof text);
    port = ntohs(v6->sin6_port);
  }
  ip = text;
}

// A socket whose reads all end by one deadline (the request's), buffered; writes time out.
class deadline_stream : public httplib::Stream {
 public:
  deadline_stream(int fd, clock::time_point read_deadline, clock::duration write_timeout)
      : fd_(fd), read_deadline_(read_deadline), write_timeout_(write_timeout) {}

  bool is_readable() const override { return have_ < got_ || wait_for(fd_, POLLIN, read_deadline_); }
  bool is_writable() const override { return wait_for(fd_, POLLOUT, clock::now() + write_timeout_); }

  ssize_t read(char* ptr, size_t size) override {
    if (have_ == got_) {
      if (!wait_for(fd_, POLLIN, read_deadline_)) return -1;  // too slow: the request is dropped
      ssize_t n;
      do n = ::recv(fd_, buf_, sizeof buf_, 0);
      while (n < 0 && errno == EINTR);
      if (n <= 0) return n;
      have_ = 0, got_ = static_cast<size_t>(n);
    }
    size_t n = std::min(size, got_ - have_);
    std::memcpy(ptr, buf_ + have_, n);
    have_ += n;
    return static_cast<ssize_t>(n);
  }

  ssize_t write(const char* ptr, size_t size) override {
    if (!is_writable()) return -1;
    ssize_t n;
    do n = ::send(fd_, ptr, size, MSG_NOSIGNAL);
    while (n < 0 && errno == EINTR);
    return n;
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override { address_of(fd_, true, ip, port); }
  void get_local_ip_and_port(std::string& ip, int& port) const override { address_of(fd_, false, ip, port); }
  socket_t socket() const override { return fd_; }

 private:
  int fd_;
  clock::time_point read_deadline_;
  clock::duration write_timeout_;
  char buf_[4096];
  size_t have_ = 0, got_ = 0;
};

// Closes after the answer without resetting it away: the client may still be sending a body
// that was refused unread, and closing with unread bytes would send a reset that can discard
// the answer. A bounded wait (1 s, 1 MiB) for the client to close.
void linger_close(int fd) {
  ::shutdown(fd, SHUT_WR);
  auto deadline = clock::now() + std::chrono::seconds(1);
  char sink[16384];
  for (size_t drained = 0; drained < (1u << 20) && wait_for(fd, POLLIN, deadline);) {
    ssize_t n = ::recv(fd, sink, sizeof sink, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    drained += static_cast<size_t>(n);
  }
  ::close(fd);
}

clock::duration seconds(double s) {
  return std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(s));
}

}  // namespace

guarded_http_server::guarded_http_server(connection_limits limits) : limits_(limits) {
  // SO_REUSEADDR only (a restart right after a stop may bind over TIME_WAIT); never
  // SO_REUSEPORT, which httplib sets by default and which lets two servers share a port.
  set_socket_options([](socket_t sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  set_keep_alive_max_count(1);
}

bool guarded_http_server::admit(const std::string& address) {
  std::lock_guard lock(mu_);
  int& n = open_[address];
  if (n >= limits_.per_client) return false;
  ++n;
  return true;
}

void guarded_http_server::release(const std::string& address) {
  std::lock_guard lock(mu_);
  if (--open_[address] <= 0) open_.erase(address);
}

bool guarded_http_server::process_and_close_socket(socket_t sock) {
  std::string address;
  int port = 0;
  address_of(sock, true, address, port);
  if (!admit(address)) {
    static const char busy[] =
        "HTTP/1.1 503 Service Unavailable\r\nConnection: close\r\nContent-Type: text/plain\r\n"
        "Content-Length: 40\r\n\r\ntoo many connections from this address\r\n";
    ::send(sock, busy, sizeof busy - 1, MSG_NOSIGNAL | MSG_DONTWAIT);
    ::close(sock);  // at once: a flood must not hold a thread
    return true;
  }
  deadline_stream stream(sock, clock::now() + seconds(limits_.request_s), seconds(limits_.write_s));
  bool closed = false;
  bool ok = process_request(stream, /*close_connection=*/true, closed, nullptr);
  release(address);
  linger_close(sock);
  return ok;
}

}  // namespace sbs::studio
