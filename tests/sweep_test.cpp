// `sbs sweep`: --vary lists and ranges, the grid and its shards, the JSON's round trip and
// merge, the figure's panels and lines (synthetic results, fast); then the command as a user
// runs it on short trials: bad input, one point equals `sbs experiment --physics`, two files
// equal `sbs compare`, shards merged equal the unsharded sweep byte for byte.
#include <doctest/doctest.h>

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "lab/sweep.hpp"
#include "lab/sweep_report.hpp"
#include "sim/physics_keys.hpp"
#include "view/sweep_svg.hpp"

using namespace sbs::sim;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

std::string refusal(const std::string& text) {
  try {
    parse_vary(text);
  } catch (const sweep_usage_error& e) {
    return e.what();
  }
  return "(accepted)";
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = 0; (at = text.find(what, at)) != std::string::npos; at += what.size()) ++n;
  return n;
}

/// A sweep's results made up, not run: `files` files, the axes given, S1..S3, 4 trials; file f
/// succeeds in trial i at point p when (i + p + f) % 3 != 0, at 10 s + i.
sweep_data synthetic(std::size_t files, std::vector<sweep_axis> axes) {
  sweep_data d;
  auto& c = d.config;
  for (std::size_t f = 0; f < files; ++f) {
    c.rules_files.push_back(fmt::format("rules/f{}.sbs", f));
    c.rules_hashes.push_back(fmt::format("{:016x}", f + 1));
  }
  c.axes = std::move(axes);
  c.situations = {"S1", "S2", "S3"};
  c.trials = 4;
  c.seed = 9;
  c.time_limit_s = 60;
  d.line = "{\"min_queued\": 3}";
  for (std::size_t p = 0; p < point_count(c); ++p) d.point_physics.push_back(fmt::format("{{\"step_s\": {}}}", p));
  for (const auto& t : sweep_tasks(c)) {
    sweep_trial r{t.point, t.file, {}};
    r.trial.situation = t.situation;
    r.trial.index = t.index;
    r.trial.seed = derive_seed(c.seed, t.situation, t.index);
    r.trial.success = (t.index + t.point + t.file) % 3 != 0;
    r.trial.end_s = r.trial.success ? 10 + t.index : 60;
    r.trial.success_s = r.trial.success ? r.trial.end_s : -1;
    r.trial.robot_s = r.trial.end_s;
    r.trial.world = derive_seed(c.seed, t.situation, t.index) ^ t.point;  // the same for every file
    d.trials.push_back(r);
  }
  return d;
}

/// The parts of `d` as `sbs sweep --shard K/N` writes them, read back.
std::vector<sweep_data> shard_parts(const sweep_data& d, int n) {
  std::vector<sweep_data> parts;
  for (int k = 0; k < n; ++k) {
    sweep_data p = d;
    p.config.shard_index = k;
    p.config.shard_count = n;
    p.shards = {k};
    p.trials.clear();
    const auto tasks = sweep_shard_tasks(p.config);
    for (const auto& t : d.trials)
      for (const auto& s : tasks)
        if (s.point == t.point && s.file == t.file && s.situation == t.trial.situation && s.index == t.trial.index)
          p.trials.push_back(t);
    parts.push_back(parse_sweep_json(sweep_json(p), fmt::format("part-{}.json", k)));
  }
  return parts;
}

}  // namespace

TEST_CASE("--vary: a list, a range with both ends, and what each refuses") {
  auto a = parse_vary("heavy_box_mass_g=80,100,120");
  CHECK(a.key == "heavy_box_mass_g");
  CHECK(a.values == std::vector<double>{80, 100, 120});
  CHECK(a.texts == std::vector<std::string>{"80", "100", "120"});
  auto r = parse_vary("tyre_friction=0.1:0.3:3");
  CHECK(r.texts == std::vector<std::string>{"0.1", "0.2", "0.3"});  // not 0.20000000000000001
  CHECK(r.values == std::vector<double>{0.1, 0.2, 0.3});
  auto down = parse_vary("step_s=0.02:0.01:5");
  REQUIRE(down.values.size() == 5);
  CHECK(down.values.front() == 0.02);
  CHECK(down.values.back() == 0.01);
  CHECK(down.texts[2] == "0.015");
  CHECK(parse_vary("velocity_iterations=1:9:5").texts == std::vector<std::string>{"1", "3", "5", "7", "9"});
  CHECK(parse_vary("wall_friction=-1e-3,2.5e2").texts == std::vector<std::string>{"-0.001", "250"});

  CHECK(refusal("step=0.01") == "--vary step=0.01: unknown [physics] key 'step'; did you mean `step_s`?");
  CHECK(refusal("heavy_box_mas=90") == "--vary heavy_box_mas=90: unknown [physics] key 'heavy_box_mas'; did you mean `heavy_box_mass_g`?");
  CHECK(refusal("zzzzzzzzzzzz=1").find("unknown [physics] key 'zzzzzzzzzzzz' (the keys: box_friction, ") != std::string::npos);
  CHECK(refusal("proximity_reading=1,2").find("'proximity_reading' is a curve") != std::string::npos);
  CHECK(refusal("step_s").find("expected KEY=VALUES") != std::string::npos);
  CHECK(refusal("step_s=").find("expected KEY=VALUES") != std::string::npos);
  CHECK(refusal("step_s=0.01,,0.02") == "--vary step_s=0.01,,0.02: '' is not a number (a list is 100,150,200; a range lo:hi:n)");
  CHECK(refusal("step_s=0.01,x") .find("'x' is not a number") != std::string::npos);
  CHECK(refusal("step_s=0.01,nan").find("'nan' is not a number") != std::string::npos);
  CHECK(refusal("step_s=1:2").find("a range is lo:hi:n, got '1:2'") != std::string::npos);
  CHECK(refusal("step_s=1:2:1").find("from 2 to 1000000, got '1'") != std::string::npos);
  CHECK(refusal("step_s=1:2:x").find("got 'x'") != std::string::npos);
  CHECK(refusal("step_s=a:2:3").find("range start 'a' is not a number") != std::string::npos);
  CHECK(refusal("step_s=1:1:3").find("the range's ends are equal") != std::string::npos);
  CHECK(refusal("step_s=0.01,0.02,0.01").find("the value 0.01 comes twice") != std::string::npos);
}

TEST_CASE("every [physics] key that takes a number can be varied; each key's unit is its name's") {
  const auto keys = physics_key_list();
  CHECK(keys.size() > 30);
  int curves = 0;
  for (const auto& k : keys) {
    CAPTURE(k);
    if (physics_key_is_list(k)) {
      ++curves;
      CHECK_THROWS_AS(parse_vary(k + "=1,2"), sweep_usage_error);
    } else {
      CHECK(parse_vary(k + "=1,2").key == k);
    }
  }
  CHECK(curves == 4);  // the proximity and light curves' distances and readings
  CHECK(physics_key_unit("max_wheel_speed_mm_s") == "mm/s");
  CHECK(physics_key_unit("gravity_m_s2") == "m/s^2");
  CHECK(physics_key_unit("encoder_mm_per_pulse") == "mm/pulse");
  CHECK(physics_key_unit("wheel_force_max_n") == "N");
  CHECK(physics_key_unit("control_cycle_s") == "s");
  CHECK(physics_key_unit("heavy_box_size_y_mm") == "mm");
  CHECK(physics_key_unit("light_box_mass_g") == "g");
  CHECK(physics_key_unit("proximity_ray_half_angle_deg") == "deg");
  CHECK(physics_key_unit("tyre_friction") == "");
  CHECK(physics_key_unit("velocity_iterations") == "");
  CHECK(physics_key_unit("not_a_key_s") == "");
}

TEST_CASE("the grid: the product of the axes, the last varying fastest, --physics first, limits") {
  sweep_config c;
  c.rules_files = {"a.sbs"};
  c.axes = {parse_vary("heavy_box_mass_g=80,100,120"), parse_vary("tyre_friction=0.4,0.5")};
  c.physics = {{"step_s", "0.025"}};
  CHECK(point_count(c) == 6);
  CHECK(point_indices(c, 0) == std::vector<std::size_t>{0, 0});
  CHECK(point_indices(c, 1) == std::vector<std::size_t>{0, 1});
  CHECK(point_indices(c, 5) == std::vector<std::size_t>{2, 1});
  const auto o = point_overrides(c, 3);
  REQUIRE(o.size() == 3);
  CHECK((o[0].key == "step_s" && o[0].value == "0.025"));
  CHECK((o[1].key == "heavy_box_mass_g" && o[1].value == "100"));
  CHECK((o[2].key == "tyre_friction" && o[2].value == "0.5"));
  CHECK_NOTHROW(check_grid(c, 6));
  CHECK_THROWS_WITH_AS(check_grid(c, 5), "--vary: the grid has 6 points (3 x 2), more than 5; give --max-points 6 to run it, or fewer values",
                       sweep_usage_error);
  auto twice = c;
  twice.axes.push_back(parse_vary("tyre_friction=0.6,0.7"));
  CHECK_THROWS_WITH_AS(check_grid(twice, 100), "--vary tyre_friction: the key is varied twice; give its values in one --vary", sweep_usage_error);
  auto both = c;
  both.physics.push_back({"tyre_friction", "0.3"});
  CHECK_THROWS_WITH_AS(check_grid(both, 100), "--physics tyre_friction=0.3: the key is also varied (--vary tyre_friction); give one of them",
                       sweep_usage_error);
  // 10^5 x 10^5 points: counted without overflow, refused.
  auto huge = c;
  huge.axes = {parse_vary("step_s=0.001:0.1:100000"), parse_vary("tyre_friction=0:1:100000")};
  CHECK(point_count(huge) == 10000000000ull);
  CHECK_THROWS_AS(check_grid(huge, default_max_points), sweep_usage_error);
}

TEST_CASE("shards hold whole worlds: every file's run of a world, and together every run once") {
  sweep_config c;
  c.rules_files = {"a.sbs", "b.sbs", "c.sbs"};
  c.axes = {parse_vary("heavy_box_mass_g=80,100,120")};
  c.situations = {"S1", "S3"};
  c.trials = 5;
  const auto whole = sweep_tasks(c);
  REQUIRE(whole.size() == 3u * 2 * 5 * 3);
  // Order: points, situations, trials, files.
  CHECK((whole[0].point == 0 && whole[0].situation == "S1" && whole[0].index == 0 && whole[0].file == 0));
  CHECK((whole[1].file == 1 && whole[3].index == 1 && whole[15].situation == "S3" && whole[30].point == 1));
  std::map<std::tuple<std::size_t, std::string, int, std::size_t>, int> seen;
  for (int k = 0; k < 4; ++k) {
    auto ck = c;
    ck.shard_index = k;
    ck.shard_count = 4;
    std::map<std::size_t, int> files_of_world;
    for (const auto& t : sweep_shard_tasks(ck)) {
      CHECK(t.world % 4 == static_cast<std::size_t>(k));
      ++seen[{t.point, t.situation, t.index, t.file}];
      ++files_of_world[t.world];
    }
    for (auto& [w, n] : files_of_world) CHECK(n == 3);
  }
  CHECK(seen.size() == whole.size());
  for (auto& [k, n] : seen) CHECK(n == 1);
}

TEST_CASE("the JSON reads back to itself; shards merge into the whole, byte for byte; bad parts are named") {
  const auto d = synthetic(2, {parse_vary("heavy_box_mass_g=80,100")});
  const std::string text = sweep_json(d);
  CHECK(is_sweep_json(text));
  CHECK_FALSE(is_sweep_json("{\"rules\": \"x\"}"));
  CHECK(sweep_json(parse_sweep_json(text, "whole.json")) == text);
  const json j = json::parse(text);
  CHECK(j["files"][1]["rules_hash"] == "0000000000000002");
  CHECK(j["sweep"]["axes"][0]["unit"] == "g");
  CHECK(j["points"][1]["values"]["heavy_box_mass_g"] == 100);
  CHECK(j["points"][1]["physics"]["step_s"] == 1);
  CHECK(j["trial_seeds"]["S2"][3] == derive_seed(9, "S2", 3));
  // Point 0, S1: A succeeds in trials 1, 2 (not 0, 3); B in 0, 1, 3 (not 2).
  const json& s1 = j["points"][0]["situations"][0];
  CHECK(s1["files"][0]["successes"] == 2);
  CHECK(s1["files"][1]["successes"] == 3);
  CHECK(s1["paired"][0]["both"] == 1);
  CHECK(s1["paired"][0]["a_only"] == 1);
  CHECK(s1["paired"][0]["b_only"] == 2);
  CHECK(s1["paired"][0]["neither"] == 0);
  CHECK(s1["paired"][0]["difference"] == doctest::Approx(0.25));

  auto parts = shard_parts(d, 3);
  CHECK(format_sweep(parts[1]).find("INCOMPLETE: shards 1 of 3 only") != std::string::npos);
  const auto merged = merge_sweeps({parts[2], parts[0], parts[1]}, {"p2", "p0", "p1"});
  CHECK(sweep_json(merged) == text);
  CHECK(format_sweep(merged) == format_sweep(d));
  CHECK(sweep_csv(merged) == sweep_csv(d));
  const auto two = merge_sweeps({parts[0], parts[2]}, {"p0", "p2"});
  CHECK(two.shards == std::vector<int>{0, 2});

  CHECK_THROWS_WITH_AS(merge_sweeps({parts[0], parts[0]}, {"p0", "again"}), "again: shard 0 of 3 is given twice", experiment_error);
  auto other_grid = parts[1];
  other_grid.config.axes[0].texts[1] = "110";
  CHECK_THROWS_WITH_AS(merge_sweeps({parts[0], other_grid}, {"p0", "p1"}),
                       doctest::Contains("p1: the grid differs from p0's"), experiment_error);
  auto other_rules = parts[1];
  other_rules.config.rules_hashes[1] = "ffffffffffffffff";
  CHECK_THROWS_WITH_AS(merge_sweeps({parts[0], other_rules}, {"p0", "p1"}),
                       doctest::Contains("p1: the rules' contents (rules_hash) differs"), experiment_error);
  auto cut = parts[1];
  cut.trials.pop_back();
  CHECK_THROWS_WITH_AS(merge_sweeps({parts[0], cut}, {"p0", "p1"}), doctest::Contains("p1: point 1 (heavy_box_mass_g=100) file "),
                       experiment_error);
  CHECK_THROWS_WITH_AS(check_sweep_records(cut, "p1"), doctest::Contains(": missing"), experiment_error);
  auto doubled = parts[1];
  doubled.trials.push_back(doubled.trials.front());
  CHECK_THROWS_WITH_AS(check_sweep_records(doubled, "p1"), doctest::Contains(": given twice"), experiment_error);
  auto foreign = parts[1];
  foreign.trials.push_back(parts[0].trials.front());
  CHECK_THROWS_WITH_AS(check_sweep_records(foreign, "p1"), doctest::Contains("belongs to shard 0 of 3"), experiment_error);
  auto reseeded = parts[1];
  reseeded.trials.front().trial.seed += 1;
  CHECK_THROWS_WITH_AS(check_sweep_records(reseeded, "p1"), doctest::Contains("is not this trial's"), experiment_error);
  auto late = parts[1];
  late.trials.front().trial.end_s = 1e9;
  CHECK_THROWS_WITH_AS(check_sweep_records(late, "p1"), doctest::Contains("is not a time between 0 and the limit"), experiment_error);
}

TEST_CASE("the CSV: one row per point x file x situation, the paired columns empty for the first file") {
  const auto d = synthetic(2, {parse_vary("heavy_box_mass_g=80,100"), parse_vary("tyre_friction=0.4,0.5,0.6")});
  const std::string csv = sweep_csv(d);
  std::vector<std::string> lines;
  std::istringstream in(csv);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  REQUIRE(lines.size() == 1 + 6 * 2 * 3);
  CHECK(lines[0].rfind("point,physics.heavy_box_mass_g,physics.tyre_friction,file,rules,rules_hash,situation,trials,", 0) == 0);
  const std::size_t fields = count(lines[0], ",");
  for (const auto& l : lines) CHECK(count(l, ",") == fields);
  CHECK(lines[1].rfind("0,80,0.4,A,rules/f0.sbs,0000000000000001,S1,4,", 0) == 0);
  CHECK(lines[1].substr(lines[1].size() - 8) == ",,,,,,,,");
  CHECK(lines[2].rfind("0,80,0.4,B,rules/f1.sbs,0000000000000002,S1,4,3,0.75,", 0) == 0);
  CHECK(lines.back().rfind("5,100,0.6,B,", 0) == 0);
}

TEST_CASE("the figure: one panel per situation, one line per file, the key and its unit, a title that reads alone") {
  const auto d = synthetic(2, {parse_vary("heavy_box_mass_g=80,100,120")});
  std::ostringstream out;
  write_sweep_svg(out, d);
  const std::string svg = out.str();
  CHECK(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0) == 0);
  CHECK(count(svg, "<g class=\"panel\"") == 3);
  for (const char* s : {"S1", "S2", "S3"}) CHECK(count(svg, fmt::format("data-situation=\"{}\"", s)) == 1);
  CHECK(count(svg, "<polyline class=\"rate\" data-file=\"A\"") == 3);
  CHECK(count(svg, "<polyline class=\"rate\" data-file=\"B\"") == 3);
  CHECK(count(svg, "<polyline") == 6);
  CHECK(count(svg, ">heavy_box_mass_g (g)</text>") == 3);
  CHECK(svg.find("Success rate against heavy_box_mass_g (g), 95% Wilson intervals") != std::string::npos);
  CHECK(svg.find("A = rules/f0.sbs (the reference)") != std::string::npos);
  CHECK(svg.find("B = rules/f1.sbs") != std::string::npos);
  CHECK(svg.find("4 trials per situation, point and file, seed 9") != std::string::npos);
  // Each point's marker says its numbers: A at 100 g in S1 (point 1) succeeds in trials 0, 2, 3... of 4.
  CHECK(svg.find("A heavy_box_mass_g=100: 3 of 4 (75.0%") != std::string::npos);

  const auto two = synthetic(3, {parse_vary("heavy_box_mass_g=80,100"), parse_vary("tyre_friction=0.4,0.5,0.6")});
  std::ostringstream heat;
  write_sweep_svg(heat, two);
  const std::string h = heat.str();
  CHECK(count(h, "<g class=\"panel\"") == 3 * 3);  // files x situations
  CHECK(count(h, "<rect class=\"cell\"") == 3 * 3 * 6);
  CHECK(h.find(">tyre_friction</text>") != std::string::npos);
  CHECK(h.find(">heavy_box_mass_g (g)</text>") != std::string::npos);
  CHECK(h.find("Success rate over heavy_box_mass_g (g) and tyre_friction") != std::string::npos);

  auto three = two.config;
  three.axes.push_back(parse_vary("step_s=0.01,0.02"));
  CHECK(sweep_svg_problem(three) == "a figure draws one varied key (lines) or two (heat maps), the sweep varies 3");
}

// ---- the command, on short trials ----

namespace {

const fs::path& scratch() {
  static const fs::path d = sbs_test::make_scratch_dir("sweep_test");
  return d;
}

std::string paper() { return std::string(SBS_SOURCE_DIR) + "/rules/yamada-saito.sbs"; }
std::string still() { return std::string(SBS_SOURCE_DIR) + "/tests/rules/stand-still.sbs"; }
std::string scenarios() { return " --scenarios " + std::string(SBS_SOURCE_DIR) + "/sim/scenarios"; }
std::string tmp(const std::string& name) { return (scratch() / name).string(); }

sbs_test::cli_result run_sbs(const std::string& args) { return sbs_test::run_cli(args, scratch()); }

json read_json(const std::string& name) { return json::parse(sbs_test::read_file(tmp(name))); }

}  // namespace

TEST_CASE("bad input: exit 2 before any run, naming the flag, the key and what is wrong; nothing written") {
  struct bad {
    std::string args, message;
  };
  const std::string p = paper();
  const std::vector<bad> cases{
      {p + " --vary heavy_box_mas=90,100", "--vary heavy_box_mas=90,100: unknown [physics] key 'heavy_box_mas'; did you mean `heavy_box_mass_g`?"},
      {p + " --vary heavy_box_mass_g=90,-1", "--vary heavy_box_mass_g=-1: key 'physics.heavy_box_mass_g': -1 is out of range [0.1, 1000000]"},
      {p + " --vary velocity_iterations=1:2:3", "--vary velocity_iterations=1.5: key 'physics.velocity_iterations': expected an integer"},
      {p + " --vary step_s=0.0125,0.03", "control cycle (0.1 s) must be a whole multiple of step_s (0.03 s)"},
      {p + " --vary step_s=0.001:0.1:101 --vary tyre_friction=0:1:100",
       "--vary: the grid has 10100 points (101 x 100), more than 10000; give --max-points 10100 to run it"},
      {p + " --vary step_s=0.01,0.02 --vary tyre_friction=0.1,0.2 --vary wall_friction=0.1,0.2 --svg " + tmp("x.svg"),
       "--svg: a figure draws one varied key (lines) or two (heat maps), the sweep varies 3"},
      {p + " --vary tyre_friction=0.1,0.2 --physics tyre_friction=0.3", "the key is also varied"},
      {p, "--vary is required"},
      {p + " --vary tyre_friction=0.1 --trials 0", "--trials: must be at least 1"},
      {p + " --vary tyre_friction=0.1 --situation S5", "--situation"},
  };
  for (const auto& b : cases) {
    CAPTURE(b.args);
    fs::remove(tmp("out.json"));
    const auto r = run_sbs("sweep " + b.args + scenarios() + " --json " + tmp("out.json"));
    CAPTURE(r.err);
    CHECK(r.code == 2);
    CHECK(r.err.find(b.message) != std::string::npos);
    CHECK(r.out.empty());
    CHECK_FALSE(fs::exists(tmp("out.json")));
  }
  // --max-points lets the grid past its check: the next problem (a missing file) is the one told.
  const auto big = run_sbs("sweep " + tmp("missing.sbs") + " --vary step_s=0.001:0.1:101 --vary tyre_friction=0:1:100 --max-points 10100");
  CHECK(big.code == 2);
  CHECK(big.err.find("cannot read `" + tmp("missing.sbs") + "`") != std::string::npos);
  // --scenarios is found by the one search, as sbs experiment finds it; a folder that is not
  // there says where it was looked for.
  const auto nowhere = run_sbs("sweep " + p + " --vary tyre_friction=0.5 --scenarios no-such-folder");
  CHECK(nowhere.code == 2);
  CHECK(nowhere.err.find("`no-such-folder` is not a folder, nor a shipped one; looked for") != std::string::npos);
  const auto shipped = run_sbs("sweep " + p + " --vary tyre_friction=0.5 --scenarios e-puck --situation S1 --trials 1 --time 1");
  CAPTURE(shipped.err);
  CHECK(shipped.code == 0);
  CHECK(shipped.out.find("S1") != std::string::npos);
}

TEST_CASE("one point of a sweep is sbs experiment --physics KEY=V on the same worlds, run for run") {
  // A box size: part of the world's start (its fingerprint), so the two points cannot agree by chance.
  REQUIRE(run_sbs("sweep " + paper() + " --vary light_box_size_x_mm=50,70 --situation S1 --trials 2 --seed 4 --time 3 --jobs 2" +
              scenarios() + " --json " + tmp("one.json")).code == 0);
  const json s = read_json("one.json");
  std::vector<json> at[2];
  for (const auto& t : s["trial_results"]) {
    json r = t;
    r.erase("point");
    r.erase("file");
    at[t["point"].get<int>()].push_back(r);
  }
  for (int p = 0; p < 2; ++p) {
    CAPTURE(p);
    const std::string v = p == 0 ? "50" : "70";
    REQUIRE(run_sbs("experiment " + paper() + " --physics light_box_size_x_mm=" + v + " --situation S1 --trials 2 --seed 4 --time 3 "
                "--jobs 1" + scenarios() + " --json " + tmp("e.json")).code == 0);
    const json e = read_json("e.json");
    REQUIRE(at[p].size() == 2);
    REQUIRE(e["trial_results"].size() == 2);
    for (std::size_t i = 0; i < 2; ++i) CHECK(at[p][i] == e["trial_results"][i]);  // every field: seed, world, times, fired, lines
    CHECK(s["points"][p]["physics"] == e["physics"]);
    CHECK(s["files"][0]["rules_hash"] == e["rules_hash"]);
  }
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK(at[0][i]["seed"] == at[1][i]["seed"]);    // the same seed at every point
    CHECK(at[0][i]["world"] != at[1][i]["world"]);  // in another world: the point's physics was set
  }
}

TEST_CASE("two files: the paired difference, interval and McNemar p at a point are sbs compare's on the same worlds") {
  // The paper's robots against robots that never move (they never succeed): discordant trials.
  REQUIRE(run_sbs("sweep " + paper() + " " + still() + " --vary light_box_mass_g=10,20 --situation S1 --trials 4 --seed 3 --time 200 "
              "--jobs 2" + scenarios() + " --json " + tmp("two.json") + " --svg " + tmp("two.svg")).code == 0);
  REQUIRE(run_sbs("compare " + paper() + " " + still() + " --physics light_box_mass_g=20 --situation S1 --trials 4 --seed 3 --time 200 "
              "--jobs 2" + scenarios() + " --json " + tmp("cmp.json")).code == 0);
  const json s = read_json("two.json"), c = read_json("cmp.json");
  const json& at = s["points"][1]["situations"][0];
  const json& pair = at["paired"][0];
  const json& cs = c["situations"][0];
  CHECK(at["files"][0]["successes"] == cs["a"]["successes"]);
  CHECK(at["files"][1]["successes"] == cs["b"]["successes"]);
  CHECK(at["files"][0]["median_time_to_success_s"] == cs["a"]["median_time_to_success_s"]);
  for (const char* k : {"both", "a_only", "b_only", "neither", "difference", "interval", "p_value", "verdict"}) {
    CAPTURE(k);
    CHECK(pair[k] == cs[k]);
  }
  CHECK(cs["a_only"].get<int>() > 0);  // the check compares something: the paper's robots did push a box home
  const std::string svg = sbs_test::read_file(tmp("two.svg"));
  CHECK(count(svg, "<g class=\"panel\"") == 1);
  CHECK(count(svg, "<polyline class=\"rate\"") == 2);
}

TEST_CASE("a sharded sweep merged by sbs merge is the unsharded sweep, JSON byte for byte and table line for line") {
  const std::string base = "sweep " + paper() + " " + still() + " --vary tyre_friction=0.3,0.5 --vary box_friction=0.4,0.6 "
                           "--situation S1 --trials 2 --seed 5 --time 2 --jobs 2" + scenarios();
  const auto whole = run_sbs(base + " --json " + tmp("whole.json") + " --svg " + tmp("whole.svg"));
  REQUIRE(whole.code == 0);
  CHECK(whole.err.find("sbs sweep: 16 runs at 4 points in ") != std::string::npos);  // not a terminal: no progress
  CHECK(whole.err.find("runs/s") == std::string::npos);
  REQUIRE(run_sbs(base + " --shard 0/3 --json " + tmp("p0.json")).code == 0);
  REQUIRE(run_sbs(base + " --shard 2/3 --json " + tmp("p2.json")).code == 0);
  const auto incomplete = run_sbs("merge " + tmp("p0.json") + " " + tmp("p2.json"));
  CHECK(incomplete.code == 1);
  CHECK(incomplete.err.find("missing shard 1/3 of the batch (2 of 3 given): run only it again (sbs sweep ... --shard K/3") !=
        std::string::npos);
  REQUIRE(run_sbs(base + " --shard 1/3 --json " + tmp("p1.json")).code == 0);
  const auto merged = run_sbs("merge " + tmp("p2.json") + " " + tmp("p0.json") + " " + tmp("p1.json") + " --json " + tmp("merged.json") +
                          " --svg " + tmp("merged.svg"));
  REQUIRE(merged.code == 0);
  CHECK(sbs_test::read_file(tmp("merged.json")) == sbs_test::read_file(tmp("whole.json")));
  CHECK(sbs_test::read_file(tmp("merged.svg")) == sbs_test::read_file(tmp("whole.svg")));  // the figure from the parts
  CHECK(merged.out == whole.out);
  // An experiment's part is not a sweep's.
  REQUIRE(run_sbs("experiment " + paper() + " --situation S1 --trials 1 --time 1" + scenarios() + " --json " + tmp("exp.json")).code == 0);
  const auto mixed = run_sbs("merge " + tmp("p0.json") + " " + tmp("exp.json"));
  CHECK(mixed.code == 1);
  CHECK(mixed.err.find("exp.json: not a sweep's part") != std::string::npos);
  const auto experiment_svg = run_sbs("merge " + tmp("exp.json") + " --svg " + tmp("e.svg"));
  CHECK(experiment_svg.code == 2);
  CHECK(experiment_svg.err.find("--svg draws a sweep's figure") != std::string::npos);
}

TEST_CASE("a sweep's header and JSON give the time limit used; median times are the decimals of their cycles") {
  auto d = synthetic(1, {parse_vary("heavy_box_mass_g=80")});
  d.config.time_limit_s = 0;  // the scenarios'
  d.time_limits_s = {{"S1", 1800}, {"S2", 1800}, {"S3", 1800}};
  // Two successes in S1 at 100.1 s and 100.3 s: their mean in doubles is 100.19999999999999.
  int k = 0;
  for (auto& t : d.trials)
    if (t.trial.situation == "S1") {
      t.trial.success = k < 2;
      t.trial.success_s = t.trial.end_s = k == 0 ? 100.1 : k == 1 ? 100.3 : 1800;
      ++k;
    }
  CHECK(format_sweep(d).find("time limit 1800 s (the scenario's)") != std::string::npos);
  const std::string text = sweep_json(d);
  const json j = json::parse(text);
  CHECK(j["time_limit_s"] == 1800);
  CHECK(j["time_limit_source"] == "scenario");
  CHECK(j["time_limits_s"]["S2"] == 1800);
  CHECK(text.find("\"median_time_to_success_s\": 100.2,") != std::string::npos);
  CHECK(text.find("100.19999") == std::string::npos);
  const auto back = parse_sweep_json(text, "s.json");
  CHECK(back.config.time_limit_s == 0);
  CHECK(sweep_json(back) == text);
}
