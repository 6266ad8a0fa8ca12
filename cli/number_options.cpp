#include "number_options.hpp"

#include <charconv>
#include <cmath>

#include <fmt/core.h>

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

CLI::Option* add_shard_option(CLI::App* cmd, int& index, int& count, const std::string& help, bool* given) {
  return cmd
      ->add_option_function<std::string>(
          "--shard",
          [&index, &count, given](const std::string& s) {
            auto slash = s.find('/');
            if (slash == std::string::npos)
              throw CLI::ValidationError("--shard", fmt::format("want K/N with 0 <= K < N (K counts from 0), got '{}'", s));
            count = static_cast<int>(parse_integer("--shard", s.substr(slash + 1), 1, 1000000));
            index = static_cast<int>(parse_integer("--shard", s.substr(0, slash), 0, 1000000));
            if (index >= count)
              throw CLI::ValidationError("--shard", fmt::format("K must be less than N (K counts from 0), got '{}'", s));
            if (given) *given = true;
          },
          help)
      ->type_name("K/N");
}

}  // namespace sbs::cli
