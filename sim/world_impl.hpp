#pragma once
// Internals of the Box2D world, shared by its two stages: sim/world.cpp (building, stepping,
// events) and sim/robot_sensors.cpp (what a simulated Khepera senses). Not part of the API:
// only those two files include it.

#include "sim/world.hpp"

#include <box2d/box2d.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

#include "sim/box2d_clock.hpp"
#include "sim/khepera_geometry.hpp"
#include "sim/light_sensor.hpp"
#include "sim/proximity_sensor.hpp"
#include "sim/rng.hpp"
#include "sim/units.hpp"

namespace sbs::sim {
/// Helpers shared by the world and the robots' sensing; not part of the API.
namespace detail {

inline constexpr double pi = 3.141592653589793;

/// What a fixture is, kept in its user data (Box2D 2.4.1: a uintptr_t).
enum class tag : std::uintptr_t { wall = 1, robot = 2, box = 3 };

/// Mixes 64 bits into a running hash (FNV-like with a strong finalizer).
inline void mix(std::uint64_t& h, std::uint64_t v) {
  std::uint64_t x = v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  h ^= splitmix64(x);
}
inline void mix(std::uint64_t& h, double d) {
  std::uint64_t v;
  std::memcpy(&v, &d, sizeof v);
  mix(h, v);
}

/// Collects fixtures whose AABB overlaps a region, except one body's.
struct near_query final : b2QueryCallback {
  std::vector<b2Fixture*>* out;
  const b2Body* self;
  bool ReportFixture(b2Fixture* f) override {
    if (f->GetBody() != self) out->push_back(f);
    return true;
  }
};

/// A reading rounded to the nearest count and clamped to 0..1023 (NaN: 0). Branch-free: the
/// noise makes the clamps unpredictable.
inline int to_count(double v) {
  v = v > 0 ? v : 0.0;
  v = v < 1023 ? v : 1023.0;
  return static_cast<int>(v + 0.5);
}

/// A response curve with a bucket index over its segments: the same points and the same
/// arithmetic as interpolate_curve (sim/sensor_curves.cpp), so the same value bit for bit,
/// without the binary search (two readings per sensor per cycle).
struct fast_curve {
  std::vector<double> xs, ys;
  double past_end = 0;
  double x0 = 0, inv_w = 0;
  /// Per bucket: a segment index i >= 1 with xs[i-1] <= every x that falls in the bucket.
  std::vector<std::uint8_t> start;

  void build(const std::vector<double>& x, const std::vector<double>& y, double past) {
    xs = x;
    ys = y;
    past_end = past;
    start.clear();
    if (xs.size() < 2 || xs.size() > 255 || !(xs.back() > xs.front())) return;  // the slow path
    constexpr int buckets = 128;
    x0 = xs.front();
    const double w = (xs.back() - x0) / buckets;
    inv_w = 1 / w;
    for (int b = 0; b < buckets; ++b) {
      const double edge = x0 + b * w - 1e-6 * w;  // below any x the bucket can receive
      std::size_t i = 1;
      while (i + 1 < xs.size() && xs[i] <= edge) ++i;
      start.push_back(static_cast<std::uint8_t>(i));
    }
  }

  double operator()(double x) const {
    if (start.empty()) return interpolate_curve(xs, ys, x, past_end);
    if (x <= xs.front()) return ys.front();
    if (!(x < xs.back())) return x == xs.back() ? ys.back() : past_end;
    std::size_t b = static_cast<std::size_t>((x - x0) * inv_w);
    if (b >= start.size()) b = start.size() - 1;
    std::size_t i = start[b];
    while (xs[i] <= x) ++i;
    const double t = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
    return ys[i - 1] + t * (ys[i] - ys[i - 1]);
  }
};

/// A sensor's mount in the robot frame, Box2D units, with its three ray directions.
struct mount {
  b2Vec2 pos, axis;
  b2Vec2 ray[3];
  double ray_cos[3];
};

}  // namespace detail

using namespace detail;

class sim_robot;

struct sim_box {
  std::string name;
  box_kind kind = box_kind::light;
  b2Body* body = nullptr;  ///< null once removed
  pose last{};
  double size_x_mm = 0, size_y_mm = 0;
};

struct world::impl {
  scenario sc;
  const physics_params& p;
  b2World w{b2Vec2(0, 0)};
  b2Body* ground = nullptr;  ///< anchors the table-friction joints; no fixtures
  b2Body* walls = nullptr;   ///< its own body: joint partners never collide with each other
  rng placement_rng;
  std::uint64_t seed;
  std::vector<std::unique_ptr<sim_robot>> robots;
  std::vector<sim_box> boxes;
  std::map<std::string, std::size_t> robot_index, box_index;
  std::size_t next_event = 0;
  std::int64_t cycle = 0;
  std::size_t boxes_replaced = 0;  ///< placement.replace_boxes_at_goal count
  std::vector<fired_event> fired;
  double radius_u = 0;    ///< robot radius, units
  double half_base_u = 0; ///< half the wheel base, units
  /// Light curve distance scale: sqrt(lamp.power_w / 50), the curve being for 50 W.
  double light_scale = 1;
  /// Wheel speed drift, AR(1) per control cycle: e = a * e + k * N(0, 1) (sim_robot::drift_wheels).
  double wheel_drift_a = 0, wheel_drift_k = 0;

  // Light occlusion: robots sorted by their bearing from the lamp, built once per cycle.
  struct bearing {
    double phi, rho;  ///< bearing (rad) and distance (units) from the lamp
    b2Vec2 c;
    std::size_t index;
  };
  std::vector<bearing> bearings;
  std::array<mount, 8> mounts;          ///< the 8 sensors, from khepera_geometry.hpp
  b2Vec2 lamp_u;                        ///< lamp position, units
  double mount_reach_u = 0;             ///< the farthest sensor mount from a robot's centre, units
  double width_u = 0, height_u = 0;     ///< the table, units
  std::vector<b2Fixture*> fixtures_scratch;  ///< reused by sensor queries
  std::vector<b2Vec2> occluders_scratch;     ///< reused: one robot's light occluder candidates
  fast_curve proximity_curve, light_curve;   ///< physics.proximity_* / light_* points
  std::vector<std::array<double, 3>> reserved;  ///< fixed poses (x, y, half extent mm) while placing
  std::int64_t bearings_cycle = -1;
  /// Up to this many robots the occluder search tests them all (bearings unsorted, phi 0):
  /// cheaper than atan2, asin and the binary search, and the same candidates after the
  /// exact segment test (the bearing window is conservative).
  static constexpr std::size_t bearings_all_max = 16;
  bool bearings_all = false;
  /// Up to this many robots + boxes a sensor read tests them all instead of querying Box2D's
  /// broad-phase tree (sim_robot::gather_near).
  static constexpr std::size_t scan_bodies_max = 32;
  double rho_min = 0;

  impl(const scenario& s, std::uint64_t seed_)
      : sc(s), p(sc.physics), placement_rng(seed_ ^ 0x5eed5eed5eedULL), seed(seed_) {}

  double time_s() const { return static_cast<double>(cycle) * p.control_cycle_s; }

  void build_table();
  b2Body* make_box_body(const sim_box& b, double x_mm, double y_mm, double angle_deg);
  void add_box(const box_spec& spec);
  /// A box whose rightmost point is at or past this x, mm, touches the goal: within
  /// goal_tolerance_mm, plus the polygon radius and slop Box2D keeps between bodies.
  double goal_line_mm() const {
    return sc.arena.width_mm - p.goal_tolerance_mm - units::mm(b2_polygonRadius + b2_linearSlop);
  }
  /// The (present) box touches the goal: its rightmost corner is at or past goal_line_mm().
  bool at_goal(const sim_box& b) const {
    const auto* s = static_cast<const b2PolygonShape*>(b.body->GetFixtureList()->GetShape());
    const b2Transform& xf = b.body->GetTransform();
    double xmax = -1e300;
    for (int i = 0; i < s->m_count; ++i) xmax = std::max(xmax, static_cast<double>(b2Mul(xf, s->m_vertices[i]).x));
    return units::mm(xmax) >= goal_line_mm();
  }
  /// placement.replace_boxes_at_goal: boxes at the goal go back to random poses.
  void replace_boxes_at_goal();
  void add_robot(const robot_spec& spec);
  void fire(const event_spec& e);
  void place(double half_extent_mm, bool is_box, std::optional<double>& x, std::optional<double>& y,
             const std::string& what, int line);
  void build_bearings();
};

/// The simulated Khepera: a disc with two wheel servos (see apply_drive).
class sim_robot final : public sbs::robot {
 public:
  sim_robot(world::impl& w, std::size_t index, std::string name, b2Body* body, std::uint64_t seed)
      : w_(w), index_(index), name_(std::move(name)), body_(body), noise_(seed),
        wheel_rng_(seed ^ 0x77686565'6c6e6f69ULL) {}

  sensor_frame read_sensors() override {
    if (cache_cycle_ != w_.cycle) {
      compute_frame();
      cache_cycle_ = w_.cycle;
    }
    return frame_;
  }

  void set_wheel_speeds(double left_mm_s, double right_mm_s) override {
    if (state_ != robot_state::active) return;
    cmd_[0] = clamp_speed(left_mm_s);
    cmd_[1] = clamp_speed(right_mm_s);
  }

  /// Servo forces for one substep; called before b2World::Step.
  void apply_drive(double dt) {
    if (!body_) return;
    const auto& p = w_.p;
    const b2Vec2 fwd = body_->GetWorldVector(b2Vec2(1, 0));
    const b2Vec2 left(-fwd.y, fwd.x);
    const b2Vec2 v = body_->GetLinearVelocity();
    const double omega = body_->GetAngularVelocity();
    const double vf = b2Dot(v, fwd), vlat = b2Dot(v, left);
    const double b = w_.half_base_u;
    const double cmd_l = units::len(cmd_[0] * (1 + wheel_err_[0]));
    const double cmd_r = units::len(cmd_[1] * (1 + wheel_err_[1]));
    // A wheel servo that removes `response` of its velocity error per substep when free:
    // common mode through the mass, differential mode through the inertia, each wheel's
    // force then limited by traction. Tied to dt, so the explicit step stays stable.
    const double m = body_->GetMass(), inertia = body_->GetInertia();
    const double resp = p.wheel_servo_response;
    const double fc = resp * m * (0.5 * (cmd_l + cmd_r) - vf) / dt;
    const double torque = resp * inertia * ((cmd_r - cmd_l) / (2 * b) - omega) / dt;
    if (dt != drive_dt_) cache_drive(dt);  // the gains below depend on dt only
    const double fmax = drive_fmax_, ki = drive_ki_, lag_cap = drive_lag_cap_;
    const double vl = vf - omega * b, vr = vf + omega * b;
    lag_[0] = std::clamp(lag_[0] + (cmd_l - vl) * dt, -lag_cap, lag_cap);
    lag_[1] = std::clamp(lag_[1] + (cmd_r - vr) * dt, -lag_cap, lag_cap);
    const double fl = std::clamp(0.5 * fc - torque / (2 * b) + ki * lag_[0], -fmax, fmax);
    const double fr = std::clamp(0.5 * fc + torque / (2 * b) + ki * lag_[1], -fmax, fmax);
    // No sideways slip: a lateral force that cancels the sideways velocity in one substep,
    // bounded by the wheels' lateral friction.
    const double flat_max = drive_flat_max_;
    const double flat = std::clamp(-m * vlat / dt, -flat_max, flat_max);
    const bool idle = fl == 0 && fr == 0 && flat == 0;
    if (idle) return;  // lets a still robot sleep
    body_->ApplyForceToCenter(b2Vec2(static_cast<float>(fwd.x * (fl + fr) + left.x * flat),
                                     static_cast<float>(fwd.y * (fl + fr) + left.y * flat)),
                              true);
    body_->ApplyTorque(static_cast<float>((fr - fl) * b), true);
  }

  /// apply_drive's gains for a substep of dt (the same for every substep of that length).
  void cache_drive(double dt) {
    const auto& p = w_.p;
    const double m = body_->GetMass(), inertia = body_->GetInertia();
    const double b = w_.half_base_u;
    const double fmax = units::force(p.wheel_force_max_n);
    // The integral part (the Khepera's PID has one): each wheel's lag behind its commanded
    // travel, mm, turns into force, ki N/mm, so a stalled wheel pushes up to its traction
    // limit instead of the weak proportional force. Anti-windup: the lag is capped where the
    // integral force reaches the limit.
    // The lag acts as a spring on the body; capped so that its period stays well above the
    // substep in both the common (mass) and the differential (inertia) mode: omega*dt <= 1.
    const double ki = std::min({units::force(p.wheel_servo_ki_n_per_mm) / units::len(1.0),
                                0.5 * m / (dt * dt), 0.5 * inertia / (b * b * dt * dt)});
    const double lag_cap = ki > 0 ? fmax / ki : 0;
    drive_dt_ = dt;
    drive_fmax_ = fmax;
    drive_ki_ = ki;
    drive_lag_cap_ = lag_cap;
    drive_flat_max_ = units::force(p.wheel_lateral_friction * m * p.gravity_m_s2);
  }

  /// Before b2World::Step: where the body stands, to measure the substep's sideways slide.
  void mark_substep() {
    if (!body_) return;
    mark_pos_ = body_->GetPosition();
    mark_left_ = body_->GetWorldVector(b2Vec2(0, 1));
  }

  /// After b2World::Step: no sideways slip (AS-2). The contact solver resolves a robot
  /// pressed into a wall at a slant by sliding it along the wall, sideways to its wheels; the
  /// lateral force of apply_drive, applied before the step, cannot see that within a 50 ms
  /// substep, so the robot would skid along the wall with its wheels turning. Real wheels
  /// grip: the sideways part of the substep's motion is taken back (position and velocity),
  /// except where taking it back would press into what the robot touches, and only as much
  /// as the wheels' lateral friction can stop in one substep.
  void hold_lateral(double dt) {
    if (!body_) return;
    const b2Vec2 pos = body_->GetPosition();
    const b2Vec2 d = pos - mark_pos_;
    const float lat = b2Dot(d, mark_left_);  // world units
    if (std::abs(lat) < 1e-4f) return;
    const b2Vec2 fwd(mark_left_.y, -mark_left_.x);
    // The velocity change friction can give one kg in dt, units/s.
    const double dv_max = units::force(w_.p.wheel_lateral_friction * w_.p.gravity_m_s2) * dt;
    const double v_lat = std::abs(lat) / dt;
    const float held = static_cast<float>(v_lat > dv_max ? dv_max / v_lat : 1.0);
    // Along the heading as far as the solver moved it, but no further into anything touched
    // than the solver left it: each touching normal n bounds s * (fwd . n) >= d . n.
    float s = b2Dot(d, fwd), lo = -b2_maxFloat, hi = b2_maxFloat;
    for (b2ContactEdge* ce = body_->GetContactList(); ce; ce = ce->next) {
      b2Contact* c = ce->contact;
      if (!c->IsTouching()) continue;
      b2WorldManifold wm;
      c->GetWorldManifold(&wm);
      // wm.normal points from fixture A to fixture B: make it point away from the other body.
      const b2Vec2 n = c->GetFixtureA()->GetBody() == body_ ? -wm.normal : wm.normal;
      const float fn = b2Dot(fwd, n), dn = b2Dot(d, n);
      if (fn < -1e-3f) hi = std::min(hi, dn / fn);
      else if (fn > 1e-3f) lo = std::max(lo, dn / fn);
    }
    if (lo > hi) return;  // wedged both ways: leave the solver's answer
    // Never further than the solver moved the body: a grazing normal would allow any s.
    const float reach = d.Length();
    s = std::clamp(std::clamp(s, lo, hi), -reach, reach);
    body_->SetTransform(mark_pos_ + s * fwd + ((1 - held) * lat) * mark_left_, body_->GetAngle());
    // The velocity to match, so that the encoders (count_encoders) see what the wheels did.
    const b2Vec2 v = body_->GetLinearVelocity();
    body_->SetLinearVelocity(static_cast<float>(s / dt) * fwd + ((1 - held) * b2Dot(v, mark_left_)) * mark_left_);
  }

  /// Once a control cycle: the wheels' speed errors drift (physics.wheel_speed_noise_*).
  /// Its own stream, so sensor noise is the same with or without it; none drawn at 0.
  void drift_wheels() {
    const auto& p = w_.p;
    if (p.wheel_speed_noise_relative <= 0) return;
    const double a = w_.wheel_drift_a, k = w_.wheel_drift_k;
    for (auto& e : wheel_err_) e = std::clamp(a * e + k * wheel_rng_.normal(), -0.9, 0.9);
  }

  /// Encoders count the real travel of each wheel's contact point during the substep
  /// (Box2D moves bodies by the post-solve velocity times dt).
  void count_encoders(double dt) {
    if (!body_) return;
    const b2Vec2 fwd = body_->GetWorldVector(b2Vec2(1, 0));
    const double vf = b2Dot(body_->GetLinearVelocity(), fwd);
    const double omega = body_->GetAngularVelocity();
    const double per_pulse = units::len(w_.p.encoder_mm_per_pulse);
    travel_[0] += (vf - omega * w_.half_base_u) * dt / per_pulse;
    travel_[1] += (vf + omega * w_.half_base_u) * dt / per_pulse;
  }

  /// The larger of the commanded wheel speeds and the body's speed, mm/s.
  double top_speed_mm_s() const {
    if (!body_) return 0;
    const double v = units::mm(body_->GetLinearVelocity().Length()) +
                     units::mm(std::abs(body_->GetAngularVelocity()) * w_.radius_u);
    return std::max({std::abs(cmd_[0]), std::abs(cmd_[1]), v});
  }

  pose current_pose() const {
    if (!body_) return last_;
    const b2Vec2 c = body_->GetPosition();
    return {units::mm(c.x), units::mm(c.y), units::deg(body_->GetAngle())};
  }

  void remove() {
    last_ = current_pose();
    state_ = robot_state::removed;
    cmd_ = {0, 0};
    w_.w.DestroyBody(body_);
    body_ = nullptr;
    cache_cycle_ = -1;
  }
  void brake() {
    state_ = robot_state::broken;
    cmd_ = {0, 0};  // the servo keeps its wheels still: it stays as an obstacle
  }

  void hash(std::uint64_t& h) const {
    mix(h, static_cast<std::uint64_t>(state_));
    if (body_) {
      const b2Vec2 c = body_->GetPosition(), v = body_->GetLinearVelocity();
      mix(h, static_cast<double>(c.x));
      mix(h, static_cast<double>(c.y));
      mix(h, static_cast<double>(body_->GetAngle()));
      mix(h, static_cast<double>(v.x));
      mix(h, static_cast<double>(v.y));
      mix(h, static_cast<double>(body_->GetAngularVelocity()));
    }
    mix(h, travel_[0]);
    mix(h, travel_[1]);
    mix(h, lag_[0]);
    mix(h, lag_[1]);
    mix(h, cmd_[0]);
    mix(h, cmd_[1]);
    mix(h, noise_.state_word());
    mix(h, wheel_err_[0]);
    mix(h, wheel_err_[1]);
    mix(h, wheel_rng_.state_word());
  }

  const std::string& name() const { return name_; }
  robot_state state() const { return state_; }
  b2Body* body() const { return body_; }
  std::array<double, 2> command() const { return cmd_; }

 private:
  double clamp_speed(double s) const {
    const auto& p = w_.p;
    if (!std::isfinite(s)) s = 0;
    s = std::clamp(s, -p.max_wheel_speed_mm_s, p.max_wheel_speed_mm_s);
    if (p.speed_quantum_mm_s > 0) s = std::round(s / p.speed_quantum_mm_s) * p.speed_quantum_mm_s;
    return s;
  }

  static std::int32_t wrap(double pulses) {
    // Signed 32-bit counter that wraps like the robot's.
    const double f = std::floor(pulses);
    const auto i = static_cast<std::int64_t>(std::fmod(f, 4294967296.0));
    return static_cast<std::int32_t>(static_cast<std::uint32_t>(i));
  }

  void compute_frame();
  void gather_near(double reach_u) const;

  world::impl& w_;
  std::size_t index_;
  std::string name_;
  b2Body* body_;
  rng noise_;
  rng wheel_rng_;                       ///< wheel speed drift only
  std::array<double, 2> wheel_err_{0, 0};  ///< relative speed error of each wheel
  b2Vec2 mark_pos_{0, 0}, mark_left_{0, 1};  ///< body position and left axis at substep start
  robot_state state_ = robot_state::active;
  std::array<double, 2> cmd_{0, 0};
  std::array<double, 2> travel_{0, 0};  ///< pulses, not yet wrapped
  std::array<double, 2> lag_{0, 0};     ///< servo integral: wheel lag behind command, units
  double drive_dt_ = -1;                 ///< the substep cache_drive computed the gains for
  double drive_fmax_ = 0, drive_ki_ = 0, drive_lag_cap_ = 0, drive_flat_max_ = 0;
  pose last_{};
  sensor_frame frame_{};
  std::int64_t cache_cycle_ = -1;
  /// What the proximity rays can hit, gathered once per read from the broad-phase.
  struct near_body {
    b2Transform xf;
    bool disc = false;
    double r = 0;      ///< disc radius, units
    b2Vec2 lo, hi;     ///< rectangle in its body's frame, units
    b2Vec2 centre;     ///< rectangle: its bounding disc's centre, world units (radius r)
  };
  mutable int walls_near_ = 0;  ///< bit set of the walls within sensing reach
  mutable std::vector<near_body> near_;  ///< reused: no allocation per read
};

}  // namespace sbs::sim
