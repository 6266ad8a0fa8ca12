// The statistics of `sbs compare`: Newcombe's paired interval against a published worked
// example and a brute-force recomputation, the exact McNemar p-value against the binomial
// summed by hand, and the verdict on synthetic outcome tables and on identical batches.
#include <doctest/doctest.h>

#include <cmath>

#include "lab/compare.hpp"
#include "lab/experiment_report.hpp"
#include "lab/paired_stats.hpp"

using namespace sbs::sim;

namespace {

// Binomial coefficient by Pascal's triangle, in doubles (exact for the small n used here).
double choose(int n, int k) {
  std::vector<double> row{1};
  for (int i = 1; i <= n; ++i) {
    std::vector<double> next(i + 1, 1);
    for (int j = 1; j < i; ++j) next[j] = row[j - 1] + row[j];
    row = next;
  }
  return row[k];
}

// McNemar exact by enumeration: the probability, under Binomial(k, 1/2), of every outcome at
// most as likely as the one observed (the two-sided "as extreme" sum).
double mcnemar_brute(int x, int y) {
  const int k = x + y;
  if (k == 0) return 1;
  double seen = choose(k, x), p = 0;
  for (int i = 0; i <= k; ++i)
    if (choose(k, i) <= seen * (1 + 1e-12)) p += choose(k, i);
  return std::min(1.0, p / std::pow(2.0, k));
}

// Newcombe's method 10 written out from the paper's formulas, with the Wilson limits solved
// as the roots of the score equation |p - P| = z sqrt(P(1-P)/n) (a quadratic), not by the
// closed form the code uses.
std::pair<double, double> newcombe_brute(int both, int a_only, int b_only, int neither) {
  const double z = 1.959963984540054;
  const int n = both + a_only + b_only + neither;
  auto wilson_roots = [&](int k) {
    const double p = double(k) / n, A = 1 + z * z / n, B = -(2 * p + z * z / n), C = p * p;
    const double disc = std::sqrt(B * B - 4 * A * C);
    return std::pair<double, double>{(-B - disc) / (2 * A), (-B + disc) / (2 * A)};
  };
  const int s1 = both + b_only, s2 = both + a_only;  // variable 1 = B, variable 2 = A
  const double p1 = double(s1) / n, p2 = double(s2) / n;
  auto [l1, u1] = wilson_roots(s1);
  auto [l2, u2] = wilson_roots(s2);
  const double marg = double(s1) * (n - s1) * s2 * (n - s2);
  const double ad_bc = double(both) * neither - double(b_only) * a_only;
  double phi = 0;
  if (marg > 0) phi = (ad_bc > n / 2.0 ? ad_bc - n / 2.0 : std::min(ad_bc, 0.0)) / std::sqrt(marg);
  const double d = p1 - p2;
  return {d - std::sqrt((p1 - l1) * (p1 - l1) - 2 * phi * (p1 - l1) * (u2 - p2) + (u2 - p2) * (u2 - p2)),
          d + std::sqrt((u1 - p1) * (u1 - p1) - 2 * phi * (u1 - p1) * (p2 - l2) + (p2 - l2) * (p2 - l2))};
}

trial_result trial(const std::string& s, int i, bool ok, double t = 100) {
  trial_result r;
  r.situation = s;
  r.index = i;
  r.seed = 1000 + i;
  r.world = 77 + i;
  r.success = ok;
  r.success_s = ok ? t : -1;
  return r;
}

experiment_data batch(const std::string& file, const std::vector<bool>& outcomes) {
  experiment_data d;
  d.config.rules_file = file;
  d.config.seed = 5;
  d.config.trials = static_cast<int>(outcomes.size());
  d.config.situations = {"S1"};
  d.config.transitions = false;
  for (std::size_t i = 0; i < outcomes.size(); ++i) d.trials.push_back(trial("S1", int(i), outcomes[i], 50.0 + i));
  return d;
}

}  // namespace

TEST_CASE("Newcombe's paired interval: the published worked example (Cavo et al. 2012)") {
  // Fagerland, Lydersen & Laake, Statistical Analysis of Contingency Tables (2017), ch. 8:
  // complete response before (variable 1) and after consolidation therapy, 161 patients:
  // 59 both, 6 before only, 16 after only, 80 neither; Newcombe's square-and-add interval
  // -0.0621 (-0.1186 to -0.0046). Here variable 1 is B: b_only = 6, a_only = 16.
  paired_counts t{59, 16, 6, 80};
  CHECK(paired_difference(t) == doctest::Approx(-0.0621).epsilon(0.0005));
  auto [lo, hi] = newcombe_paired_interval(t);
  CHECK(std::round(lo * 10000) / 10000 == doctest::Approx(-0.1186));
  CHECK(std::round(hi * 10000) / 10000 == doctest::Approx(-0.0046));
  // The exact McNemar p of the same table: 2 P(X <= 6), X ~ Bin(22, 1/2) = 110056 / 2^21.
  CHECK(mcnemar_exact_p(16, 6) == doctest::Approx(110056.0 / 2097152.0).epsilon(1e-12));
  CHECK(mcnemar_exact_p(16, 6) == doctest::Approx(0.0525).epsilon(0.001));
}

TEST_CASE("Newcombe's paired interval equals the formulas recomputed on every small table") {
  int checked = 0;
  for (int n = 1; n <= 12; ++n)
    for (int a = 0; a <= n; ++a)
      for (int b = 0; a + b <= n; ++b)
        for (int c = 0; a + b + c <= n; ++c) {
          const int d = n - a - b - c;
          paired_counts t{a, b, c, d};  // both, a_only, b_only, neither
          auto [lo, hi] = newcombe_paired_interval(t);
          auto [blo, bhi] = newcombe_brute(a, b, c, d);
          INFO("table ", a, " ", b, " ", c, " ", d);
          CHECK(lo == doctest::Approx(std::max(-1.0, blo)).epsilon(1e-9));
          CHECK(hi == doctest::Approx(std::min(1.0, bhi)).epsilon(1e-9));
          // The interval holds the estimate and stays inside [-1, 1].
          CHECK(lo <= paired_difference(t) + 1e-12);
          CHECK(hi >= paired_difference(t) - 1e-12);
          CHECK(lo >= -1.0);
          CHECK(hi <= 1.0);
          ++checked;
        }
  CHECK(checked > 1000);
}

TEST_CASE("exact McNemar equals the binomial enumerated by hand") {
  for (int x = 0; x <= 25; ++x)
    for (int y = 0; y <= 25; ++y) {
      INFO(x, " vs ", y);
      CHECK(mcnemar_exact_p(x, y) == doctest::Approx(mcnemar_brute(x, y)).epsilon(1e-10));
    }
  CHECK(mcnemar_exact_p(0, 0) == 1.0);
  CHECK(mcnemar_exact_p(7, 7) == 1.0);
  CHECK(mcnemar_exact_p(0, 5) == doctest::Approx(2.0 / 32));    // 0.0625: not significant
  CHECK(mcnemar_exact_p(0, 6) == doctest::Approx(2.0 / 64));    // 0.03125: significant
  // Large discordant counts do not overflow: 5000 vs 5000 is 1, 4800 vs 5200 is tiny but > 0.
  CHECK(mcnemar_exact_p(5000, 5000) == doctest::Approx(1.0));
  const double p = mcnemar_exact_p(4800, 5200);
  CHECK(p > 0);
  CHECK(p < 1e-4);
}

TEST_CASE("the verdict on synthetic outcome tables") {
  CHECK(paired_verdict({10, 0, 6, 4}) == "B better");
  CHECK(paired_verdict({10, 6, 0, 4}) == "B worse");
  CHECK(paired_verdict({10, 0, 5, 5}) == "no difference found at 20 trials");  // p = 0.0625
  CHECK(paired_verdict({10, 3, 3, 4}) == "no difference found at 20 trials");
  CHECK(paired_verdict({0, 0, 0, 0}) == "no difference found at 0 trials");
  // 100 trials: A 74, B 91, with 20 discordant of which 18 favour B.
  paired_counts t{72, 2, 19, 7};
  CHECK(t.a_successes() == 74);
  CHECK(t.b_successes() == 91);
  CHECK(paired_verdict(t) == "B better");
  auto [lo, hi] = newcombe_paired_interval(t);
  CHECK(lo > 0);
  CHECK(hi < 0.3);
}

TEST_CASE("compare_batches: identical batches give no difference and p = 1") {
  std::vector<bool> out{true, false, true, true, false, true, false, true};
  auto a = batch("a.sbs", out), b = batch("b.sbs", out);
  auto c = compare_batches(a, b);
  REQUIRE(c.situations.size() == 1);
  const auto& s = c.situations[0];
  CHECK(s.counts.both == 5);
  CHECK(s.counts.neither == 3);
  CHECK(s.counts.a_only == 0);
  CHECK(s.counts.b_only == 0);
  CHECK(s.difference == 0);
  CHECK(s.p_value == 1.0);
  CHECK(s.verdict == "no difference found at 8 trials");
  CHECK(s.low < 0);
  CHECK(s.high > 0);
  CHECK(s.a_median_s == s.b_median_s);
  CHECK(format_comparison(c).find("no difference found at 8 trials") != std::string::npos);
  auto j = nlohmann::json::parse(comparison_json(c));
  CHECK(j["situations"][0]["p_value"] == 1.0);
  CHECK(j["situations"][0]["verdict"] == "no difference found at 8 trials");
  CHECK(j["situations"][0]["a"]["successes"] == 5);
}

TEST_CASE("compare_batches pairs trials by index and finds B better on a synthetic table") {
  std::vector<bool> a_out(30, false), b_out(30, false);
  for (int i = 0; i < 30; ++i) {
    a_out[i] = i < 12;            // A: trials 0-11
    b_out[i] = i < 10 || i >= 18; // B: 0-9 and 18-29: 2 only-A, 12 only-B
  }
  auto a = batch("a.sbs", a_out), b = batch("b.sbs", b_out);
  std::reverse(b.trials.begin(), b.trials.end());  // order must not matter, the index does
  auto c = compare_batches(a, b);
  const auto& s = c.situations.at(0);
  CHECK(s.counts.both == 10);
  CHECK(s.counts.a_only == 2);
  CHECK(s.counts.b_only == 12);
  CHECK(s.counts.neither == 6);
  CHECK(s.difference == doctest::Approx(10.0 / 30));
  CHECK(s.p_value == doctest::Approx(mcnemar_brute(2, 12)));
  CHECK(s.verdict == "B better");
  // Swapped, B is worse.
  CHECK(compare_batches(b, a).situations.at(0).verdict == "B worse");
}

TEST_CASE("compare_batches refuses worlds that differ") {
  auto a = batch("a.sbs", {true, false}), b = batch("b.sbs", {true, false});
  b.trials[1].world ^= 1;  // a start pose that depended on the rules
  CHECK_THROWS_WITH_AS(compare_batches(a, b), doctest::Contains("the world differs"), experiment_error);
  b = batch("b.sbs", {true, false});
  b.config.seed = 6;
  CHECK_THROWS_AS(compare_batches(a, b), experiment_error);
}
