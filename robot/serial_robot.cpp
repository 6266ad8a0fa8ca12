#include "serial_robot.hpp"

#include <fmt/core.h>

#include <chrono>

#include "serial_dialect.hpp"

namespace sbs {

using namespace khepera;

namespace {

double now_s() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

serial_codec khepera_codec() {
  serial_codec c;
  c.version_command = khepera::read_version_command();
  c.parse_version = khepera::parse_version;
  c.speeds_command = khepera::read_speeds_command();
  c.speeds_ok = [](std::string_view l) { return bool(khepera::parse_speeds(l)); };
  c.proximity_command = khepera::read_proximity_command();
  c.light_command = khepera::read_light_command();
  c.encoders_command = khepera::read_encoders_command();
  c.parse_proximity = khepera::parse_proximity;
  c.parse_light = khepera::parse_light;
  c.parse_encoders = khepera::parse_encoders;
  c.set_speeds = khepera::set_speeds_command;
  c.parse_speeds_ack = [](std::string_view l) { return khepera::parse_ack(l, 'd'); };
  // The longest exchange: "N\n" and "n,1023,...,1023\r\n" = 2 + 43 characters; N+O+H+D of one
  // cycle with typical values about 110 (docs/khepera.md), of which O "O\n" and "o,480,...,497\r\n" 37.
  c.longest_exchange_chars = 45;
  c.cycle_chars = 110;
  c.light_chars = 37;
  return c;
}

serial_codec epuck_codec() {
  serial_codec c;
  c.version_command = epuck::read_version_command();
  c.parse_version = [](std::string_view l) {
    auto v = epuck::parse_version(l);
    parsed<version_info> r;
    r.error = v.error;
    if (v) r.value = version_info{*v.value, "sercom"};
    return r;
  };
  c.speeds_command = epuck::read_speeds_command();
  c.speeds_ok = [](std::string_view l) { return bool(epuck::parse_speeds(l)); };
  c.proximity_command = epuck::read_proximity_command();
  c.light_command = epuck::read_light_command();
  c.encoders_command = epuck::read_steps_command();
  c.parse_proximity = epuck::parse_proximity;
  c.parse_light = epuck::parse_light;
  c.parse_encoders = [](std::string_view l) {
    auto q = epuck::parse_steps(l);
    parsed<std::array<std::int32_t, 2>> r;
    r.error = q.error;
    if (q) r.value = std::array<std::int32_t, 2>{(*q.value)[0], (*q.value)[1]};
    return r;
  };
  c.wide_encoders = false;
  c.set_speeds = epuck::set_speeds_command;
  c.parse_speeds_ack = [](std::string_view l) { return epuck::parse_ack(l, 'd'); };
  c.drain_after_version = true;
  // "N\n" and "n,4095,...,4095\r\n" = 2 + 43; N+O+Q+D of a cycle with 4-digit readings: 45 +
  // 45 + "Q\n" "q,-12345,12345\r\n" 18 + "D,1000,1000\n" "d\r\n" 15 = 123, of which O 45.
  c.longest_exchange_chars = 45;
  c.cycle_chars = 123;
  c.light_chars = 45;
  return c;
}

}  // namespace

const serial_codec& codec_for(serial_dialect d) {
  static const serial_codec k = khepera_codec(), e = epuck_codec();
  return d == serial_dialect::epuck ? e : k;
}

int recommended_light_every(int baud, double cycle_s, serial_dialect d) {
  const auto& c = codec_for(d);
  const double full = line_time_s(d, c.cycle_chars, baud), light = line_time_s(d, c.light_chars, baud);
  for (int n = 1; n < 4; ++n)
    if (full - light * (n - 1) / n <= cycle_s) return n;
  return 4;
}

serial_robot::serial_robot(serial_port port, serial_robot_options options)
    : port_(std::move(port)), options_(options), codec_(codec_for(options_.model.dialect)), start_s_(now_s()) {
  timeout_s_ = options_.timeout_s > 0
                   ? options_.timeout_s
                   : 0.1 + line_time_s(options_.model.dialect, codec_.longest_exchange_chars,
                                       port_.baud() > 0 ? port_.baud() : 9600);
  if (options_.retries < 0) options_.retries = 0;
  if (options_.light_every < 1) options_.light_every = 1;
  if (!(options_.time_scale > 0)) options_.time_scale = 1;
  if (!(options_.model.speed_step_mm_s > 0))
    throw robot_error("serial_robot: the robot model needs a speed step (the D command counts in it)");
}

serial_robot::~serial_robot() {
  if (!stopped_ && !hung_up_) stop();
}

void serial_robot::resync() {
  ++stats_.resyncs;
  lines_.clear();
  try {
    stats_.bytes_in += static_cast<long>(port_.drain(options_.drain_quiet_s, 0.5).size());
  } catch (const robot_error&) {
    hung_up_ = true;
    throw;
  }
}

template <class T, class Parse>
T serial_robot::exchange(const std::string& cmd, Parse parse) {
  const std::string shown = printable(cmd.substr(0, cmd.size() - 1));  // without its LF
  if (hung_up_)
    throw robot_error(fmt::format("{}: cannot send {}: the line has hung up", port_.name(), shown));
  std::string received;  // of the last attempt, for the message
  std::string reason;
  char buf[256];
  const int attempts = unresponsive_ ? 1 : options_.retries + 1;
  for (int attempt = 0; attempt < attempts; ++attempt) {
    if (attempt > 0) ++stats_.retries;
    received.clear();
    try {
      port_.write_all(cmd, timeout_s_);
    } catch (const robot_error& e) {
      hung_up_ = true;
      throw robot_error(fmt::format("{} (sending {})", e.what(), shown));
    }
    stats_.bytes_out += static_cast<long>(cmd.size());
    const double sent = now_s();
    const double deadline = sent + timeout_s_;
    bool retry = false;
    while (!retry) {
      while (auto l = lines_.next()) {
        if (l->text.empty()) continue;  // the tail of a CRLF junk line
        if (l->overlong) {
          reason = "an overlong reply line";
          retry = true;
          break;
        }
        auto r = parse(l->text);
        if (r) {
          ++stats_.exchanges;
          unresponsive_ = false;
          return *r.value;
        }
        reason = r.error.reason;
        retry = true;
        break;
      }
      if (retry) break;
      double left = deadline - now_s();
      if (left <= 0) {
        ++stats_.timeouts;
        reason = received.empty() ? "no reply" : "no complete reply";
        retry = true;
        break;
      }
      auto r = port_.read_some(buf, sizeof buf, left);
      if (r.hangup) {
        hung_up_ = true;
        throw robot_error(fmt::format(
            "{}: the line hung up while waiting {:.0f} ms for the reply to {}; received \"{}\"",
            port_.name(), (now_s() - sent) * 1000, shown, printable(received)));
      }
      stats_.bytes_in += static_cast<long>(r.n);
      if (received.size() < 256) received.append(buf, r.n);
      lines_.feed(std::string_view(buf, r.n));
    }
    resync();  // drop whatever is left of the bad or late reply before resending
  }
  unresponsive_ = true;
  throw robot_error(fmt::format(
      "{}: command {} got no valid reply in {} attempts (waiting up to {:.0f} ms each); "
      "last attempt received \"{}\": {}",
      port_.name(), shown, attempts, timeout_s_ * 1000, printable(received), reason));
}

void serial_robot::check_dialect(const std::string& cmd, std::string_view line) {
  const auto ours = options_.model.dialect;
  const auto d = dialect_of_reply(line);
  if (!d || *d == ours) return;
  lines_.clear();
  try {  // what is left of its answer, so that the D,0,0 that follows reads its own
    stats_.bytes_in += static_cast<long>(port_.drain(options_.drain_quiet_s, 0.5).size());
  } catch (const robot_error&) {
    hung_up_ = true;
  }
  throw wrong_dialect_error(
      fmt::format("{}: {} was answered \"{}\", which only {} sends: this looks like {}, not {}", port_.name(),
                  printable(cmd.substr(0, cmd.size() - 1)), printable(line), facts(*d).a_robot, facts(*d).a_robot,
                  facts(ours).a_robot),
      *d);
}

void serial_robot::handshake() {
  try {
    port_.write_all("\r\n", timeout_s_);
    stats_.bytes_in += static_cast<long>(port_.drain(0.05, 1.0).size());
  } catch (const robot_error& e) {
    hung_up_ = true;
    throw robot_error(fmt::format("{} (during the handshake)", e.what()));
  }
  lines_.clear();
  try {
    version_ = exchange<version_info>(codec_.version_command, [this](std::string_view l) {
      auto r = codec_.parse_version(l);
      if (!r) check_dialect(codec_.version_command, l);
      return r;
    });
    if (codec_.drain_after_version) {  // an e-puck's V may add a "HW version" line
      try {
        stats_.bytes_in += static_cast<long>(port_.drain(options_.drain_quiet_s, 0.5).size());
      } catch (const robot_error&) {
        hung_up_ = true;
        throw;
      }
      lines_.clear();
    }
  } catch (const wrong_dialect_error&) {
    throw;
  } catch (const robot_error& b_error) {
    if (hung_up_) throw;
    // No answer to our version command: is it the other robot? Its own version command tells
    // (a real e-puck may answer B with a bare "b", its body light's acknowledgement).
    const auto other = options_.model.dialect == serial_dialect::epuck ? serial_dialect::khepera : serial_dialect::epuck;
    const std::string& probe = codec_for(other).version_command;
    try {
      exchange<bool>(probe, [&](std::string_view l) {
        check_dialect(probe, l);
        parsed<bool> r;
        r.value = true;  // anything else: not the other robot; E decides below
        return r;
      });
    } catch (const wrong_dialect_error&) {
      throw;
    } catch (const robot_error&) {
      if (hung_up_) throw;
    }
    try {  // some firmwares are said to answer E but not B
      auto ok = [this](std::string_view l) {
        parsed<bool> r;
        if (codec_.speeds_ok(l)) r.value = true;
        else r.error.reason = fmt::format("\"{}\" is not an E reply", printable(l));
        return r;
      };
      exchange<bool>(codec_.speeds_command, ok);
      version_ = {"?", "?"};
    } catch (const robot_error&) {
      throw robot_error(fmt::format("no {} answers: {}", facts(options_.model.dialect).robot, b_error.what()));
    }
  }
}

sensor_frame serial_robot::read_sensors() {
  sensor_frame f;
  f.time_s = (now_s() - start_s_) * options_.time_scale;
  // Readings come in the robot's own numbering; sensor_channels puts them in the model's order.
  const auto& ch = options_.model.sensor_channels;
  const auto prox = exchange<std::array<int, 8>>(codec_.proximity_command, codec_.parse_proximity);
  for (std::size_t i = 0; i < 8; ++i) f.proximity[i] = prox[static_cast<std::size_t>(ch[i])];
  if (reads_ % options_.light_every == 0) {
    const auto light = exchange<std::array<int, 8>>(codec_.light_command, codec_.parse_light);
    for (std::size_t i = 0; i < 8; ++i) last_light_[i] = light[static_cast<std::size_t>(ch[i])];
  }
  f.light = last_light_;
  f.encoders = exchange<std::array<std::int32_t, 2>>(codec_.encoders_command, codec_.parse_encoders);
  if (!codec_.wide_encoders)
    for (std::size_t i = 0; i < 2; ++i) f.encoders[i] = steps_[i].feed(f.encoders[i]);
  ++reads_;
  return f;
}

void serial_robot::set_wheel_speeds(double left_mm_s, double right_mm_s) {
  int l = options_.model.speed_steps(left_mm_s), r = options_.model.speed_steps(right_mm_s);
  stopped_ = false;
  exchange<bool>(codec_.set_speeds(l, r), codec_.parse_speeds_ack);
  stopped_ = l == 0 && r == 0;
}

std::optional<std::string> serial_robot::stop_checked() {
  if (last_stop_error_ && unresponsive_ && !hung_up_) {
    try {
      port_.write_all(codec_.set_speeds(0, 0), timeout_s_);
      stats_.bytes_out += 6;
    } catch (const robot_error&) {
      hung_up_ = true;
    }
    return last_stop_error_;
  }
  try {
    set_wheel_speeds(0, 0);
    last_stop_error_.reset();
  } catch (const robot_error& e) {
    last_stop_error_ = e.what();
  }
  return last_stop_error_;
}

void serial_robot::stop() { (void)stop_checked(); }

}  // namespace sbs
