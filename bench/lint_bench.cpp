// Lint speed: a generated file of 64 states and 1000 behaviors (target < 1 s) and, when it is
// there, the paper's rules/yamada-saito.sbs (target < 20 ms). Prints medians of several runs.
// Issue 14's files (64 states, 1000 behaviors, 2-6 literals from a window of 12 states, or
// from all 64) go through lint_source in a child process each, for its peak memory, and are
// written to the bench directory so that `sbs lint` can be timed on them from outside.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <fmt/core.h>
#include <fstream>
#include <random>
#include <vector>

#include "lang/compile.hpp"
#include "lang/lint.hpp"
#include "tests/lint_model_gen.hpp"

namespace {
template <class F>
double median_ms(int runs, F&& f) {
  std::vector<double> t;
  for (int i = 0; i < runs; ++i) {
    auto a = std::chrono::steady_clock::now();
    f();
    auto b = std::chrono::steady_clock::now();
    t.push_back(std::chrono::duration<double, std::milli>(b - a).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}
}  // namespace

// Runs f in a child process; returns its peak resident memory in MiB (f's own figures are
// printed by the child).
template <class F>
double in_child_peak_mib(F&& f) {
  std::fflush(stdout);
  pid_t pid = fork();
  if (pid == 0) {
    f();
    std::fflush(stdout);
    _exit(0);
  }
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;
}

void issue14_files(const std::string& dir) {
  using namespace sbs;
  struct file_case {
    const char* name;
    int window;
    bool shuffled;
    int runs;
  };
  for (auto fc : {file_case{"lint-window12.sbs", 12, false, 5}, file_case{"lint-window12-shuffled.sbs", 12, true, 5},
                  file_case{"lint-unstructured.sbs", 64, false, 3}}) {
    testing::text_shape sh;
    sh.window = fc.window;
    sh.shuffle_declarations = fc.shuffled;
    auto text = testing::generated_sbs(1, sh);
    std::string path = dir + "/" + fc.name;
    std::ofstream(path, std::ios::binary) << text;
    double mib = in_child_peak_mib([&] {
      std::size_t findings = 0, inexact = 0;
      std::string first_json;
      bool same = true;
      double ms = median_ms(fc.runs, [&] {
        auto r = lint_source(text, path);
        findings = r.diagnostics.size();
        inexact = 0;
        for (auto& d : r.diagnostics) inexact += !d.exact;
        // The output must not depend on the run (the budget counts work, not time).
        std::string j;
        for (auto& d : r.diagnostics) j += d.message + "\n";
        if (first_json.empty()) first_json = j;
        else same = same && j == first_json;
      });
      double target = fc.window == 12 ? 1000.0 : 8000.0;
      fmt::print("lint {} (parse+check+lint, default budget): median {:.1f} ms over {} run{}, {:.2f} of the "
                 "{:.0f} ms target, {} findings, {} not exact, {}\n",
                 path, ms, fc.runs, fc.runs == 1 ? "" : "s", ms / target, target, findings, inexact,
                 same ? "the same findings every run" : "FINDINGS DIFFER BETWEEN RUNS");
    });
    fmt::print("  peak memory of that process: {:.0f} MiB (budget: 1024 MiB)\n", mib);
  }
}

int main(int argc, char** argv) {
  using namespace sbs;
  // The source tree: SBS_SOURCE_DIR, else this file's path (bench/CMakeLists.txt defines no
  // macro for it; __FILE__ is relative to build/ in a Ninja build, so try it from build/bench/).
  std::string here = __FILE__;
  std::string src = here.substr(0, here.rfind("bench/"));
  if (auto e = std::getenv("SBS_SOURCE_DIR")) src = std::string(e) + "/";
  std::string paper = src + "rules/yamada-saito.sbs";
  if (!std::ifstream(paper) && std::ifstream("../" + paper)) paper = "../" + paper;
  if (argc > 1) paper = argv[1];
  // The generated files go beside this program (build/bench/), or to argv[2].
  std::string self = argv[0];
  std::string dir = argc > 2 ? argv[2] : (self.rfind('/') == std::string::npos ? "." : self.substr(0, self.rfind('/')));
  issue14_files(dir);
  if (std::FILE* f = std::fopen(paper.c_str(), "rb")) {
    std::string text;
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
    std::fclose(f);
    std::size_t findings = 0;
    double ms = median_ms(21, [&] { findings = lint_source(text, paper).diagnostics.size(); });
    fmt::print("lint {} (parse+check+lint): median {:.3f} ms over 21 runs, {:.3f} of the 20 ms target, {} findings\n",
               paper, ms, ms / 20, findings);
    // The analyses alone (issue 14: under 1 ms on the paper's file), on the compiled model.
    if (auto compiled = compile_source(text, paper); compiled.rules) {
      const model& m = compiled.rules->model;
      double ams = median_ms(21, [&] { findings = lint_model(m).diagnostics.size(); });
      fmt::print("lint {} (analyses only): median {:.3f} ms over 21 runs, {:.3f} of the 1 ms target\n",
                 paper, ams, ams);
    }
  } else {
    fmt::print("lint paper file: {} not found, skipped\n", paper);
  }
  // Paper-like IF parts (conjunctions of 1..4 literals of neighbouring states, 1 in 10 with an
  // `or`): the target. Unstructured random nestings of not/and/or over all states: shown for
  // scale; exact dead-rule analysis is coNP-hard in general (it decides DNF tautology), so no
  // exact method is fast on every input.
  for (bool paper_like : {true, false})
    for (int states : {16, 32, 64}) {
      std::mt19937_64 rng(42);
      testing::gen_shape g;
      g.states = states;
      g.behaviors = 1000;
      g.sets = 4;
      g.nevers = 4;
      g.max_depth = 3;
      g.paper_like = paper_like;
      auto m = testing::random_model(rng, g);
      std::size_t findings = 0;
      int runs = states == 64 && !paper_like ? 3 : 5;
      double ms = median_ms(runs, [&] { findings = lint_model(m).diagnostics.size(); });
      fmt::print("lint generated model ({}), {} states, {} behaviors, {} sets (analyses only): "
                 "median {:.1f} ms over {} runs, {} findings{}\n",
                 paper_like ? "paper-like IF parts" : "unstructured IF parts", states, g.behaviors,
                 g.sets, ms, runs, findings,
                 paper_like && states == 64 ? " (target < 1000 ms)" : "");
    }
}
