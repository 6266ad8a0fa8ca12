// Lint speed: a generated file of 64 states and 1000 behaviors (target < 1 s) and, when it is
// there, the paper's rules/yamada-saito.sbs (target < 20 ms). Prints medians of several runs.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fmt/core.h>
#include <random>
#include <vector>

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

int main(int argc, char** argv) {
  using namespace sbs;
  // The source tree, from this file's path (bench/CMakeLists.txt defines no macro for it).
  std::string here = __FILE__;
  std::string paper = here.substr(0, here.rfind("bench/")) + "rules/yamada-saito.sbs";
  if (argc > 1) paper = argv[1];
  if (std::FILE* f = std::fopen(paper.c_str(), "rb")) {
    std::string text;
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
    std::fclose(f);
    std::size_t findings = 0;
    double ms = median_ms(21, [&] { findings = lint_source(text, paper).diagnostics.size(); });
    fmt::print("lint {} (parse+check+lint): median {:.3f} ms over 21 runs, {} findings (target < 20 ms)\n",
               paper, ms, findings);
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
