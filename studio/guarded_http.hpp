#pragma once
// cpp-httplib's server with the defences a local server needs against a slow or greedy
// client: one request per connection, read whole within a deadline (a client that sends its
// head a byte a second is cut off, not waited for), at most so many connections at once per
// client address (the rest get 503 at once), and a listening socket of its own (no
// SO_REUSEPORT: a second server on a taken port fails to bind instead of sharing it).
#include <chrono>
#include <cstddef>
#include <map>
#include <mutex>
#include <string>

#include <httplib.h>

namespace sbs::studio {

struct connection_limits {
  double request_s = 5;             ///< the whole request (head and body) must arrive within this
  double write_s = 5;               ///< a write that cannot go on this long drops the client
  int per_client = 20;              ///< connections at once from one address
};

class guarded_http_server : public httplib::Server {
 public:
  explicit guarded_http_server(connection_limits limits);

 private:
  bool process_and_close_socket(socket_t sock) override;
  bool admit(const std::string& address);
  void release(const std::string& address);

  connection_limits limits_;
  std::mutex mu_;
  std::map<std::string, int> open_;  ///< connections now, per client address
};

}  // namespace sbs::studio
