// The studio's HTTP interface (docs/studio.md) through a real HTTP client: every endpoint, the
// security answers (403, 404, 413), eight streams at once, a stream that stops reading (the
// run goes on), and hot reload good / broken / fixed as /api/state shows it. No assertion
// depends on timing: every wait polls for a condition with a generous bound.
#include <doctest/doctest.h>

#include <arpa/inet.h>
#include <sys/wait.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "lang/compile.hpp"
#include "lang/explain.hpp"
#include "studio/server.hpp"
#include "studio/session.hpp"
#include "studio_fixture.hpp"

using nlohmann::json;
namespace fs = std::filesystem;

using namespace sbs::test;

TEST_CASE("the page and the state: every key of docs/studio.md") {
  studio_fixture f;
  auto page = f.client->Get("/");
  REQUIRE(page);
  CHECK(page->status == 200);
  CHECK(page->get_header_value("Content-Type").find("text/html") == 0);
  CHECK(page->body.find("SbsPlayer") != std::string::npos);  // the shared player is in it
  CHECK(page->body.find("/*STUDIO_JS*/") == std::string::npos);
  CHECK(page->body.find("src=\"http") == std::string::npos);  // nothing fetched from elsewhere

  REQUIRE(eventually([&] { return f.state()["cycle"].get<long>() > 0; }));
  auto s = f.state();
  for (auto key : {"time_s", "cycle", "running", "speed", "scenario", "seed", "rules", "robots", "boxes", "diagnostics"})
    CHECK_MESSAGE(s.contains(key), key);
  CHECK(s["scenario"] == "s3");
  CHECK(s["running"] == true);
  CHECK(s["rules"]["file"] == f.rules);
  CHECK(s["rules"]["version"] == 1);
  CHECK(s["diagnostics"].empty());
  REQUIRE(s["robots"].size() == 4);
  for (auto& r : s["robots"])
    for (auto key : {"name", "x_mm", "y_mm", "heading_deg", "situation", "behavior", "action", "states"})
      CHECK_MESSAGE(r.contains(key), key);
  REQUIRE(s["boxes"].size() == 1);
  for (auto key : {"name", "x_mm", "y_mm", "angle_deg", "at_goal"}) CHECK_MESSAGE(s["boxes"][0].contains(key), key);
  CHECK(!s["rules"]["lint"]["coverage"].empty());
}

namespace {
// This process's resident memory, MB (/proc/self/status).
long rss_mb() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6)) / 1024;
  return -1;
}
}  // namespace

TEST_CASE("wait_for_page: the first run stays at 0 s until a page opens, then runs") {
  studio_fixture f("s3", 1, [](sbs::studio::session_options& o) { o.wait_for_page = true; });
  REQUIRE(eventually([&] { return f.state()["loading"] == false; }));
  auto s = f.state();
  CHECK(s["waiting_for_page"] == true);
  CHECK(s["running"] == false);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // (only a chance to move)
  CHECK(f.state()["cycle"] == 0);
  CHECK(f.state()["time_s"] == 0);
  auto page = f.client->Get("/");
  REQUIRE(page);
  REQUIRE(eventually([&] { return f.state()["cycle"].get<long>() > 0; }));
  CHECK(f.state()["waiting_for_page"] == false);
  CHECK(f.state()["running"] == true);
}

TEST_CASE("a box that reaches the goal: when, to the cycle, and it stays said") {
  // One robot 120 mm behind a light box facing the goal (tests/scenarios/s1-fixed.toml).
  studio_fixture f("s3", 0, [](sbs::studio::session_options& o) {
    o.scenario = SBS_SOURCE_DIR + "/tests/scenarios/s1-fixed.toml";
  });
  auto first = f.state();
  REQUIRE(first["boxes"].size() == 1);
  CHECK(first["boxes"][0]["at_goal_s"].is_null());
  REQUIRE(eventually([&] { return f.state()["boxes"][0]["at_goal"] == true; }));
  auto s = f.state();
  REQUIRE(s["boxes"][0]["at_goal_s"].is_number());
  double at = s["boxes"][0]["at_goal_s"];
  CHECK(at > 0);
  CHECK(at <= s["time_s"].get<double>());
  CHECK(std::abs(at * 10 - std::round(at * 10)) < 1e-6);  // a cycle boundary (100 ms)
  REQUIRE(eventually([&] { return f.state()["time_s"].get<double>() > at + 1; }));
  CHECK(f.state()["boxes"][0]["at_goal_s"] == at);
}

TEST_CASE("a restart into a swarm is answered at once; switching back gives its memory back") {
  studio_fixture f;
  REQUIRE(eventually([&] { return f.state()["cycle"].get<long>() > 0; }));
  const long before = rss_mb();
  auto r = f.control({{"command", "restart"}, {"value", {{"scenario", "swarm-10k"}}}});
  CHECK(r["loading"] == true);  // answered before the world of 10,000 robots is built
  CHECK(r["scenario"] == "swarm-10k");
  REQUIRE(eventually([&] { return f.state()["loading"] == false && f.state()["cycle"].get<long>() > 0; }));
  CHECK(f.state()["robots"].size() == 10000);
  const long swarm = rss_mb();
  f.control({{"command", "restart"}, {"value", {{"scenario", "s3"}}}});
  REQUIRE(eventually([&] { return f.state()["loading"] == false && f.state()["cycle"].get<long>() > 0; }));
  // The memory is handed back at the new run's first picture and 2 s later: wait for it.
  const long swarm_growth = swarm - before;
  MESSAGE("RSS: s3 " << before << " MB, swarm-10k " << swarm << " MB");
  REQUIRE(swarm_growth > 40);  // the swarm's world is big enough to tell
  CHECK(eventually([&] { return rss_mb() - before < swarm_growth / 2; }, 60));
  MESSAGE("RSS back on s3: " << rss_mb() << " MB");
}

TEST_CASE("the state lists the lines of robots that hold, head first") {
  // Robots that stand still in a line (tests/scenarios/line-fixed.toml): marked once it held 1 s.
  studio_fixture f("s3", 10, [](sbs::studio::session_options& o) {
    o.scenario = SBS_SOURCE_DIR + "/tests/scenarios/line-fixed.toml";
    write_all(o.rules_file, read_all(SBS_SOURCE_DIR + "/tests/rules/stand-still.sbs"));
  });
  CHECK(f.state()["lines"].is_array());
  REQUIRE(eventually([&] { return !f.state()["lines"].empty(); }));
  auto s = f.state();
  REQUIRE(s["lines"].size() == 1);
  CHECK(s["time_s"].get<double>() >= 1.1 - 1e-9);
  CHECK(s["lines"][0]["box"] == "b1");
  CHECK(s["lines"][0]["robots"] == json::parse(R"(["r1", "r2", "r3", "r4"])"));
}

TEST_CASE("scenarios: the shipped ones, by name") {
  studio_fixture f;
  auto r = f.client->Get("/api/scenarios");
  REQUIRE(r);
  auto names = json::parse(r->body);
  auto has = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) != names.end(); };
  CHECK(has("s1"));
  CHECK(has("s3"));
  CHECK(has("swarm-400"));
  CHECK(has("eight-robots/s2"));
  CHECK(!has("base"));  // included by the others, no robots of its own
}

TEST_CASE("controls: pause stops the clock, step is one cycle, speed, restart") {
  studio_fixture f;
  REQUIRE(eventually([&] { return f.state()["cycle"].get<long>() > 0; }));
  auto p = f.control({{"command", "pause"}});
  CHECK(p["running"] == false);
  long cycle = p["cycle"];
  double t = p["time_s"];
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  auto still = f.state();
  CHECK(still["cycle"] == cycle);  // paused: nothing moves
  CHECK(still["time_s"] == t);

  auto s1 = f.control({{"command", "step"}});
  CHECK(s1["cycle"] == cycle + 1);
  CHECK(s1["time_s"].get<double>() == doctest::Approx(t + 0.1));
  CHECK(s1["running"] == false);
  auto s2 = f.control({{"command", "step"}});
  CHECK(s2["cycle"] == cycle + 2);

  auto sp = f.control({{"command", "speed"}, {"value", 0}});
  CHECK(sp["speed"] == 0);
  f.control({{"command", "speed"}, {"value", -1}}, 400);
  f.control({{"command", "speed"}, {"value", "fast"}}, 400);

  auto r = f.control({{"command", "restart"}, {"value", {{"seed", 7}, {"scenario", "s1"}}}});
  CHECK(r["scenario"] == "s1");
  CHECK(r["seed"] == 7);
  // Answered before the new world is built: loading, then its first picture.
  CHECK(r["loading"] == true);
  CHECK(r["robots"].empty());
  REQUIRE(eventually([&] { return f.state()["loading"] == false; }));
  CHECK(f.state()["scenario"] == "s1");
  CHECK(f.state()["robots"].size() == 1);
  // Restarted from a pause, the new run runs: the person asked for a run, not a still picture.
  CHECK(f.state()["running"] == true);
  REQUIRE(eventually([&] { return f.state()["cycle"].get<long>() > 3; }));
  f.control({{"command", "pause"}});
  f.control({{"command", "restart"}, {"value", {{"scenario", "../../etc/passwd"}}}}, 400);
  f.control({{"command", "restart"}, {"value", {{"seed", -3}}}}, 400);
  f.control({{"command", "jump"}}, 400);
  f.control({{"value", 1}}, 400);
  f.control({{"command", "resume"}});
  REQUIRE(eventually([&] { return f.state()["cycle"].get<long>() > 3; }));

  auto bad = f.client->Post("/api/control", "{not json", "application/json");
  REQUIRE(bad);
  CHECK(bad->status == 400);
  auto form = f.client->Post("/api/control", "command=pause", "text/plain");
  REQUIRE(form);
  CHECK(form->status == 415);  // what a foreign page's plain form could send
}

TEST_CASE("explain: the robot's present decision, as sbs explain gives it") {
  studio_fixture f;
  REQUIRE(eventually([&] { return !f.state()["robots"][0]["situation"].is_null(); }));
  auto p = f.control({{"command", "pause"}});
  auto r = f.client->Get("/api/explain?robot=r1");
  REQUIRE(r);
  REQUIRE(r->status == 200);
  auto e = json::parse(r->body);
  for (auto key : {"feasible", "winner", "action", "applicable", "ranking", "set", "state"}) CHECK_MESSAGE(e.contains(key), key);
  CHECK(e["robot"] == "r1");
  // The same answer as explain() on the same rules, set and states.
  json r1;
  for (auto& x : p["robots"])
    if (x["name"] == "r1") r1 = x;
  CHECK(e["set"] == r1["set"]);
  CHECK(e["state"] == r1["states"]);
  auto rules = sbs::compile_file(f.rules);
  REQUIRE(rules.rules);
  auto& m = rules.rules->model;
  sbs::state_vector sv = 0;
  for (auto& n : r1["states"]) sv |= sbs::state_vector{1} << m.find_state(n.get<std::string>());
  auto direct = sbs::explanation_json(*rules.rules, sbs::explain(*rules.rules, m.find_set(r1["set"].get<std::string>()), sv));
  CHECK(e["winner"] == direct["winner"]);
  CHECK(e["applicable"] == direct["applicable"]);
  CHECK(e["ranking"] == direct["ranking"]);

  // The body the panel draws: each sensor where it sits, its groups, the levels compared.
  REQUIRE(e.contains("body"));
  REQUIRE(e["body"]["sensors"].size() == 8);
  CHECK(e["body"]["sensors"][0]["facing_deg"] == 85);  // the Khepera's sensor 0, on the left
  CHECK(e["body"]["sensors"][2]["groups"] == json::array({"forward"}));
  CHECK(e["body"]["object_threshold"] == m.params.object_threshold);
  CHECK(e["body"]["presence_threshold"] == 150);  // the file's presence-threshold, raw
  CHECK(e["body"]["light_dark"] == 500);

  auto unknown = f.client->Get("/api/explain?robot=r99");
  REQUIRE(unknown);
  CHECK(unknown->status == 404);
  auto none = f.client->Get("/api/explain");
  REQUIRE(none);
  CHECK(none->status == 400);
}

TEST_CASE("security: foreign Host and Origin 403, unknown paths 404, big bodies 413") {
  studio_fixture f;
  const std::string self = "127.0.0.1:" + std::to_string(f.server->port());
  auto get_with = [&](const std::string& path, httplib::Headers h) {
    auto r = f.client->Get(path.c_str(), h);
    REQUIRE(r);
    return r->status;
  };
  // DNS rebinding: a page of evil.example resolving to 127.0.0.1 sends its own Host.
  CHECK(get_with("/api/state", {{"Host", "evil.example:" + std::to_string(f.server->port())}}) == 403);
  CHECK(get_with("/", {{"Host", "evil.example"}}) == 403);
  CHECK(get_with("/api/state", {{"Host", "localhost:" + std::to_string(f.server->port())}}) == 200);
  CHECK(get_with("/api/state", {{"Host", self}}) == 200);
  CHECK(get_with("/api/state", {{"Host", "127.0.0.1:1"}}) == 403);
  auto post_from = [&](const std::string& origin) {
    auto r = f.client->Post("/api/control", {{"Origin", origin}}, R"({"command":"pause"})", "application/json");
    REQUIRE(r);
    return r->status;
  };
  CHECK(post_from("http://evil.example") == 403);
  CHECK(post_from("null") == 403);
  CHECK(post_from("http://" + self + ".evil.example") == 403);
  CHECK(post_from("http://" + self) == 200);
  CHECK(f.state()["running"] == false);  // only the page's own POST took effect

  for (auto path : {"/etc/passwd", "/api/nothing", "/api/state/../../rules.sbs", "/rules.sbs", "/index.html", "/api"})
    CHECK_MESSAGE(get_with(path, {}) == 404, path);
  auto get_control = f.client->Get("/api/control");
  REQUIRE(get_control);
  CHECK(get_control->status == 404);

  std::string big(64 * 1024 + 1, ' ');
  auto r = f.client->Post("/api/control", big, "application/json");
  REQUIRE(r);
  CHECK(r->status == 413);
  std::string fits = R"({"command":"resume"})" + std::string(1000, ' ');
  auto ok = f.client->Post("/api/control", fits, "application/json");
  REQUIRE(ok);
  CHECK(ok->status == 200);
}

TEST_CASE("the server binds loopback only by default") {
  sbs::studio::server_options o;
  CHECK(o.host == "127.0.0.1");
}

TEST_CASE("eight pages at once each get the stream") {
  studio_fixture f;
  std::vector<std::vector<json>> got(8);
  std::vector<std::thread> pages;
  for (int i = 0; i < 8; ++i) pages.emplace_back([&, i] { got[static_cast<size_t>(i)] = read_events(f.server->port(), 4); });
  for (auto& t : pages) t.join();
  for (auto& g : got) {
    REQUIRE(g.size() == 4);
    for (size_t k = 1; k < g.size(); ++k) CHECK(g[k]["seq"].get<long>() > g[k - 1]["seq"].get<long>());
    CHECK(g.back()["robots"].size() == 4);
  }
  REQUIRE(eventually([&] { return f.server->streams() == 0; }));  // every stream was released
}

TEST_CASE("a page that stops reading never slows the run") {
  // 400 robots: big events, so the stalled page's socket fills within a second or two.
  studio_fixture f("swarm-400", 0);
  int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  REQUIRE(fd >= 0);
  int small = 4096;
  ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(f.server->port()));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  REQUIRE(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
  std::string req = "GET /api/events HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(f.server->port()) + "\r\n\r\n";
  REQUIRE(::send(fd, req.data(), req.size(), 0) == static_cast<ssize_t>(req.size()));
  REQUIRE(eventually([&] { return f.server->streams() == 1; }));
  const long c0 = f.session->total_cycles();
  // While it does not read, another page still gets new pictures...
  auto live = read_events(f.server->port(), 3);
  REQUIRE(live.size() == 3);
  CHECK(live.back()["cycle"].get<long>() > live.front()["cycle"].get<long>());
  // ...and the server gives up on the stalled one (its writes time out) while the run goes on.
  REQUIRE(eventually([&] { return f.server->streams() == 0; }));
  const long c1 = f.session->total_cycles();
  CHECK(c1 > c0);
  REQUIRE(eventually([&] { return f.session->total_cycles() > c1 + 10; }));
  ::close(fd);
  CHECK(f.state()["robots"].size() == 400);
}

TEST_CASE("hot reload: a good save, a broken one (old rules keep running), the fix") {
  studio_fixture f;
  const std::string good = read_all(f.rules);
  REQUIRE(eventually([&] { return f.state()["cycle"].get<long>() > 0; }));
  std::atomic<int> rules_events{0};
  std::thread watcher([&] {
    // A page's stream sees the `rules` events too (the first comes at connect).
    read_events(f.server->port(), 1000000, &rules_events);
  });
  REQUIRE(eventually([&] { return rules_events.load() == 1; }));

  // A good change: B-1's action becomes stop.
  std::string changed = good;
  auto at = changed.find("then go-ahead");
  REQUIRE(at != std::string::npos);
  changed.replace(at, 13, "then stop    ");
  write_all(f.rules, changed + "\n");
  REQUIRE(eventually([&] { return f.state()["rules"]["version"] == 2; }));
  CHECK(eventually([&] { return rules_events.load() == 2; }));  // before the next save: no coalescing
  auto s = f.state();
  CHECK(s["diagnostics"].empty());
  CHECK(s["rules"]["refused"] == false);

  // A broken save: shown, and the version-2 rules keep running.
  write_all(f.rules, changed + "\nsbs SBS-9 {\n  B-99: if no-such-state then go-ahead\n}\n");
  REQUIRE(eventually([&] { return !f.state()["diagnostics"].empty(); }));
  CHECK(eventually([&] { return rules_events.load() == 3; }));
  s = f.state();
  CHECK(s["rules"]["version"] == 2);
  CHECK(s["rules"]["refused"] == true);
  auto& d = s["diagnostics"][0];
  CHECK(d["severity"] == "error");
  CHECK(d["line"].get<int>() > 0);
  CHECK(d["column"].get<int>() > 0);
  CHECK(!d["code"].get<std::string>().empty());
  CHECK(d["message"].get<std::string>().find("no-such-state") != std::string::npos);
  CHECK(s["diagnostics_text"].get<std::string>().find("rules.sbs:") != std::string::npos);
  long cycle = s["cycle"];
  REQUIRE(eventually([&] { return f.state()["cycle"].get<long>() > cycle + 2; }));  // still running

  // The fix: diagnostics cleared, version 3, and the robots decide with the new rules.
  write_all(f.rules, good);
  REQUIRE(eventually([&] { return f.state()["rules"]["version"] == 3; }));
  CHECK(f.state()["diagnostics"].empty());
  CHECK(f.state()["rules"]["refused"] == false);
  f.control({{"command", "restart"}, {"value", {{"seed", 3}}}});
  CHECK(eventually([&] { return rules_events.load() == 4; }));  // connect, good, broken, fixed
  f.server->stop();  // ends the stream
  watcher.join();
}

TEST_CASE("sbs studio: bad input gets a message and an exit code, never a server") {
  auto dir = fs::temp_directory_path() / ("sbs-studio-cli-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto run = [&](const std::string& args, std::string& err) {
    auto err_path = (dir / "err.txt").string();
    std::string cmd = SBS_BINARY_DIR + "/sbs studio " + args + " >/dev/null 2>" + err_path;
    int status = std::system(cmd.c_str());
    err = read_all(err_path);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  std::string err;
  const std::string paper = SBS_SOURCE_DIR + "/rules/yamada-saito.sbs";
  CHECK(run("/nonexistent.sbs", err) == 2);
  CHECK(run(paper + " --scenario no-such-scenario --port 0", err) == 2);
  CHECK(err.find("no-such-scenario") != std::string::npos);
  CHECK(run(paper + " --port 70000", err) == 2);
  CHECK(run(paper + " --speed -1", err) == 2);
  auto broken = (dir / "broken.sbs").string();
  write_all(broken, read_all(paper) + "\nsbs SBS-9 {\n  B-99: if no-such-state then go-ahead\n}\n");
  CHECK(run(broken + " --port 0", err) == 1);
  CHECK(err.find("broken.sbs:") != std::string::npos);
  CHECK(err.find("no-such-state") != std::string::npos);
  std::error_code ec;
  fs::remove_all(dir, ec);
}
