// Hot reload with a real file: rule_watcher notices a rewrite, the controller swaps the tables
// at a cycle boundary keeping the recognizer's state, and a bad rewrite keeps the old tables;
// a FIFO in the file's place is refused unopened.
#include <doctest/doctest.h>

#include <fcntl.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <sstream>
#include <thread>
#include <unistd.h>

#include "lang/csv.hpp"
#include "runtime/controller.hpp"
#include "runtime/rule_watcher.hpp"
#include "runtime/trace.hpp"
#include "runtime_fixture.hpp"

using namespace sbs;

namespace {
std::string paper_text() {
  std::ifstream in(std::string(SBS_SOURCE_DIR) + "/rules/yamada-saito.sbs");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
void write(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}
std::string with_go_ahead(std::string text, int speed) {
  const std::string shipped = "go-ahead = drive(300 mm/s, 300 mm/s)";
  auto at = text.find(shipped);
  REQUIRE(at != std::string::npos);
  text.replace(at, shipped.size(), "go-ahead = drive(" + std::to_string(speed) + " mm/s, " + std::to_string(speed) + " mm/s)");
  return text;
}
}  // namespace

TEST_CASE("rewriting the file mid-run swaps the tables at a cycle boundary; errors keep the old") {
  auto dir = std::filesystem::temp_directory_path() / ("sbs-reload-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::string path = (dir / "rules.sbs").string();
  write(path, paper_text());
  rule_watcher watcher(path);
  CHECK_FALSE(watcher.poll());  // nothing changed yet
  auto first = compile_file(path);
  REQUIRE(first.rules);
  auto rules = std::make_shared<const compiled_rules>(std::move(*first.rules));
  controller c(rules, robot_model{});

  // A robot that pushes a box toward the lamp for 2 s, then drives in the open.
  test::scripted_robot r;
  r.scene = [](int cycle, sensor_frame& f) {
    f.light[2] = f.light[3] = 100;  // the lamp ahead
    if (cycle < 20) f.proximity[2] = f.proximity[3] = 900;
  };
  std::vector<cycle_record> recs;
  std::vector<const compiled_rules*> used;
  int reloads = 0, rejected = 0;
  for (int cycle = 0; cycle < 60; ++cycle) {
    if (cycle == 30) write(path, with_go_ahead(paper_text(), 100));
    if (cycle == 45) write(path, with_go_ahead(paper_text(), 100) + "\nsbs SBS-9 extends NOWHERE {}\n");
    // the cycle boundary: poll, swap when it compiled
    if (auto out = watcher.poll()) {
      if (out->rules) {
        c.set_rules(std::make_shared<const compiled_rules>(std::move(*out->rules)));
        ++reloads;
      } else {
        CHECK(has_errors(out->diagnostics));
        ++rejected;
      }
    }
    recs.push_back(run_cycle(r, c));
    used.push_back(&c.rules());
    r.advance();
  }
  CHECK(reloads == 1);
  CHECK(rejected == 1);
  // Old tables up to cycle 29, new ones from cycle 30 on; the bad rewrite changed nothing.
  for (int k = 0; k < 60; ++k) CHECK(used[static_cast<size_t>(k)] == (k < 30 ? rules.get() : used[30]));
  CHECK(used[30] != rules.get());
  // T was recognized while pushing and survived the swap: S1 on both sides.
  auto s1 = rules->model.find_situation("S1");
  CHECK(recs[29].T);
  CHECK(recs[29].situation == s1);
  CHECK(recs[30].T);
  CHECK(recs[30].situation == c.rules().model.find_situation("S1"));
  // go-ahead at 300 mm/s before, 100 after (also after the rejected rewrite).
  CHECK(recs[29].command.left_mm_s == 300);
  CHECK(recs[30].command.left_mm_s == 100);
  CHECK(recs[59].command.left_mm_s == 100);
  std::filesystem::remove_all(dir);
}

namespace {
std::string without_line(std::string text, const std::string& line) {
  auto at = text.find(line);
  REQUIRE(at != std::string::npos);
  text.erase(at, line.size() + 1);
  return text;
}
}  // namespace

TEST_CASE("a reload that drops a state and the running behavior, through the trace writer") {
  auto dir = std::filesystem::temp_directory_path() / ("sbs-reload-drop-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::string path = (dir / "rules.sbs").string();
  write(path, paper_text());
  rule_watcher watcher(path);
  auto first = compile_file(path);
  REQUIRE(first.rules);
  auto rules = std::make_shared<const compiled_rules>(std::move(*first.rules));
  controller c(rules, robot_model{});
  std::ostringstream csv;
  trace_writer trace(csv, *rules);

  // Pushing a box toward the lamp: B-4 (forward-object and forward-light -> push-straight).
  test::scripted_robot r;
  r.scene = [](int, sensor_frame& f) {
    f.light[2] = f.light[3] = 100;
    f.proximity[2] = f.proximity[3] = 900;
  };
  const int reload_at = 20;
  for (int cycle = 0; cycle < 40; ++cycle) {
    if (cycle == reload_at)
      write(path, without_line(without_line(paper_text(), "  B-4: if forward-object and forward-light then push-straight"),
                               "  no-light       = no-light"));
    if (auto out = watcher.poll()) {
      REQUIRE(out->rules);
      c.set_rules(std::make_shared<const compiled_rules>(std::move(*out->rules)));
    }
    auto rec = run_cycle(r, c);
    trace.write("r1", rec, c.rules(), std::nullopt);
    r.advance();
  }
  CHECK(c.rules().model.find_state("no-light") < 0);
  CHECK(c.rules().model.find_behavior("B-4") < 0);

  const std::string text = csv.str();
  csv_reader in(text);
  std::vector<std::string> header, row;
  REQUIRE(in.next(header));
  auto col = [&](const std::string& name) {
    auto it = std::find(header.begin(), header.end(), name);
    REQUIRE(it != header.end());
    return static_cast<std::size_t>(it - header.begin());
  };
  // The header is the first rules' (it still has the dropped state), ending in the commands.
  const auto no_light = col("no-light"), behavior = col("behavior"), action = col("action");
  CHECK(header.back() == "command_right_mm_s");
  std::vector<std::vector<std::string>> rows;
  while (in.next(row)) rows.push_back(row);
  REQUIRE(rows.size() == 40);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    CAPTURE(k);
    REQUIRE(rows[k].size() == header.size());
    if (k < reload_at) {
      CHECK(rows[k][no_light] == "0");  // the lamp is seen
      CHECK(rows[k][behavior] == "B-4");
      CHECK(rows[k][action] == "push-straight");
    } else {
      CHECK(rows[k][no_light].empty());  // the new rules lack it: written empty
      CHECK(rows[k][behavior] != "B-4");  // the dropped behavior is never named again
    }
  }
  // After the reload another rule (or the default) decides the same scene.
  CHECK(rows.back()[behavior] != "B-4");
  std::filesystem::remove_all(dir);
}

TEST_CASE("a FIFO put in the rule file's place is refused unopened, never waited on") {
  auto dir = std::filesystem::temp_directory_path() / ("sbs-reload-fifo-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::string path = (dir / "rules.sbs").string();
  write(path, paper_text());
  rule_watcher watcher(path);
  std::filesystem::remove(path);
  REQUIRE(::mkfifo(path.c_str(), 0600) == 0);
  auto polled = std::async(std::launch::async, [&] { return watcher.poll(); });
  bool answered = polled.wait_for(std::chrono::seconds(30)) == std::future_status::ready;
  if (!answered) {  // it is waiting in open(): a writer lets it go, the verdict stands
    int fd = ::open(path.c_str(), O_WRONLY | O_NONBLOCK);
    if (fd >= 0) ::close(fd);
  }
  auto out = polled.get();
  CHECK(answered);
  REQUIRE(out);
  CHECK_FALSE(out->rules);
  REQUIRE(out->diagnostics.size() == 1);
  CHECK(out->diagnostics[0].code == "file");
  CHECK(out->diagnostics[0].message.find("not a regular file") != std::string::npos);
  std::filesystem::remove_all(dir);
}
