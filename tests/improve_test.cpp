// `sbs improve` (docs/evidence.md): the rule edits as text (lang/rule_edit.hpp), the Khepera's limits
// on a number (from runtime/robot_model.hpp), and the search as a user runs it with tiny
// budgets: deterministic for a seed for any --jobs and any split over shards, within its
// budget, held-out seeds apart from the search's, --keep-conditions and --own-set keeping to
// their edits, and every bad input with its message and exit code.
#include <doctest/doctest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "lang/compile.hpp"
#include "sim/scenario.hpp"
#include "lang/disassembly.hpp"
#include "lang/format.hpp"
#include "lang/rule_edit.hpp"
#include "runtime/robot_model.hpp"
#include "lab/experiment.hpp"
#include "lab/improve.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path& scratch() {
  static const fs::path dir = sbs_test::make_scratch_dir("sbs_improve_test");
  return dir;
}

std::string paper_path() { return std::string(SBS_SOURCE_DIR) + "/rules/yamada-saito.sbs"; }
std::string steady_path() { return std::string(SBS_SOURCE_DIR) + "/rules/steady-push.sbs"; }
std::string paper() { return sbs_test::read_file(paper_path()); }

struct result {
  int code;
  std::string out, err;
};

result run_sbs(const std::string& args) {
  auto out = scratch() / "stdout.txt", err = scratch() / "stderr.txt";
  std::string cmd = std::string(SBS_BINARY_DIR) + "/sbs " + args + " </dev/null >" + out.string() + " 2>" + err.string();
  int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, sbs_test::read_file(out), sbs_test::read_file(err)};
}

// A tiny search: S1, 200 simulated s a trial, 80 runs (seed 2: two rounds, both won by a mutant).
std::string tiny(const std::string& file, const std::string& tag, const std::string& extra = "", int seed = 2,
                 int budget = 80) {
  const auto d = scratch();
  return fmt::format("improve {} --situation S1 --budget {} --candidates 3 --held-out 3 --time 200 --seed {} --scenarios {}/sim/scenarios "
                     "--out {}/{}.sbs --json {}/{}.json {}",
                     file, budget, seed, SBS_SOURCE_DIR, d.string(), tag, d.string(), tag, extra);
}

// Every comment line of `original` appears in `edited`, in the same order.
bool comments_kept(const std::string& original, const std::string& edited) {
  std::istringstream in(original);
  std::size_t at = 0;
  for (std::string line; std::getline(in, line);) {
    auto hash = line.find('#');
    if (hash == std::string::npos) continue;
    auto found = edited.find(line.substr(hash), at);
    if (found == std::string::npos) return false;
    at = found;
  }
  return true;
}

}  // namespace

TEST_CASE("edit sites: the paper's numbers, behaviors and sets, with their spans") {
  const std::string text = paper();
  auto sites = sbs::find_edit_sites(text, "yamada-saito.sbs");
  REQUIRE(sites);
  const auto* n = sites->find_number("push-clockwise.1.right");
  REQUIRE(n);
  CHECK(n->kind == sbs::number_kind::wheel_speed);
  CHECK(n->value == 70);
  CHECK(n->unit == "mm/s");
  CHECK(text.substr(n->begin, n->end - n->begin) == "70 mm/s");
  const auto* d = sites->find_number("push-clockwise.1.for");
  REQUIRE(d);
  CHECK(text.substr(d->begin, d->end - d->begin) == "300 ms");
  const auto* a = sites->find_number("turn-right.1.angle");
  REQUIRE(a);
  CHECK(a->value == -10);
  const auto* p = sites->find_number("recognizer.push-travel");
  REQUIRE(p);
  CHECK(text.substr(p->begin, p->end - p->begin) == "60 mm");
  const auto* b = sites->find_behavior("B-6");
  REQUIRE(b);
  CHECK(b->set == "SBS-2");
  CHECK(text.substr(b->begin, b->end - b->begin) == "direction-change");
  CHECK(sites->id_prefix == "B-");
  CHECK(sites->max_number == 19);
  CHECK(sites->sets.size() == 4);
}

TEST_CASE("apply_edits: each edit marked, every comment kept, formatted like sbs fmt, compiles") {
  const std::string text = paper();
  std::vector<sbs::rule_edit> edits(4);
  edits[0].k = sbs::rule_edit::kind::number;
  edits[0].target = "push-clockwise.1.right";
  edits[0].value = 144;
  edits[1].k = sbs::rule_edit::kind::action;
  edits[1].target = "B-6";
  edits[1].action = "stop";
  edits[2].k = sbs::rule_edit::kind::add_behavior;
  edits[2].target = "SBS-4";  // written `{}` on one line
  edits[2].condition = {"forward-object", "back-light", "not no-rotation"};
  edits[2].action = "push-counterclockwise";
  edits[2].id = "B-20";
  edits[3].k = sbs::rule_edit::kind::add_behavior;
  edits[3].target = "SBS-1";
  edits[3].condition = {"not forward-object", "left-object"};
  edits[3].action = "turn-left";
  edits[3].id = "B-21";
  std::string error;
  auto out = sbs::apply_edits(text, "yamada-saito.sbs", edits, {"a header line"}, error);
  REQUIRE_MESSAGE(out, error);
  CHECK(out->rfind("# a header line\n", 0) == 0);
  CHECK(out->find("# sbs improve: push-clockwise: right wheel speed 70 mm/s -> 144 mm/s\n") != std::string::npos);
  CHECK(out->find("push-clockwise        = drive(20 mm/s, 144 mm/s) for 300 ms") != std::string::npos);
  CHECK(out->find("# sbs improve: B-6's action direction-change -> stop") != std::string::npos);
  CHECK(out->find("B-6: if forward-object and back-light then stop") != std::string::npos);
  CHECK(out->find("  B-20: if forward-object and back-light and not no-rotation then push-counterclockwise\n") !=
        std::string::npos);
  CHECK(out->find("  B-21: if not forward-object and left-object then turn-left\n") != std::string::npos);
  CHECK(comments_kept(text, *out));
  // fmt leaves it as it is (it is fmt's layout already), and it compiles with the edits in it.
  auto again = sbs::format_source(*out, "x.sbs");
  REQUIRE(again);
  CHECK(*again == *out);
  auto c = sbs::compile_source(*out, "x.sbs");
  REQUIRE(c.rules);
  const auto& m = c.rules->model;
  const int b20 = m.find_behavior("B-20");
  REQUIRE(b20 >= 0);
  CHECK(m.sets[static_cast<std::size_t>(m.behaviors[static_cast<std::size_t>(b20)].declared_in)].name == "SBS-4");
  CHECK(m.actions[static_cast<std::size_t>(m.behaviors[static_cast<std::size_t>(m.find_behavior("B-6"))].action)].name == "stop");

  // No edits: FILE itself, formatted (the paper's file is).
  auto same = sbs::apply_edits(text, "yamada-saito.sbs", {}, {}, error);
  REQUIRE(same);
  CHECK(*same == text);

  // The last edit of one number wins.
  std::vector<sbs::rule_edit> twice{edits[0], edits[0]};
  twice[1].value = 40;
  auto last = sbs::apply_edits(text, "yamada-saito.sbs", twice, {}, error);
  REQUIRE(last);
  CHECK(last->find("drive(20 mm/s, 40 mm/s) for 300 ms") != std::string::npos);
  CHECK(last->find("70 mm/s -> 144") == std::string::npos);

  // A chain that sets a number back to the original's changes nothing: no edit, no mark.
  std::vector<sbs::rule_edit> back{edits[0], edits[0]};
  back[1].value = 70;
  auto sites = sbs::find_edit_sites(text, "yamada-saito.sbs");
  REQUIRE(sites);
  CHECK(sbs::net_edits(back, *sites).empty());
  auto undone = sbs::apply_edits(text, "yamada-saito.sbs", back, {}, error);
  REQUIRE(undone);
  CHECK(*undone == text);
  CHECK(sbs::net_edits(twice, *sites) == std::vector<sbs::rule_edit>{twice[1]});

  // An edit of nothing is an error, not a silent no-op.
  sbs::rule_edit bad;
  bad.target = "no-such-action.1.left";
  CHECK_FALSE(sbs::apply_edits(text, "yamada-saito.sbs", {bad}, {}, error));
  CHECK(error.find("no-such-action.1.left") != std::string::npos);
}

TEST_CASE("a number stays within what a Khepera allows (runtime/robot_model.hpp)") {
  const sbs::robot_model k;
  auto site = [](sbs::number_kind kind, double v, std::string unit, std::string param = "") {
    sbs::number_site n;
    n.kind = kind;
    n.value = v;
    n.unit = std::move(unit);
    n.parameter = std::move(param);
    return n;
  };
  using sbs::sim::clamp_to_robot;
  const auto wheel = site(sbs::number_kind::wheel_speed, 60, "mm/s");
  CHECK(clamp_to_robot(wheel, 5000, k) == k.max_wheel_speed_mm_s);
  CHECK(clamp_to_robot(wheel, -5000, k) == -k.max_wheel_speed_mm_s);
  CHECK(clamp_to_robot(wheel, 83, k) == 80);  // whole speed steps of 8 mm/s
  CHECK(clamp_to_robot(site(sbs::number_kind::turn_speed, 80, "mm/s"), 1, k) == k.speed_step_mm_s);
  CHECK(clamp_to_robot(site(sbs::number_kind::duration, 300, "ms"), 240, k) == 200);  // whole cycles
  CHECK(clamp_to_robot(site(sbs::number_kind::duration, 300, "ms"), 10, k) == 100);   // at least one
  CHECK(clamp_to_robot(site(sbs::number_kind::duration, 1, "s"), 1.26, k) == doctest::Approx(1.3));
  CHECK(clamp_to_robot(site(sbs::number_kind::angle, -10, "deg"), -400, k) == -180);
  CHECK(clamp_to_robot(site(sbs::number_kind::angle, 90, "deg"), 0.2, k) == 1);
  CHECK(clamp_to_robot(site(sbs::number_kind::parameter, 150, "", "presence-threshold"), 5000, k) == k.ir_reading_max);
  CHECK(clamp_to_robot(site(sbs::number_kind::parameter, 60, "mm", "push-travel"), 61, k) ==
        doctest::Approx(763 * k.mm_per_pulse));
  CHECK(clamp_to_robot(site(sbs::number_kind::parameter, 10, "s", "pause-every"), 14.04, k) == doctest::Approx(14.0));
}

TEST_CASE("the search: the same NEW.sbs and report for --jobs 1, --jobs 2 and two dispatched shards") {
  auto one = run_sbs(tiny(paper_path(), "j1", "--jobs 1"));
  REQUIRE_MESSAGE(one.code == 0, one.err);
  auto two = run_sbs(tiny(paper_path(), "j2", "--jobs 2"));
  REQUIRE_MESSAGE(two.code == 0, two.err);
  const auto d = scratch().string();
  const std::string worker = std::string(SBS_BINARY_DIR) + "/sbs improve --run-batch {batch} --jobs 1 --shard";
  auto shards = run_sbs(tiny(paper_path(), "sh",
                         fmt::format("--dispatch '{0} 0/{{shards}} & {0} 1/{{shards}} & wait' --shards 2 --work-dir {1}/work",
                                     worker, d)));
  REQUIRE_MESSAGE(shards.code == 0, shards.err);
  const std::string j1 = sbs_test::read_file(d + "/j1.json"), s1 = sbs_test::read_file(d + "/j1.sbs");
  CHECK(!j1.empty());
  CHECK(sbs_test::read_file(d + "/j2.json") == j1);
  CHECK(sbs_test::read_file(d + "/j2.sbs") == s1);
  CHECK(sbs_test::read_file(d + "/sh.json") == j1);
  CHECK(sbs_test::read_file(d + "/sh.sbs") == s1);
  auto without_path = [](std::string s) { return s.substr(0, s.find("new file: ")); };
  CHECK(without_path(one.out) == without_path(two.out));
  CHECK(fs::exists(d + "/work/batch-00001.json"));
  CHECK(fs::exists(d + "/work/batch-00001.1.json"));

  // Within its budget; the held-out test on seeds the search never ran.
  auto j = nlohmann::json::parse(j1);
  CHECK(j["runs"].get<long>() <= 80);
  CHECK(!j["edits"].empty());  // not a vacuous comparison: the search changed something
  CHECK(j["rounds"].size() == 2);
  CHECK(one.out.find("search: 2 rounds, ") != std::string::npos);
  CHECK(j["runs"].get<long>() > 0);
  CHECK(j["held_out_seeds_used_by_search"] == 0);
  CHECK(j["physics"]["step_s"] == sbs::sim::physics_params{}.step_s);  // the physics in effect, recorded
  CHECK(j["held_out"]["situations"][0]["trials"] == 3);
  CHECK(j["held_out_runs"].get<long>() == (j["edits"].empty() ? 3 : 6));
  const std::uint64_t search = std::stoull(j["search_seed"].get<std::string>());
  const std::uint64_t held = std::stoull(j["held_out_seed"].get<std::string>());
  CHECK(search != held);
  std::set<std::uint64_t> searched;
  for (int i = 0; i < 80; ++i) searched.insert(sbs::sim::derive_seed(search, "S1", i));
  for (int i = 0; i < 3; ++i) CHECK(searched.count(sbs::sim::derive_seed(held, "S1", i)) == 0);
  long sum = 0;
  for (const auto& r : j["rounds"]) sum += r["runs"].get<long>();
  CHECK(sum <= j["runs"].get<long>());
  // NEW.sbs: FILE's comments kept, and it compiles; kept edits are marked.
  CHECK(comments_kept(paper(), s1));
  CHECK(sbs::compile_source(s1, "new.sbs").rules);
  if (j["kept"].get<bool>()) CHECK(s1.find("# sbs improve: ") != std::string::npos);
  else CHECK(s1 == paper());
  const std::string best = j["best_text"].get<std::string>();
  CHECK(comments_kept(paper(), best));
  if (!j["edits"].empty()) CHECK(best.find("# sbs improve: ") != std::string::npos);
  // Another seed is another search.
  auto other = run_sbs(tiny(paper_path(), "seed4", "--jobs 2", 5));
  REQUIRE(other.code == 0);
  CHECK(sbs_test::read_file(d + "/seed4.json") != j1);
}

TEST_CASE("a scenario file edited during a search changes none of its batches nor its held-out test") {
  const auto dir = scratch() / "edited-scenarios";
  fs::remove_all(dir);
  fs::copy(std::string(SBS_SOURCE_DIR) + "/sim/scenarios", dir, fs::copy_options::recursive);
  sbs::sim::improve_config c;
  c.rules_file = paper_path();
  c.text = paper();
  c.situations = {"S1"};
  c.budget = 80;
  c.candidates = 3;
  c.held_out_trials = 3;
  c.time_limit_s = 200;
  c.seed = 2;
  c.scenario_dir = dir.string();
  auto local = [](const sbs::sim::improve_batch& b) { return sbs::sim::run_batch_local(b, 1); };
  const auto reference = sbs::sim::run_improve(c, local, 1);
  int batches = 0;
  // After the first batch, s1.toml no longer parses: a search that read it again would throw.
  auto editing = [&](const sbs::sim::improve_batch& b) {
    auto out = sbs::sim::run_batch_local(b, 1);
    if (batches++ == 0) std::ofstream(dir / "s1.toml") << "this is not [toml\n";
    return out;
  };
  const auto edited = sbs::sim::run_improve(c, editing, 1);
  CHECK(batches > 1);
  CHECK(sbs::sim::improve_json(edited) == sbs::sim::improve_json(reference));
}

TEST_CASE("the report: one round is a round, and a round no mutant won says so") {
  sbs::sim::improve_result r;
  r.rounds.resize(1);
  r.rounds[0].index = 1;
  r.rounds[0].improved = false;
  const std::string text = sbs::sim::format_improve(r);
  CHECK(text.find("search: 1 round, ") != std::string::npos);
  CHECK(text.find("no winner") != std::string::npos);
  CHECK(text.find(" kept\n") == std::string::npos);  // "kept" is the result's word for the edits
}

TEST_CASE("--keep-conditions changes numbers only; --own-set only the searched situation's set") {
  auto keep = run_sbs(tiny(paper_path(), "keep", "--keep-conditions", 3, 60));
  REQUIRE_MESSAGE(keep.code == 0, keep.err);
  auto j = nlohmann::json::parse(sbs_test::read_file(scratch() / "keep.json"));
  CHECK(j["keep_conditions"] == true);
  for (const auto& e : j["edits"]) CHECK(e["kind"] == "number");
  for (const auto& r : j["rounds"])
    for (const auto& t : r["tried"]) CHECK(t == "number");
  // The IF parts and actions of the best file found are FILE's.
  auto a = sbs::compile_source(paper(), "a.sbs");
  auto b = sbs::compile_source(j["best_text"].get<std::string>(), "b.sbs");
  REQUIRE(a.rules);
  REQUIRE(b.rules);
  REQUIRE(a.rules->model.behaviors.size() == b.rules->model.behaviors.size());
  for (std::size_t i = 0; i < a.rules->model.behaviors.size(); ++i) {
    const auto& x = a.rules->model.behaviors[i];
    const auto& y = b.rules->model.behaviors[i];
    CHECK(x.id == y.id);
    CHECK(sbs::expr_text(x.condition, sbs::state_names(a.rules->model)) == sbs::expr_text(y.condition, sbs::state_names(b.rules->model)));
    CHECK(x.action == y.action);
  }

  auto own = run_sbs(fmt::format("improve {} --situation S2 --own-set --budget 40 --block 2 --held-out 2 --time 200 --seed 2 "
                             "--scenarios {}/sim/scenarios --json {}/own.json",
                             steady_path(), SBS_SOURCE_DIR, scratch().string()));
  REQUIRE_MESSAGE(own.code == 0, own.err);
  auto o = nlohmann::json::parse(sbs_test::read_file(scratch() / "own.json"));
  CHECK(o["own_set"] == true);
  CHECK(!o["rounds"].empty());
  long tried = 0;
  for (const auto& r : o["rounds"])
    for (const auto& t : r["tried"]) {
      CHECK(t == "add-behavior");  // steady-push's SBS-2 has no members of its own to change
      ++tried;
    }
  CHECK(tried > 0);
  for (const auto& e : o["edits"]) {
    CHECK(e["kind"] == "add-behavior");  // steady-push's SBS-2 has no members of its own
    CHECK(e["target"] == "SBS-2");
  }
}

TEST_CASE("bad input: messages and exit codes") {
  const std::string d = scratch().string();
  std::ofstream(scratch() / "broken.sbs") << "states { x = object(nowhere) }\n";
  std::ofstream(scratch() / "not-a-batch.json") << "{\"format\": \"something else\"}\n";
  struct row {
    std::string args;
    int code;
    std::string err;
  };
  const std::vector<row> rows{
      {"improve", 2, "FILE is required"},
      {"improve " + d + "/missing.sbs", 2, "cannot read"},
      {"improve " + d + "/broken.sbs", 1, "error"},
      {"improve " + paper_path() + " --budget 0", 2, "--budget"},
      {"improve " + paper_path() + " --budget many", 2, "--budget"},
      {"improve " + paper_path() + " --situation S1 --budget 5", 2, "--budget 5: too small"},
      {"improve " + paper_path() + " --situation S9", 2, "--situation"},
      {"improve " + paper_path() + " --jobs -1", 2, "--jobs"},
      {"improve " + paper_path() + " --held-out 0", 2, "--held-out"},
      {"improve " + paper_path() + " --out " + paper_path(), 2, "is the rule file FILE; refusing to overwrite an input"},
      {"improve " + paper_path() + " --keep-conditions --own-set", 2, "leave nothing to edit"},
      {"improve " + paper_path() + " --shard 0/2", 2, "--shard K/N goes with --run-batch"},
      {"improve " + paper_path() + " --shard 2/2 --run-batch " + d + "/not-a-batch.json", 2, "K must be less than N"},
      {"improve " + paper_path() + " --dispatch true", 2, "--dispatch needs --work-dir"},
      {"improve " + paper_path() + " --dispatch true --shards 2 --work-dir '" + d + "/a b'", 2, "--work-dir"},
      {"improve " + paper_path() + " --shards 2", 2, "go with --dispatch"},
      {"improve " + paper_path() + " --out " + d + "/no/such/dir/new.sbs", 2, "cannot write"},
      {"improve --run-batch " + d + "/not-a-batch.json", 1, "not a batch of sbs improve"},
      {"improve --run-batch " + d + "/missing.json", 2, "--run-batch"},
      // A dispatch command that runs no shard: the missing outcome file is named.
      {"improve " + paper_path() + " --situation S1 --budget 20 --time 30 --dispatch true --shards 2 --work-dir " + d +
           "/w2",
       1, "shard 0/2 wrote no outcomes"},
      {"improve " + paper_path() + " --situation S1 --budget 20 --time 30 --dispatch 'exit 3' --shards 1 --work-dir " + d +
           "/w3",
       1, "--dispatch: the command exited with status 3: exit 3"},  // the status, not wait()'s 768
      {"improve " + paper_path() + " --situation S1 --budget 20 --time 30 --dispatch 'kill -9 $$' --shards 1 --work-dir " + d +
           "/w4",
       1, "--dispatch: the command was killed by signal 9"},
  };
  for (const auto& r : rows) {
    auto got = run_sbs(r.args);
    CAPTURE(r.args);
    CAPTURE(got.err);
    CHECK(got.code == r.code);
    CHECK(got.err.find(r.err) != std::string::npos);
    CHECK(got.out.empty());
  }
}
