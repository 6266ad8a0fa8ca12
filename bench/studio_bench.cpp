// The studio's cost to the run: simulated seconds per wall second at `speed 0` (as fast as the
// machine goes) with no page and with one page's stream attached (an HTTP client reading
// /api/events, as the page's EventSource does: every `state` event, up to 30 a second).
// docs/studio.md allows 10% loss. Whole runs of the paper's file on the shipped S3 (4 robots,
// 1800 s), restarted through the session's own control, rounds alternating between the two
// cases; prints the medians and their ratio.
//
//   bench_studio_bench [--rounds N] [--scenario NAME] [RULES.sbs]
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <ctime>
#include <exception>
#include <string>
#include <thread>
#include <vector>

#include <httplib.h>

#include "bench/number_arg.hpp"
#include "studio/server.hpp"
#include "studio/session.hpp"

using clock_type = std::chrono::steady_clock;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

double cpu_now() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Restarts the run with `seed` and waits for it to reach its time limit; simulated s / wall s,
// and simulated s / CPU s of the whole process (the run's thread and every server thread).
double one_run(sbs::studio::session& s, std::uint64_t seed, std::vector<double>& per_cpu) {
  auto r = s.control({{"command", "restart"}, {"value", {{"seed", seed}}}});
  long run = r.state->data().run;
  auto t0 = clock_type::now();
  double c0 = cpu_now();
  auto snap = r.state;
  while (!(snap->data().run == run && snap->data().finished)) snap = s.wait_newer(snap->data().seq, std::chrono::seconds(5));
  double wall = std::chrono::duration<double>(clock_type::now() - t0).count();
  per_cpu.push_back(snap->data().time_s / (cpu_now() - c0));
  return snap->data().time_s / wall;
}

}  // namespace

int run_bench(int argc, char** argv) {
  int rounds = 10;
  std::string scenario = "s3", rules = "rules/yamada-saito.sbs";
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--rounds") {
      rounds = static_cast<int>(sbs::bench::number_arg("bench_studio_bench", i, argc, argv, 1, 10000, true));
    } else if (arg == "--scenario" && i + 1 < argc) {
      scenario = argv[++i];
    } else if (arg.rfind("-", 0) == 0) {
      fmt::print(stderr, "bench_studio_bench: unknown flag `{}` (or its value is missing); usage: "
                 "bench_studio_bench [--rounds N] [--scenario NAME] [RULES.sbs]\n", arg);
      return 2;
    } else {
      rules = arg;
    }
  }
  sbs::studio::session_options o;
  o.rules_file = rules;
  o.scenarios = sbs::studio::list_scenarios("sim/scenarios");
  for (auto& e : o.scenarios)
    if (e.name == scenario) o.scenario = e.path;
  if (o.scenario.empty()) {
    fmt::print(stderr, "bench_studio_bench: no scenario {} under ./sim/scenarios (run it from the source tree)\n", scenario);
    return 2;
  }
  o.speed = 0;
  sbs::studio::session s(o);
  sbs::studio::server http(s, {"127.0.0.1", 0});
  http.start();
  s.start();

  std::vector<double> alone, with_page, alone_cpu, with_page_cpu;
  long events = 0;
  for (int k = 0; k < rounds; ++k) {
    alone.push_back(one_run(s, 100 + static_cast<std::uint64_t>(k), alone_cpu));
    std::atomic<bool> stop{false};
    std::atomic<long> got{0};
    std::thread page([&] {
      httplib::Client c("127.0.0.1", http.port());
      c.Get("/api/events", [&](const char* data, size_t n) {
        for (size_t i = 0; i + 6 < n; ++i) got += std::memcmp(data + i, "event:", 6) == 0;
        return !stop.load();
      });
    });
    while (http.streams() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    with_page.push_back(one_run(s, 100 + static_cast<std::uint64_t>(k), with_page_cpu));
    stop = true;
    page.join();
    events += got;
  }
  http.stop();
  s.stop();
  double a = median(alone), b = median(with_page);
  fmt::print("studio, {} on {} at speed 0, {} rounds each (alternating):\n", rules, scenario, rounds);
  fmt::print("  no page:  {:9.0f}x real time (median; range {:.0f}-{:.0f})\n", a,
             *std::min_element(alone.begin(), alone.end()), *std::max_element(alone.begin(), alone.end()));
  fmt::print("  one page: {:9.0f}x real time (median; range {:.0f}-{:.0f}); {} events received\n", b,
             *std::min_element(with_page.begin(), with_page.end()), *std::max_element(with_page.begin(), with_page.end()),
             events);
  fmt::print("  with a page / without: {:.3f} (docs/studio.md allows >= 0.90)\n", b / a);
  double ca = median(alone_cpu), cb = median(with_page_cpu);
  fmt::print("  per CPU second of the process (run + server threads): {:.0f}x and {:.0f}x, ratio {:.3f}\n", ca, cb,
             cb / ca);
  return 0;
}

int main(int argc, char** argv) {
  try {
    return run_bench(argc, argv);
  } catch (const std::exception& e) {
    fmt::print(stderr, "bench_studio_bench: {}\n", e.what());
    return 2;
  }
}
