// Language benchmarks (prints figures; not a test):
//  1. one decision (state bits -> behavior) from the compiled table of the paper's SBS-3, vs
//     the reference evaluator on the same vectors, measured in the same run: medians, ratio;
//  2. the same for a random file of 64 states and 1000 behaviors (the cube form);
//  3. compile time of the paper's file, in process;
//  4. `sbs check rules/yamada-saito.sbs` as a whole process (fork/exec), median.
// Usage: bench_lang_bench [path/to/yamada-saito.sbs] [path/to/sbs]
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <vector>

#include <fmt/core.h>

#include "lang/compile.hpp"
#include "lang/reference.hpp"
#include "tests/lang_random_sbs.hpp"

namespace {
using clock_type = std::chrono::steady_clock;
using namespace sbs;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The vectors of a loop; the sum of decisions goes to a volatile so the loop stays.
volatile long sink = 0;

template <class Decide>
double ns_per_decision(const std::vector<state_vector>& vs, long rounds, Decide decide) {
  auto t0 = clock_type::now();
  long sum = 0;
  for (long r = 0; r < rounds; ++r)
    for (auto s : vs) sum += decide(s ^ static_cast<state_vector>(r & 1));
  sink = sink + sum;
  double ns = std::chrono::duration<double, std::nano>(clock_type::now() - t0).count();
  return ns / (static_cast<double>(rounds) * static_cast<double>(vs.size()));
}

void decision_figures(const char* what, const compiled_rules& r, int set, int reps) {
  test::rng g{7};
  std::vector<state_vector> vs(4096);
  state_vector mask = r.model.states.size() >= 64 ? ~state_vector{0}
                                                  : (state_vector{1} << r.model.states.size()) - 1;
  for (auto& v : vs) v = g.next() & mask;
  auto& t = r.tables[static_cast<size_t>(set)];
  std::vector<double> table_ns, ref_ns;
  for (int k = 0; k < reps; ++k) {
    table_ns.push_back(ns_per_decision(vs, 2000, [&](state_vector s) { return t.decide(s); }));
    ref_ns.push_back(ns_per_decision(vs, 5, [&](state_vector s) { return reference_decide(r.model, set, s); }));
  }
  double a = median(table_ns), b = median(ref_ns);
  fmt::print("{}: table ({}, {} entries/tests) {:.2f} ns/decision, reference {:.1f} ns/decision, "
             "ratio {:.0f}x  (medians of {} runs)\n",
             what, t.form(), t.size(), a, b, b / a, reps);
}

std::string find_rules(int argc, char** argv, const std::filesystem::path& exe_dir) {
  if (argc > 1) return argv[1];
  for (auto p : {std::filesystem::path("rules/yamada-saito.sbs"),
                 exe_dir / "../../rules/yamada-saito.sbs", exe_dir / "../../../rules/yamada-saito.sbs"})
    if (std::filesystem::exists(p)) return p.string();
  return "rules/yamada-saito.sbs";
}
}  // namespace

int main(int argc, char** argv) {
  auto exe_dir = std::filesystem::canonical("/proc/self/exe").parent_path();
  std::string rules = find_rules(argc, argv, exe_dir);
  std::string sbs_bin = argc > 2 ? argv[2] : (exe_dir / "../sbs").string();

  auto out = compile_file(rules);
  if (!out.rules) {
    fmt::print(stderr, "cannot compile {}\n", rules);
    return 1;
  }
  decision_figures("paper SBS-3", *out.rules, out.rules->model.find_set("SBS-3"), 7);

  test::random_file_options o;
  o.states = 64;
  o.behaviors = 1000;
  o.sets = 1;
  auto big = compile_source(test::random_sbs(12345, o), "big.sbs");
  if (big.rules) decision_figures("random 64 states, 1000 behaviors", *big.rules, 0, 5);

  std::vector<double> compile_ms;
  for (int k = 0; k < 9; ++k) {
    auto t0 = clock_type::now();
    auto c = compile_file(rules);
    compile_ms.push_back(std::chrono::duration<double, std::milli>(clock_type::now() - t0).count());
    sink = sink + static_cast<long>(c.diagnostics.size());
  }
  fmt::print("compile_file(paper): {:.2f} ms (median of 9, in process)\n", median(compile_ms));

  std::vector<double> process_ms;
  for (int k = 0; k < 15; ++k) {
    auto t0 = clock_type::now();
    pid_t pid = fork();
    if (pid == 0) {
      execl(sbs_bin.c_str(), "sbs", "check", rules.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    process_ms.push_back(std::chrono::duration<double, std::milli>(clock_type::now() - t0).count());
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      fmt::print(stderr, "`{} check {}` failed (status {})\n", sbs_bin, rules, status);
      return 1;
    }
  }
  fmt::print("sbs check {}: {:.1f} ms per process (median of 15, fork/exec)\n", rules,
             median(process_ms));
  return 0;
}
