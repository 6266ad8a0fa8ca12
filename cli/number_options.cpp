#include "number_options.hpp"

#include <charconv>
#include <cmath>
#include <string_view>

#include <fmt/core.h>

#include "sim/scenario.hpp"

namespace sbs::cli {

namespace {
[[noreturn]] void refuse(const std::string& flag, const std::string& text, const std::string& why) {
  throw CLI::ValidationError(flag, fmt::format("{}, got '{}'", why, text));
}
}  // namespace

long long parse_integer(const std::string& flag, const std::string& text, long long lo, long long hi) {
  long long v = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec == std::errc::result_out_of_range) {
    bool negative = !text.empty() && text[0] == '-';
    refuse(flag, text, negative ? fmt::format("must be at least {}", lo) : fmt::format("must be at most {}", hi));
  }
  if (ec != std::errc{} || end != text.data() + text.size() || text.empty())
    refuse(flag, text, "must be a whole number");
  if (v < lo) refuse(flag, text, fmt::format("must be at least {}", lo));
  if (v > hi) refuse(flag, text, fmt::format("must be at most {}", hi));
  return v;
}

std::uint64_t parse_seed(const std::string& flag, const std::string& text) {
  if (!text.empty() && text[0] == '-') refuse(flag, text, "must be at least 0");
  std::uint64_t v = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec == std::errc::result_out_of_range) refuse(flag, text, "must be at most 18446744073709551615");
  if (ec != std::errc{} || end != text.data() + text.size() || text.empty())
    refuse(flag, text, "must be a whole number");
  return v;
}

double parse_positive(const std::string& flag, const std::string& text, double hi) {
  double v = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc{} || end != text.data() + text.size() || text.empty() || std::isnan(v))
    refuse(flag, text, "must be a number");
  if (!(v > 0)) refuse(flag, text, "must be greater than 0");
  if (!(v <= hi)) refuse(flag, text, fmt::format("must be at most {:g}", hi));
  return v;
}

double parse_number(const std::string& flag, const std::string& text, double lo, double hi) {
  double v = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc{} || end != text.data() + text.size() || text.empty() || std::isnan(v))
    refuse(flag, text, "must be a number");
  if (!(v >= lo && v <= hi)) refuse(flag, text, fmt::format("must be from {:g} to {:g}", lo, hi));
  return v;
}

CLI::Option* add_number_option(CLI::App* cmd, const std::string& flag, double& target, double lo, double hi,
                               const std::string& help, const std::string& type_name) {
  return cmd
      ->add_option_function<std::string>(
          flag, [flag, &target, lo, hi](const std::string& s) { target = parse_number(flag, s, lo, hi); }, help)
      ->type_name(type_name);
}

CLI::Option* add_seed_option(CLI::App* cmd, const std::string& flag, std::uint64_t& target,
                             const std::string& help) {
  return cmd
      ->add_option_function<std::string>(
          flag, [flag, &target](const std::string& s) { target = parse_seed(flag, s); }, help)
      ->type_name("N");
}

CLI::Option* add_positive_option(CLI::App* cmd, const std::string& flag, double& target,
                                 const std::string& help, const std::string& type_name) {
  return cmd
      ->add_option_function<std::string>(
          flag, [flag, &target](const std::string& s) { target = parse_positive(flag, s); }, help)
      ->type_name(type_name);
}

CLI::Option* add_seed_option(CLI::App* cmd, const std::string& flag, std::optional<std::uint64_t>& target,
                             const std::string& help) {
  return cmd
      ->add_option_function<std::string>(
          flag, [flag, &target](const std::string& s) { target = parse_seed(flag, s); }, help)
      ->type_name("N");
}

CLI::Option* add_time_option(CLI::App* cmd, double& target, const std::string& help) {
  return cmd
      ->add_option_function<std::string>(
          "--time", [&target](const std::string& s) { target = parse_positive("--time", s, sim::max_time_limit_s); },
          help)
      ->type_name("SECONDS");
}

CLI::Option* add_trials_option(CLI::App* cmd, int& target, const std::string& help) {
  return add_integer_option(cmd, "--trials", target, 1, 100000, help);
}

CLI::Option* add_jobs_option(CLI::App* cmd, unsigned& target, const std::string& help) {
  return add_integer_option(cmd, "--jobs", target, 0, 1024, help);
}

CLI::Option* add_shard_option(CLI::App* cmd, int& index, int& count, const std::string& help, bool* given) {
  return cmd
      ->add_option_function<std::string>(
          "--shard",
          [&index, &count, given](const std::string& s) {
            // Judged whole: a message about the `b` of `a/b` would not say what was wrong.
            const auto refuse_shard = [&s](const std::string& why) {
              throw CLI::ValidationError("--shard", fmt::format("{}, got '{}'", why, s));
            };
            const auto slash = s.find('/');
            long long k = 0, n = 0;
            const auto whole = [](std::string_view t, long long& v) {
              auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
              return !t.empty() && ec == std::errc{} && end == t.data() + t.size();
            };
            if (slash == std::string::npos || !whole(std::string_view(s).substr(0, slash), k) ||
                !whole(std::string_view(s).substr(slash + 1), n))
              refuse_shard("want K/N, two whole numbers with 0 <= K < N (K counts from 0)");
            if (n < 1 || n > 1000000) refuse_shard("N of K/N must be from 1 to 1000000");
            if (k < 0) refuse_shard("K of K/N must be at least 0");
            if (k >= n) refuse_shard("K must be less than N (K counts from 0)");
            index = static_cast<int>(k);
            count = static_cast<int>(n);
            if (given) *given = true;
          },
          help + " (default 0/1: all of it)")
      ->type_name("K/N");
}

}  // namespace sbs::cli
