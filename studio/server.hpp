#pragma once
// The studio's HTTP interface (docs/studio.md) over a session, with cpp-httplib: the page, the
// state, Server-Sent Events, explain, controls, scenarios. A local server that a web page
// elsewhere must not drive: it binds loopback only (alone: a taken port is an error), refuses a Host that is not its own address or is given twice (DNS rebinding) and an
// Origin of another site (403), bodies over max_body_bytes however they are sent (413) and
// every path not in its fixed list (404), both before reading any body; slow clients are cut
// off (guarded_http.hpp); it reads no file.
#include <atomic>
#include <cstddef>
#include <memory>
#include <string>
#include <thread>

#include "studio/session.hpp"

namespace httplib {
class Server;
struct Request;
struct Response;
}

namespace sbs::studio {

struct server_options {
  std::string host = "127.0.0.1";      ///< address to listen on
  int port = 8765;                     ///< 0 = any free port
  std::size_t max_body_bytes = 64 * 1024;  ///< whatever the transfer encoding
  int max_streams = 16;                ///< /api/events clients at once; more get 503
  int threads = 32;                    ///< request threads (each stream holds one)
  double request_s = 5;                ///< a request must arrive whole within this
  int per_client = 20;                 ///< connections at once from one address; more get 503
  double events_hz = 30;               ///< most `state` events a second per client
};

/// Why the studio will not listen on `host` ("" when it will): it binds a loopback address
/// only (127.0.0.0/8, ::1, localhost), since it answers no Host but its own and a page from
/// another machine could not use it.
std::string host_refusal(const std::string& host);

class server {
 public:
  server(session& s, server_options o);
  ~server();
  server(const server&) = delete;
  server& operator=(const server&) = delete;

  /// Binds (throws std::runtime_error naming host and port when it cannot, or host_refusal's
  /// reason) and serves on a thread of its own. Returns the port.
  int start();
  /// Stops serving; open streams end.
  void stop();
  int port() const { return port_; }
  /// The page's address, http://HOST:PORT/ (IPv6 hosts in brackets).
  std::string url() const;
  /// /api/events clients connected now.
  int streams() const { return streams_.load(); }

 private:
  void routes();
  /// Everything judged on a request's head, before any body is read: true when it is refused
  /// (the answer is in `res`).
  bool judge_head(const httplib::Request& req, httplib::Response& res) const;
  bool host_allowed(const std::string& host_header) const;
  bool origin_allowed(const std::string& origin) const;

  session& session_;
  server_options o_;
  std::unique_ptr<httplib::Server> http_;
  std::thread thread_;
  int port_ = 0;
  std::atomic<int> streams_{0};
  std::atomic<bool> stopping_{false};
};

}  // namespace sbs::studio
