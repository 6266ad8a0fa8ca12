// `sbs lsp` as an editor sees it: from sending a didChange to receiving the publishDiagnostics
// of that version, over pipes to the real `build/sbs lsp`. The paper's file (docs/lsp.md: under
// 50 ms) and a 64-state, 1000-behavior file (under 1 s); each change keeps the file valid, so
// every one is a full `sbs lint`. Beside each, `sbs lint`'s analyses in-process on the same
// text, and the ratio. Usage: bench_lsp_bench [PATH/TO/sbs] [CHANGES]
#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <fstream>
#include <sstream>

#include "lang/lint.hpp"
#include "tests/lsp_client.hpp"

namespace {
using clock_type = std::chrono::steady_clock;
using sbs::test::json;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v.size() % 2 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2;
}

json range_of(const std::string& text, std::size_t at, std::size_t len) {
  int line = static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
  auto start = text.rfind('\n', at == 0 ? 0 : at - 1);
  int col = static_cast<int>(at - (start == std::string::npos || at == 0 ? 0 : start + 1));
  return {{"start", {{"line", line}, {"character", col}}}, {"end", {{"line", line}, {"character", col + static_cast<int>(len)}}}};
}

// Medians in ms: server (change -> diagnostics) and in-process lint, toggling `a` <-> `b` after
// `marker`.
void measure(const std::string& sbs, const std::string& name, std::string text, const std::string& marker,
             std::string a, std::string b, int changes) {
  sbs::test::lsp_client c(sbs, 600);
  c.initialize();
  const std::string uri = "file:///bench/" + name;
  auto t0 = clock_type::now();
  c.open(uri, text);
  auto diags = c.diagnostics(uri, 1);
  double open_ms = std::chrono::duration<double, std::milli>(clock_type::now() - t0).count();
  std::vector<double> server, local;
  for (int i = 0; i < changes; ++i) {
    auto at = text.find(a, text.find(marker));
    auto range = range_of(text, at, a.size());
    text.replace(at, a.size(), b);
    std::swap(a, b);
    auto t = clock_type::now();
    c.notify("textDocument/didChange", {{"textDocument", {{"uri", uri}, {"version", i + 2}}},
                                         {"contentChanges", json::array({{{"range", range}, {"text", a}}})}});
    diags = c.diagnostics(uri, i + 2);
    server.push_back(std::chrono::duration<double, std::milli>(clock_type::now() - t).count());
    t = clock_type::now();
    auto r = sbs::lint_source(text, name);
    local.push_back(std::chrono::duration<double, std::milli>(clock_type::now() - t).count());
  }
  c.response(c.request("shutdown"));
  c.notify("exit");
  c.wait_exit();
  double s = median(server), l = median(local);
  fmt::print("{:<34} {:>8} {:>10.1f} {:>12.1f} {:>12.1f} {:>7.2f}  ({} findings, open {:.0f} ms)\n", name,
             text.size(), s, l, s - l, l > 0 ? s / l : 0, diags["diagnostics"].size(), open_ms);
}

std::string read(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

int main(int argc, char** argv) {
  char self[PATH_MAX] = {};
  auto n = ::readlink("/proc/self/exe", self, sizeof self - 1);
  std::string dir = n > 0 ? std::string(self, static_cast<std::size_t>(n)) : std::string("bench/x");
  dir = dir.substr(0, dir.rfind('/'));
  std::string sbs = argc > 1 ? argv[1] : dir + "/../sbs";
  int changes = argc > 2 ? std::atoi(argv[2]) : 21;
  std::string source = dir + "/../../rules/yamada-saito.sbs";
  if (auto src = std::getenv("SBS_SOURCE_DIR")) source = std::string(src) + "/rules/yamada-saito.sbs";
  auto paper = read(source);
  if (paper.empty()) {
    fmt::print(stderr, "lsp_bench: cannot read {}\n", source);
    return 2;
  }
  fmt::print("sbs lsp: didChange -> publishDiagnostics, medians of {} changes (ms)\n", changes);
  fmt::print("{:<34} {:>8} {:>10} {:>12} {:>12} {:>7}\n", "file", "bytes", "server", "lint alone", "protocol",
             "ratio");
  measure(sbs, "yamada-saito.sbs", paper, "B-3:", "push-clockwise", "push-counterclockwise", changes);
  measure(sbs, "64 states, 1000 behaviors", sbs::test::big_rule_file(64, 1000), "B-1:", "then go", "then halt",
          std::max(3, changes / 4));
  return 0;
}
