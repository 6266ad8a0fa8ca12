#include "paired_stats.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/core.h>

#include "lab/experiment.hpp"

namespace sbs::sim {

double paired_difference(const paired_counts& t) {
  return t.n() ? double(t.b_only - t.a_only) / t.n() : 0.0;
}

std::pair<double, double> newcombe_paired_interval(const paired_counts& t) {
  const int n = t.n();
  if (n == 0) return {0, 0};
  // Newcombe's variable 1 is B (the difference is p1 - p2 = B - A), variable 2 is A.
  const double p1 = double(t.b_successes()) / n, p2 = double(t.a_successes()) / n;
  const auto [l1, u1] = wilson_interval(t.b_successes(), n);
  const auto [l2, u2] = wilson_interval(t.a_successes(), n);
  const double margins = double(t.b_successes()) * (n - t.b_successes()) * t.a_successes() *
                         (n - t.a_successes());
  double phi = 0;
  if (margins > 0) {
    const double ad_bc = double(t.both) * t.neither - double(t.b_only) * t.a_only;
    const double num = ad_bc > n / 2.0 ? ad_bc - n / 2.0 : ad_bc < 0 ? ad_bc : 0.0;
    phi = num / std::sqrt(margins);
  }
  const double d = p1 - p2;
  const double dl = std::sqrt(std::max(0.0, (p1 - l1) * (p1 - l1) -
                                                2 * phi * (p1 - l1) * (u2 - p2) +
                                                (u2 - p2) * (u2 - p2)));
  const double du = std::sqrt(std::max(0.0, (u1 - p1) * (u1 - p1) -
                                                2 * phi * (u1 - p1) * (p2 - l2) +
                                                (p2 - l2) * (p2 - l2)));
  return {std::max(-1.0, d - dl), std::min(1.0, d + du)};
}

double mcnemar_exact_p(int a_only, int b_only) {
  const int k = a_only + b_only;
  if (k <= 0) return 1.0;
  const int lo = std::min(a_only, b_only);
  // P(X <= lo) for X ~ Binomial(k, 1/2), term by term in logs (k may be large).
  double sum = 0;
  const double base = std::lgamma(k + 1.0) - k * std::log(2.0);
  for (int i = 0; i <= lo; ++i) sum += std::exp(base - std::lgamma(i + 1.0) - std::lgamma(k - i + 1.0));
  return std::min(1.0, 2 * sum);
}

std::string paired_verdict(const paired_counts& t) {
  if (mcnemar_exact_p(t.a_only, t.b_only) < 0.05)
    return t.b_only > t.a_only ? "B better" : "B worse";
  return fmt::format("no difference found at {} trials", t.n());
}

}  // namespace sbs::sim
