// The studio's rule file as editors and users really treat it: a truncating save written in
// two steps is never run half-written (the quiet-interval rule, alone on given times, then on a
// real file), a FIFO put in the file's place is refused unread, and SIGTERM or SIGINT always
// ends `sbs studio`. Every wait polls for a condition with a generous bound; the one verdict
// that depends on how the writes were spaced is taken only when their spacing is known.
#include <doctest/doctest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>

#include "lang/compile.hpp"
#include "studio/save_watcher.hpp"
#include "studio_fixture.hpp"

extern char** environ;

using namespace sbs::test;
using sbs::studio::file_signature;
using sbs::studio::save_debounce;

namespace {

using clock_type = std::chrono::steady_clock;

file_signature signature(std::int64_t size, std::int64_t mtime) {
  file_signature s;
  s.exists = s.regular = true;
  s.size = size, s.mtime_ns = s.ctime_ns = mtime, s.inode = 7;
  return s;
}

// The paper's file with an action `go` beside go-ahead: cut after "default go", it still
// compiles, and names another action.
std::string rules_with_go() {
  auto text = read_all(SBS_SOURCE_DIR + "/rules/yamada-saito.sbs");
  auto at = text.find("actions {\n");
  REQUIRE(at != std::string::npos);
  text.insert(at + 10, "  go = stop()\n");
  return text;
}

std::string default_action(const sbs::studio::session& s) {
  auto rules = s.rules();
  auto& m = rules->model;
  return m.default_action < 0 ? "" : m.actions[static_cast<size_t>(m.default_action)].name;
}

}  // namespace

TEST_CASE("the quiet interval: a version is taken only once it has stood still that long") {
  const auto t0 = clock_type::now();
  auto at = [&](double s) { return t0 + std::chrono::duration_cast<clock_type::duration>(std::chrono::duration<double>(s)); };
  save_debounce d(signature(100, 1), std::chrono::seconds(1));
  CHECK_FALSE(d.ready(signature(100, 1), at(0)));  // the version in use
  // A truncating save: empty, then the first part, then the rest 0.5 s later.
  CHECK_FALSE(d.ready(signature(0, 2), at(0.0)));
  CHECK_FALSE(d.ready(signature(60, 3), at(0.01)));
  CHECK_FALSE(d.ready(signature(60, 3), at(0.2)));
  CHECK_FALSE(d.ready(signature(60, 3), at(0.4)));
  CHECK_FALSE(d.ready(signature(66, 4), at(0.51)));  // the rest: its quiet interval starts now
  CHECK_FALSE(d.ready(signature(66, 4), at(1.2)));
  CHECK(d.ready(signature(66, 4), at(1.51)));
  d.take(signature(66, 4));
  CHECK_FALSE(d.ready(signature(66, 4), at(5)));  // taken: never offered again
  // Changed while it was read: the interval starts again.
  CHECK_FALSE(d.ready(signature(70, 5), at(6)));
  CHECK(d.ready(signature(70, 5), at(7)));
  d.restart();
  CHECK_FALSE(d.ready(signature(70, 5), at(7.5)));
  CHECK(d.ready(signature(70, 5), at(8.5)));
}

TEST_CASE("a truncating save, the rest written 0.5 s later: the truncated version never runs") {
  const std::string whole = rules_with_go();
  const std::string cut = whole.substr(0, whole.rfind("default go-ahead") + 10);  // "...default go"
  REQUIRE(sbs::compile_source(cut, "cut.sbs").rules);  // it would run, with another default
  studio_fixture f("s3", 1, [](sbs::studio::session_options& o) { o.reload_quiet_s = 1.0; });
  write_all(f.rules, whole);  // version 2: the file with `go`
  REQUIRE(eventually([&] { return f.state()["rules"]["version"] == 2; }));
  REQUIRE(default_action(*f.session) == "go-ahead");

  const auto start = clock_type::now();
  {
    int fd = ::open(f.rules.c_str(), O_WRONLY | O_TRUNC);
    REQUIRE(fd >= 0);
    REQUIRE(::write(fd, cut.data(), cut.size()) == static_cast<ssize_t>(cut.size()));
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    std::string rest = whole.substr(cut.size());
    REQUIRE(::write(fd, rest.data(), rest.size()) == static_cast<ssize_t>(rest.size()));
    ::close(fd);
  }
  const double spacing = std::chrono::duration<double>(clock_type::now() - start).count();
  // The whole file again is version 3; had the cut one been taken, this would be version 4.
  REQUIRE(eventually([&] { return f.state()["rules"]["version"] >= 3 && default_action(*f.session) == "go-ahead"; }));
  if (spacing < 1.0) {
    CHECK(f.state()["rules"]["version"] == 3);
  } else {
    MESSAGE("the two writes took " << spacing << " s, longer than the quiet interval: no verdict");
  }
}

TEST_CASE("a FIFO in place of the rule file is refused unread; the run and the server go on") {
  studio_fixture f;
  REQUIRE(eventually([&] { return f.state()["cycle"].get<long>() > 0; }));
  fs::remove(f.rules);
  REQUIRE(::mkfifo(f.rules.c_str(), 0600) == 0);
  REQUIRE(eventually([&] { return f.state()["rules"]["refused"] == true; }));
  auto s = f.state();
  CHECK(s["diagnostics"][0]["message"].get<std::string>().find("not a regular file") != std::string::npos);
  CHECK(s["rules"]["version"] == 1);
  long cycle = s["cycle"];
  REQUIRE(eventually([&] { return f.state()["cycle"].get<long>() > cycle + 2; }));  // still running
  auto r = f.control({{"command", "restart"}, {"value", {{"seed", 4}}}});            // answered
  CHECK(r["seed"] == 4);
  fs::remove(f.rules);
  write_all(f.rules, read_all(SBS_SOURCE_DIR + "/rules/yamada-saito.sbs"));
  REQUIRE(eventually([&] { return f.state()["rules"]["version"] == 2; }));
  CHECK(f.state()["rules"]["refused"] == false);
}

TEST_CASE("the rule file deleted: the state says it is gone, the old rules run on; back, it is loaded") {
  studio_fixture f("s3", 1, [](sbs::studio::session_options& o) { o.reload_quiet_s = 0.2; });
  REQUIRE(eventually([&] { return f.state()["cycle"].get<long>() > 0; }));
  CHECK(f.state()["rules"]["gone"] == false);
  fs::remove(f.rules);
  REQUIRE(eventually([&] { return f.state()["rules"]["gone"] == true; }));
  auto s = f.state();
  CHECK(s["rules"]["version"] == 1);
  CHECK(s["rules"]["refused"] == true);
  REQUIRE(s["diagnostics"].size() == 1);
  CHECK(s["diagnostics"][0]["code"] == "file");
  CHECK(s["diagnostics"][0]["message"].get<std::string>().find("the file is gone") != std::string::npos);
  CHECK(s["diagnostics_text"].get<std::string>().find(f.rules + ": error: cannot read `" + f.rules + "`: the file is gone") == 0);
  CHECK(default_action(*f.session) == "go-ahead");  // the rules in use are kept
  long cycle = s["cycle"];
  REQUIRE(eventually([&] { return f.state()["cycle"].get<long>() > cycle + 2; }));  // still running
  write_all(f.rules, rules_with_go());  // back, with another text
  REQUIRE(eventually([&] { return f.state()["rules"]["version"] == 2; }));
  s = f.state();
  CHECK(s["rules"]["gone"] == false);
  CHECK(s["rules"]["refused"] == false);
  CHECK(s["diagnostics"].empty());
  CHECK(f.session->rules()->model.find_action("go") >= 0);
}

TEST_CASE("sbs studio ends on SIGTERM and on SIGINT, even with a FIFO in place of its file") {
  for (int sig : {SIGTERM, SIGINT}) {
    CAPTURE(sig);
    auto dir = fs::temp_directory_path() / ("sbs-studio-signal-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const std::string rules = (dir / "rules.sbs").string(), err = (dir / "err.txt").string();
    write_all(rules, read_all(SBS_SOURCE_DIR + "/rules/yamada-saito.sbs"));
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    std::string a0 = SBS_BINARY_DIR + "/sbs", a1 = "studio", a3 = "--port", a4 = "0";
    char* argv[] = {a0.data(), a1.data(), const_cast<char*>(rules.c_str()), a3.data(), a4.data(), nullptr};
    pid_t pid = -1;
    REQUIRE(posix_spawn(&pid, argv[0], &fa, nullptr, argv, environ) == 0);
    posix_spawn_file_actions_destroy(&fa);
    REQUIRE(eventually([&] { return read_all(err).find("Ctrl-C stops") != std::string::npos; }));
    fs::remove(rules);
    REQUIRE(::mkfifo(rules.c_str(), 0600) == 0);
    CHECK(eventually([&] { return read_all(err).find("not a regular file") != std::string::npos; }));
    ::kill(pid, sig);
    int status = 0;
    bool ended = eventually([&] { return ::waitpid(pid, &status, WNOHANG) == pid; }, 60);
    if (!ended) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
    }
    CHECK(ended);
    CHECK((WIFEXITED(status) && WEXITSTATUS(status) == 0));
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
}
