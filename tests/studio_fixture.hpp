#pragma once
// The studio suites' fixture: a session and a server on a free port over a private copy of the
// paper's file, an HTTP client, and the waits (every one polls for a condition with a generous
// bound, so no verdict depends on timing).
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <doctest/doctest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include "studio/server.hpp"
#include "studio/session.hpp"

namespace sbs::test {

using nlohmann::json;
namespace fs = std::filesystem;

// Polls `done` every 20 ms for up to `seconds` (a bound for a loaded machine, not a timing).
inline bool eventually(const std::function<bool()>& done, double seconds = 120) {
  auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return done();
}

inline std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

inline void write_all(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

// A session and a server on a free port over a private copy of the paper's file.
struct studio_fixture {
  std::string dir, rules;
  std::unique_ptr<sbs::studio::session> session;
  std::unique_ptr<sbs::studio::server> server;
  std::unique_ptr<httplib::Client> client;

  explicit studio_fixture(const std::string& scenario = "s3", double speed = 1,
                          const std::function<void(sbs::studio::session_options&)>& tweak = {},
                          const std::function<void(sbs::studio::server_options&)>& server_tweak = {}) {
    dir = (fs::temp_directory_path() / fs::path("sbs-studio-test-" + std::to_string(::getpid()) + "-" +
                                                std::to_string(counter()++))).string();
    fs::create_directories(dir);
    rules = dir + "/rules.sbs";
    write_all(rules, read_all(SBS_SOURCE_DIR + "/rules/yamada-saito.sbs"));
    sbs::studio::session_options o;
    o.rules_file = rules;
    o.scenarios = sbs::studio::list_scenarios(SBS_SOURCE_DIR + "/sim/scenarios");
    for (auto& e : o.scenarios)
      if (e.name == scenario) o.scenario = e.path;
    REQUIRE(!o.scenario.empty());
    o.speed = speed;
    o.reload_poll_s = 0.02;
    if (tweak) tweak(o);
    session = std::make_unique<sbs::studio::session>(o);
    sbs::studio::server_options so{"127.0.0.1", 0};
    if (server_tweak) server_tweak(so);
    server = std::make_unique<sbs::studio::server>(*session, so);
    server->start();
    session->start();
    client = std::make_unique<httplib::Client>("127.0.0.1", server->port());
    client->set_read_timeout(30, 0);
  }
  ~studio_fixture() {
    server->stop();
    session->stop();
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  static int& counter() {
    static int n = 0;
    return n;
  }
  json state() {
    auto r = client->Get("/api/state");
    REQUIRE(r);
    REQUIRE(r->status == 200);
    return json::parse(r->body);
  }
  json control(const json& body, int expect = 200) {
    auto r = client->Post("/api/control", body.dump(), "application/json");
    REQUIRE(r);
    CHECK(r->status == expect);
    return json::parse(r->body);
  }
};

// Reads Server-Sent Events from `path` until `want` `state` events arrived; their JSON.
inline std::vector<json> read_events(int port, int want, std::atomic<int>* rules_events = nullptr) {
  httplib::Client c("127.0.0.1", port);
  c.set_read_timeout(60, 0);
  std::vector<json> got;
  std::string buf;
  c.Get("/api/events", [&](const char* data, size_t n) {
    buf.append(data, n);
    for (size_t end; (end = buf.find("\n\n")) != std::string::npos; buf.erase(0, end + 2)) {
      std::string ev = buf.substr(0, end), name, payload;
      for (size_t a = 0; a < ev.size();) {
        size_t b = ev.find('\n', a);
        if (b == std::string::npos) b = ev.size();
        std::string line = ev.substr(a, b - a);
        if (line.rfind("event: ", 0) == 0) name = line.substr(7);
        if (line.rfind("data: ", 0) == 0) payload += line.substr(6);
        a = b + 1;
      }
      if (rules_events && name == "rules") ++*rules_events;
      if (name == "state") got.push_back(json::parse(payload));
    }
    return static_cast<int>(got.size()) < want;
  });
  return got;
}

}  // namespace sbs::test
