// Times `sbs improve` as a user runs it (the real binary, from outside), on the shipped paper's
// file and the shipped S1 scenario, and beside it `sbs experiment` running the same number of
// plain S1 runs: the search's cost over its runs alone. Prints each wall time, the median, runs
// a second, the ratio to the plain runs, and the projection to issue 18's goal (a budget of
// 20,000 runs of S1 within 15 minutes on 2 cores) when the budget given is a fraction of it.
// The machine's load average before and after is printed too (it is shared). Usage:
//   bench_improve_bench [BUDGET] [REPEATS] [JOBS] [RULES] [FLAGS] [REPORT] [plain|noplain]
// (defaults: 2000 1 2 rules/yamada-saito.sbs "" "" plain; run from the source tree). FLAGS are
// more flags of sbs improve ("--keep-conditions"); REPORT keeps the last repeat's JSON report;
// noplain skips the plain runs.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {

std::string loadavg() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

/// CPU seconds (user + system) of the finished children so far.
double children_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  auto sec = [](const timeval& t) { return static_cast<double>(t.tv_sec) + t.tv_usec / 1e6; };
  return sec(u.ru_utime) + sec(u.ru_stime);
}

double last_cpu_s = 0;  ///< CPU seconds of the last timed command

double timed(const std::string& cmd) {
  const double cpu0 = children_cpu_s();
  auto t0 = std::chrono::steady_clock::now();
  int status = std::system(cmd.c_str());
  double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  last_cpu_s = children_cpu_s() - cpu0;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    fmt::print(stderr, "bench: failed: {}\n", cmd);
    std::exit(1);
  }
  return s;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const auto n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

}  // namespace

int main(int argc, char** argv) {
  const long budget = argc > 1 ? std::atol(argv[1]) : 2000;
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 1;
  const int jobs = argc > 3 ? std::atoi(argv[3]) : 2;
  const std::string rules = argc > 4 ? argv[4] : "rules/yamada-saito.sbs";
  const std::string flags = argc > 5 ? argv[5] : "";
  const std::string keep_report = argc > 6 ? argv[6] : "";
  const bool with_plain = !(argc > 7 && std::string(argv[7]) == "noplain");
  const int held_out = 100;
  const long goal = 20000;
  const fs::path sbs = fs::canonical("/proc/self/exe").parent_path().parent_path() / "sbs";
  const fs::path tmp = fs::temp_directory_path() / fmt::format("sbs_improve_bench_{}", ::getpid());
  fs::create_directories(tmp);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // lines as they come, also into a file
  fmt::print("bench: sbs improve {} --situation S1 --budget {} --jobs {} --held-out {} {} (x{}); load average {}\n",
             rules, budget, jobs, held_out, flags, repeats, loadavg());
  std::vector<double> search, plain, search_cpu;
  long runs = 0, held_runs = 0;
  for (int r = 0; r < repeats; ++r) {
    const std::string json = (tmp / "report.json").string();
    search.push_back(timed(fmt::format("{} improve {} --situation S1 --budget {} --jobs {} --held-out {} --seed {} {} "
                                       "--json {} > /dev/null 2>&1",
                                       sbs.string(), rules, budget, jobs, held_out, r + 1, flags, json)));
    search_cpu.push_back(last_cpu_s);
    if (!keep_report.empty()) fs::copy_file(json, keep_report, fs::copy_options::overwrite_existing);
    std::ifstream in(json);
    auto j = nlohmann::json::parse(in);
    runs = j["runs"].get<long>();
    held_runs = j["held_out_runs"].get<long>();
    // The same number of plain runs (the search's and the held-out test's), one batch.
    if (with_plain) plain.push_back(timed(fmt::format("{} experiment {} --situation S1 --trials {} --jobs {} --seed {} --no-coverage "
                                      "> /dev/null 2>&1",
                                      sbs.string(), rules, runs + held_runs, jobs, r + 1)));
    fmt::print("  repeat {}: search {} runs + held-out {} runs in {:.1f} s wall, {:.1f} s CPU", r + 1, runs, held_runs,
               search.back(), search_cpu.back());
    if (with_plain) fmt::print("; sbs experiment of {} S1 runs {:.1f} s", runs + held_runs, plain.back());
    fmt::print("\n");
  }
  fs::remove_all(tmp);
  const double ms = median(search);
  const double rate = (runs + held_runs) / ms;
  const double mc = median(search_cpu);
  fmt::print("median: search {:.1f} s ({:.1f} runs/s), {:.1f} s CPU ({:.1f} ms CPU a run; on {} idle cores at "
             "least {:.1f} s wall)", ms, rate, mc, 1000 * mc / (runs + held_runs), jobs, mc / std::max(1, jobs));
  if (with_plain) fmt::print(", plain runs {:.1f} s; search / plain = {:.2f}", median(plain), ms / median(plain));
  fmt::print("\n");
  if (budget < goal) {
    const double projected = (goal + held_runs) / rate;
    const double cpu_projected = mc / (runs + held_runs) * (goal + held_runs) / std::max(1, jobs);
    fmt::print("projected for --budget {} (at this run's runs/s, held-out {} runs on top): {:.0f} s = {:.1f} min "
               "wall at this load; from the CPU time on {} idle cores: {:.1f} min (goal: 15 min)\n",
               goal, held_runs, projected, projected / 60, jobs, cpu_projected / 60);
  } else {
    fmt::print("budget {} itself: {:.1f} min wall at this load; its CPU time on {} idle cores: {:.1f} min (goal: "
               "15 min)\n", budget, ms / 60, jobs, mc / std::max(1, jobs) / 60);
  }
  fmt::print("load average after: {}\n", loadavg());
  return 0;
}
