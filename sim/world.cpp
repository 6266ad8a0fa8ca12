// The Box2D arena: table, walls, boxes with table friction, Kheperas driven by two
// force-limited wheel servos, timed events, lazy sensors (sim/proximity_sensor.hpp,
// sim/light_sensor.hpp). Scale and unit conversions: sim/units.hpp.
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
namespace {

constexpr double pi = 3.141592653589793;

/// What a fixture is, kept in its user data (Box2D 2.4.1: a uintptr_t).
enum class tag : std::uintptr_t { wall = 1, robot = 2, box = 3 };

/// Mixes 64 bits into a running hash (FNV-like with a strong finalizer).
void mix(std::uint64_t& h, std::uint64_t v) {
  std::uint64_t x = v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  h ^= splitmix64(x);
}
void mix(std::uint64_t& h, double d) {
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

/// A reading rounded to the nearest count and clamped to 0..1023.
inline int to_count(double v) {
  if (!(v > 0)) return 0;
  if (v >= 1023) return 1023;
  return static_cast<int>(v + 0.5);
}

/// A sensor's mount in the robot frame, Box2D units, with its three ray directions.
struct mount {
  b2Vec2 pos, axis;
  b2Vec2 ray[3];
  double ray_cos[3];
};

}  // namespace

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
  std::vector<fired_event> fired;
  double radius_u = 0;    ///< robot radius, units
  double half_base_u = 0; ///< half the wheel base, units
  /// Light curve distance scale: sqrt(lamp.power_w / 50), the curve being for 50 W.
  double light_scale = 1;

  // Light occlusion: robots sorted by their bearing from the lamp, built once per cycle.
  struct bearing {
    double phi, rho;  ///< bearing (rad) and distance (units) from the lamp
    b2Vec2 c;
    std::size_t index;
  };
  std::vector<bearing> bearings;
  std::array<mount, 8> mounts;          ///< the 8 sensors, from khepera_geometry.hpp
  b2Vec2 lamp_u;                        ///< lamp position, units
  double width_u = 0, height_u = 0;     ///< the table, units
  std::vector<b2Fixture*> fixtures_scratch;  ///< reused by sensor queries
  std::vector<std::array<double, 3>> reserved;  ///< fixed poses (x, y, half extent mm) while placing
  std::int64_t bearings_cycle = -1;
  double rho_min = 0;

  impl(const scenario& s, std::uint64_t seed_)
      : sc(s), p(sc.physics), placement_rng(seed_ ^ 0x5eed5eed5eedULL), seed(seed_) {}

  double time_s() const { return static_cast<double>(cycle) * p.control_cycle_s; }

  void build_table();
  b2Body* make_box_body(const sim_box& b, double x_mm, double y_mm, double angle_deg);
  void add_box(const box_spec& spec);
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
    const double vl = vf - omega * b, vr = vf + omega * b;
    lag_[0] = std::clamp(lag_[0] + (cmd_l - vl) * dt, -lag_cap, lag_cap);
    lag_[1] = std::clamp(lag_[1] + (cmd_r - vr) * dt, -lag_cap, lag_cap);
    const double fl = std::clamp(0.5 * fc - torque / (2 * b) + ki * lag_[0], -fmax, fmax);
    const double fr = std::clamp(0.5 * fc + torque / (2 * b) + ki * lag_[1], -fmax, fmax);
    // No sideways slip: a lateral force that cancels the sideways velocity in one substep,
    // bounded by the wheels' lateral friction.
    const double flat_max = p.wheel_lateral_friction * m * p.gravity_m_s2 * 100.0;  // kg*cm/s^2
    const double flat = std::clamp(-m * vlat / dt, -flat_max, flat_max);
    const bool idle = fl == 0 && fr == 0 && flat == 0;
    if (idle) return;  // lets a still robot sleep
    body_->ApplyForceToCenter(b2Vec2(static_cast<float>(fwd.x * (fl + fr) + left.x * flat),
                                     static_cast<float>(fwd.y * (fl + fr) + left.y * flat)),
                              true);
    body_->ApplyTorque(static_cast<float>((fr - fl) * b), true);
  }

  /// Once a control cycle: the wheels' speed errors drift (physics.wheel_speed_noise_*).
  /// Its own stream, so sensor noise is the same with or without it; none drawn at 0.
  void drift_wheels() {
    const auto& p = w_.p;
    if (p.wheel_speed_noise_relative <= 0) return;
    const double a = p.wheel_speed_noise_time_s > 0
                         ? std::exp(-p.control_cycle_s / p.wheel_speed_noise_time_s) : 0.0;
    const double k = std::sqrt(1 - a * a) * p.wheel_speed_noise_relative;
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
  robot_state state_ = robot_state::active;
  std::array<double, 2> cmd_{0, 0};
  std::array<double, 2> travel_{0, 0};  ///< pulses, not yet wrapped
  std::array<double, 2> lag_{0, 0};     ///< servo integral: wheel lag behind command, units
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

namespace {

/// Distance along a ray (origin o, unit direction d) to a disc; -1 if missed within max.
inline double ray_disc(b2Vec2 o, b2Vec2 d, b2Vec2 c, double r, double max) {
  const double fx = c.x - o.x, fy = c.y - o.y;
  const double tc = fx * d.x + fy * d.y;
  const double dist2 = fx * fx + fy * fy - tc * tc;
  if (dist2 > r * r || tc < -r) return -1;
  const double t = tc - std::sqrt(r * r - dist2);
  if (t > max) return -1;
  return t < 0 ? 0 : t;
}

/// Distance along a ray to an oriented rectangle (centre c, rotation q, half sizes hx, hy).
inline double ray_rect(b2Vec2 o, b2Vec2 d, const b2Transform& xf, b2Vec2 lo, b2Vec2 hi, double max) {
  const b2Vec2 ol = b2MulT(xf, o);
  const b2Vec2 dl = b2MulT(xf.q, d);
  double t0 = 0, t1 = max;
  const double oc[2] = {ol.x, ol.y}, dc[2] = {dl.x, dl.y}, lc[2] = {lo.x, lo.y}, hc[2] = {hi.x, hi.y};
  for (int k = 0; k < 2; ++k) {
    if (std::abs(dc[k]) < 1e-12) {
      if (oc[k] < lc[k] || oc[k] > hc[k]) return -1;
      continue;
    }
    double ta = (lc[k] - oc[k]) / dc[k], tb = (hc[k] - oc[k]) / dc[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return -1;
  }
  return t0;
}

}  // namespace

void sim_robot::gather_near(double reach) const {
  near_.clear();
  near_query q;
  q.out = &w_.fixtures_scratch;
  q.self = body_;
  w_.fixtures_scratch.clear();
  const b2Vec2 c = body_->GetPosition();
  const float rf = static_cast<float>(reach);
  b2AABB box;
  box.lowerBound = c - b2Vec2(rf, rf);
  box.upperBound = c + b2Vec2(rf, rf);
  w_.w.QueryAABB(&q, box);
  walls_near_ = 0;
  for (b2Fixture* f : w_.fixtures_scratch) {
    if (f->GetBody() == w_.walls) continue;  // the table's edges: tested as planes below
    near_body n;
    const b2Shape* s = f->GetShape();
    n.xf = f->GetBody()->GetTransform();
    if (s->GetType() == b2Shape::e_circle) {
      n.disc = true;
      n.r = static_cast<const b2CircleShape*>(s)->m_radius;
    } else {
      const auto* poly = static_cast<const b2PolygonShape*>(s);
      n.lo = n.hi = poly->m_vertices[0];
      for (int i = 1; i < poly->m_count; ++i) {
        n.lo = b2Min(n.lo, poly->m_vertices[i]);
        n.hi = b2Max(n.hi, poly->m_vertices[i]);
      }
      // A bounding disc, to skip the slab test for rays that pass far from the box.
      n.r = 0.5 * (n.hi - n.lo).Length();
      n.centre = b2Mul(n.xf, 0.5 * (n.lo + n.hi));
    }
    near_.push_back(n);
  }
  // Which of the table's inner faces are within reach (bit 0 left, 1 right, 2 bottom, 3 top).
  if (c.x - rf < 0) walls_near_ |= 1;
  if (c.x + rf > w_.width_u) walls_near_ |= 2;
  if (c.y - rf < 0) walls_near_ |= 4;
  if (c.y + rf > w_.height_u) walls_near_ |= 8;
}

void sim_robot::compute_frame() {
  const auto& p = w_.p;
  frame_.time_s = w_.time_s();
  frame_.encoders = {wrap(travel_[0]), wrap(travel_[1])};
  if (!body_) {  // removed: nothing to sense
    frame_.proximity.fill(0);
    frame_.light.fill(static_cast<int>(std::lround(p.light_dark_reading)));
    return;
  }
  const b2Transform xf = body_->GetTransform();
  const double range_mm = p.proximity_distance_mm.back();
  // Rays start this far inside the body so an object touching the sensor is still hit.
  constexpr double back_mm = 6;
  const double max_u = units::len(range_mm + back_mm);
  gather_near(w_.radius_u + max_u);
  const double back_u = units::len(back_mm);

  w_.build_bearings();
  const b2Vec2 lamp = w_.lamp_u;
  const b2Vec2 c = xf.p;
  const double my_phi = std::atan2(c.y - lamp.y, c.x - lamp.x);
  const double my_rho = (c - lamp).Length();
  // Occluder candidates: robots nearer the lamp whose bearing is close to ours.
  double window = pi;
  if (w_.rho_min > 2 * w_.radius_u && my_rho > 1.05 * w_.radius_u)
    window = std::asin(std::min(1.0, w_.radius_u / w_.rho_min)) +
             std::asin(std::min(1.0, 1.05 * w_.radius_u / my_rho)) + 1e-6;
  auto lo = std::lower_bound(w_.bearings.begin(), w_.bearings.end(), my_phi - window,
                             [](const world::impl::bearing& b, double v) { return b.phi < v; });
  auto hi = std::upper_bound(lo, w_.bearings.end(), my_phi + window,
                             [](double v, const world::impl::bearing& b) { return v < b.phi; });
  const double r2 = w_.radius_u * w_.radius_u;

  for (std::size_t s = 0; s < 8; ++s) {
    const auto& m = w_.mounts[s];
    const b2Vec2 pos = b2Mul(xf, m.pos);
    // Proximity: the best of three rays; a ray's hit counts at its distance along the axis.
    double nearest = 1e301;
    if (!near_.empty() || walls_near_) {
      for (int k = 0; k < 3; ++k) {
        const b2Vec2 dir = b2Mul(xf.q, m.ray[k]);
        const b2Vec2 origin = pos - static_cast<float>(back_u) * dir;
        double t = -1;
        for (const auto& n : near_) {
          double tk;
          if (n.disc)
            tk = ray_disc(origin, dir, n.xf.p, n.r, max_u);
          else
            tk = ray_disc(origin, dir, n.centre, n.r, max_u) < 0 ? -1
                                                              : ray_rect(origin, dir, n.xf, n.lo, n.hi, max_u);
          if (tk >= 0 && (t < 0 || tk < t)) t = tk;
        }
        if (walls_near_) {
          // The inner faces of the walls: x = 0, x = W, y = 0, y = H.
          double tw = -1;
          if ((walls_near_ & 1) && dir.x < 0) tw = std::max(0.0, -static_cast<double>(origin.x) / dir.x);
          if ((walls_near_ & 2) && dir.x > 0) tw = std::max(0.0, (w_.width_u - origin.x) / dir.x);
          if ((walls_near_ & 4) && dir.y < 0) {
            const double ty = std::max(0.0, -static_cast<double>(origin.y) / dir.y);
            tw = tw < 0 ? ty : std::min(tw, ty);
          }
          if ((walls_near_ & 8) && dir.y > 0) {
            const double ty = std::max(0.0, (w_.height_u - origin.y) / dir.y);
            tw = tw < 0 ? ty : std::min(tw, ty);
          }
          if (tw >= 0 && tw <= max_u && (t < 0 || tw < t)) t = tw;
        }
        if (t < 0) continue;
        const double along = std::max(0.0, units::mm(t) - back_mm) * m.ray_cos[k];
        nearest = std::min(nearest, along);
      }
    }
    // The response falls with distance, so the best ray is the nearest hit.
    const double best =
        nearest < 1e300 ? proximity_response(p.proximity_distance_mm, p.proximity_reading, nearest) : 0.0;
    frame_.proximity[s] = to_count(best + p.proximity_noise_sd * noise_.normal());

    // Light: cosine law toward the lamp, dark if a robot stands in between.
    const b2Vec2 axis = b2Mul(xf.q, m.axis);
    const b2Vec2 d = lamp - pos;
    const double dd = b2Dot(d, d);
    const double dist_u = std::sqrt(dd);
    const double cosang = b2Dot(axis, d) / std::max(dist_u, 1e-9);
    double light = p.light_dark_reading;
    if (cosang > 0) {
      bool occluded = false;
      for (auto it = lo; it != hi && !occluded; ++it) {
        if (it->index == index_ || it->rho > my_rho + w_.radius_u) continue;
        // Segment pos -> lamp against the other robot's disc.
        const double fx = it->c.x - pos.x, fy = it->c.y - pos.y;
        const double t = std::clamp((fx * d.x + fy * d.y) / dd, 0.0, 1.0);
        const double ex = fx - t * d.x, ey = fy - t * d.y;
        occluded = ex * ex + ey * ey < r2;
      }
      if (!occluded)
        light = light_response(p.light_distance_mm, p.light_reading, p.light_dark_reading,
                               units::mm(dist_u) / w_.light_scale, cosang);
    }
    light *= 1.0 + p.light_noise_relative * noise_.normal();
    frame_.light[s] = to_count(light);
  }
}

void world::impl::build_bearings() {
  if (bearings_cycle == cycle) return;
  bearings_cycle = cycle;
  bearings.clear();
  const double lx = units::len(sc.lamp.x_mm), ly = units::len(sc.lamp.y_mm);
  rho_min = 1e300;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    b2Body* b = robots[i]->body();
    if (!b) continue;
    const b2Vec2 c = b->GetPosition();
    const double rho = std::hypot(c.x - lx, c.y - ly);
    bearings.push_back({std::atan2(c.y - ly, c.x - lx), rho, c, i});
    rho_min = std::min(rho_min, rho);
  }
  std::sort(bearings.begin(), bearings.end(),
            [](const bearing& a, const bearing& b) { return a.phi < b.phi || (a.phi == b.phi && a.index < b.index); });
}

void world::impl::build_table() {
  w.SetContinuousPhysics(false);  // robots are slow and walls thick: no tunnelling
  b2BodyDef gd;
  ground = w.CreateBody(&gd);
  walls = w.CreateBody(&gd);
  const float W = static_cast<float>(units::len(sc.arena.width_mm));
  const float H = static_cast<float>(units::len(sc.arena.height_mm));
  const float t = 10;  // wall thickness, units (10 cm): nothing fast enough to cross it
  auto wall = [&](float cx, float cy, float hx, float hy) {
    b2PolygonShape s;
    s.SetAsBox(hx, hy, b2Vec2(cx, cy), 0);
    b2FixtureDef fd;
    fd.shape = &s;
    fd.friction = static_cast<float>(p.box_friction);
    fd.userData.pointer = static_cast<std::uintptr_t>(tag::wall);
    walls->CreateFixture(&fd);
  };
  wall(-t / 2, H / 2, t / 2, H / 2 + t);      // left
  wall(W + t / 2, H / 2, t / 2, H / 2 + t);   // right: the goal
  wall(W / 2, -t / 2, W / 2 + t, t / 2);      // bottom
  wall(W / 2, H + t / 2, W / 2 + t, t / 2);   // top
}

void world::impl::place(double half_extent_mm, bool is_box, std::optional<double>& x,
                        std::optional<double>& y, const std::string& what, int line) {
  if (x && y) return;
  const auto& pl = sc.placement;
  const double lo = pl.wall_clearance_mm + half_extent_mm;
  const double xhi = sc.arena.width_mm - lo - (is_box ? std::max(0.0, pl.box_goal_clearance_mm - pl.wall_clearance_mm) : 0);
  const double yhi = sc.arena.height_mm - lo;
  if (xhi < lo || yhi < lo)
    throw scenario_error(fmt::format("{}:{}: no room on the table for {}", sc.path.empty() ? sc.name : sc.path, line, what));
  for (int attempt = 0; attempt < pl.max_attempts; ++attempt) {
    const double cx = x ? *x : placement_rng.uniform(lo, xhi);
    const double cy = y ? *y : placement_rng.uniform(lo, yhi);
    bool ok = true;
    auto clear = [&](b2Vec2 c, double other_half_mm) {
      const double need = half_extent_mm + other_half_mm + pl.clearance_mm;
      const double dx = units::mm(c.x) - cx, dy = units::mm(c.y) - cy;
      return dx * dx + dy * dy >= need * need;
    };
    for (auto& d : reserved) {
      const double need = half_extent_mm + d[2] + pl.clearance_mm;
      if ((d[0] - cx) * (d[0] - cx) + (d[1] - cy) * (d[1] - cy) < need * need) ok = false;
    }
    for (auto& r : robots)
      if (ok && r->body() && !clear(r->body()->GetPosition(), p.robot_diameter_mm / 2)) ok = false;
    for (auto& b : boxes)
      if (ok && b.body && !clear(b.body->GetPosition(), 0.5 * std::hypot(b.size_x_mm, b.size_y_mm))) ok = false;
    if (ok) {
      x = cx;
      y = cy;
      return;
    }
  }
  throw scenario_error(fmt::format("{}:{}: could not place {} with the clearances after {} tries",
                                   sc.path.empty() ? sc.name : sc.path, line, what, pl.max_attempts));
}

b2Body* world::impl::make_box_body(const sim_box& b, double x_mm, double y_mm, double angle_deg) {
  b2BodyDef bd;
  bd.type = b2_dynamicBody;
  bd.position.Set(static_cast<float>(units::len(x_mm)), static_cast<float>(units::len(y_mm)));
  bd.angle = static_cast<float>(units::rad(angle_deg));
  b2Body* body = w.CreateBody(&bd);
  b2PolygonShape s;
  const float hx = static_cast<float>(units::len(b.size_x_mm / 2)), hy = static_cast<float>(units::len(b.size_y_mm / 2));
  s.SetAsBox(hx, hy);
  const double mass = units::kg(b.kind == box_kind::heavy ? p.heavy_box_mass_g : p.light_box_mass_g);
  b2FixtureDef fd;
  fd.shape = &s;
  fd.density = static_cast<float>(mass / (4.0 * hx * hy));
  fd.friction = static_cast<float>(p.box_friction);
  fd.userData.pointer = static_cast<std::uintptr_t>(tag::box);
  body->CreateFixture(&fd);
  // Table friction: Coulomb-like, max force mu*m*g and a matching torque.
  b2FrictionJointDef jd;
  jd.bodyA = ground;
  jd.bodyB = body;
  jd.localAnchorA = body->GetPosition();
  jd.localAnchorB.SetZero();
  const double fmax = p.box_table_friction * mass * p.gravity_m_s2 * 100.0;  // kg*cm/s^2
  jd.maxForce = static_cast<float>(fmax);
  jd.maxTorque = static_cast<float>(fmax * units::len(p.box_torque_radius_mm));
  w.CreateJoint(&jd);
  return body;
}

void world::impl::add_box(const box_spec& spec) {
  sim_box b;
  b.name = spec.name;
  b.kind = spec.kind;
  b.size_x_mm = spec.kind == box_kind::heavy ? p.heavy_box_size_x_mm : p.light_box_size_x_mm;
  b.size_y_mm = spec.kind == box_kind::heavy ? p.heavy_box_size_y_mm : p.light_box_size_y_mm;
  std::optional<double> x = spec.x_mm, y = spec.y_mm;
  place(0.5 * std::hypot(b.size_x_mm, b.size_y_mm), true, x, y, "box '" + spec.name + "'", spec.line);
  b.body = make_box_body(b, *x, *y, spec.angle_deg.value_or(0));
  box_index[b.name] = boxes.size();
  boxes.push_back(std::move(b));
}

void world::impl::add_robot(const robot_spec& spec) {
  std::optional<double> x = spec.x_mm, y = spec.y_mm;
  place(p.robot_diameter_mm / 2, false, x, y, "robot '" + spec.name + "'", spec.line);
  const double heading = spec.heading_deg ? *spec.heading_deg : placement_rng.uniform(-180, 180);
  b2BodyDef bd;
  bd.type = b2_dynamicBody;
  bd.position.Set(static_cast<float>(units::len(*x)), static_cast<float>(units::len(*y)));
  bd.angle = static_cast<float>(units::rad(heading));
  b2Body* body = w.CreateBody(&bd);
  b2CircleShape s;
  s.m_radius = static_cast<float>(radius_u);
  b2FixtureDef fd;
  fd.shape = &s;
  fd.density = static_cast<float>(units::kg(p.robot_mass_g) / (pi * radius_u * radius_u));
  fd.friction = static_cast<float>(p.robot_friction);
  fd.restitution = static_cast<float>(p.robot_restitution);
  fd.userData.pointer = static_cast<std::uintptr_t>(tag::robot);
  body->CreateFixture(&fd);
  const std::size_t i = robots.size();
  std::uint64_t sub = seed ^ (0xa5a5a5a5ULL + i * 0x100000001b3ULL);
  robots.push_back(std::make_unique<sim_robot>(*this, i, spec.name, body, splitmix64(sub)));
  robot_index[spec.name] = i;
}

void world::impl::fire(const event_spec& e) {
  fired_event f{e.time_s, e.action, e.target, 0};
  switch (e.action) {
    case event_action::add_robot:
      add_robot(e.robot);
      f.index = robots.size() - 1;
      break;
    case event_action::remove_robot:
    case event_action::break_robot: {
      f.index = robot_index.at(e.target);  // checked by the loader
      auto& r = *robots[f.index];
      if (r.state() == robot_state::removed) break;
      if (e.action == event_action::remove_robot)
        r.remove();
      else
        r.brake();
      break;
    }
    case event_action::add_box:
      add_box(e.box);
      f.index = boxes.size() - 1;
      break;
    case event_action::remove_box: {
      f.index = box_index.at(e.target);
      auto& b = boxes[f.index];
      if (b.body) {
        const b2Vec2 c = b.body->GetPosition();
        b.last = {units::mm(c.x), units::mm(c.y), units::deg(b.body->GetAngle())};
        w.DestroyBody(b.body);  // also destroys its friction joint
        b.body = nullptr;
      }
      break;
    }
  }
  fired.push_back(std::move(f));
}

world::world(const scenario& s, std::uint64_t seed) : impl_(std::make_unique<impl>(s, seed)) {
  auto& m = *impl_;
  m.radius_u = units::len(m.p.robot_diameter_mm / 2);
  m.half_base_u = units::len(m.p.wheel_base_mm / 2);
  m.light_scale = std::sqrt(m.sc.lamp.power_w / 50.0);
  m.build_table();
  m.width_u = units::len(m.sc.arena.width_mm);
  m.height_u = units::len(m.sc.arena.height_mm);
  m.lamp_u.Set(static_cast<float>(units::len(m.sc.lamp.x_mm)), static_cast<float>(units::len(m.sc.lamp.y_mm)));
  const double half = units::rad(m.p.proximity_ray_half_angle_deg);
  for (std::size_t k = 0; k < 8; ++k) {
    const auto& src = khepera_sensors[k];
    auto& mt = m.mounts[k];
    mt.pos.Set(static_cast<float>(units::len(src.x_mm)), static_cast<float>(units::len(src.y_mm)));
    const double a = units::rad(src.dir_deg);
    mt.axis.Set(static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)));
    for (int j = 0; j < 3; ++j) {
      const double aj = a + (j - 1) * half;
      mt.ray[j].Set(static_cast<float>(std::cos(aj)), static_cast<float>(std::sin(aj)));
      mt.ray_cos[j] = std::cos((j - 1) * half);
    }
  }
  // Random poses keep clear of the fixed ones, whatever the file order.
  auto reserve = [&](const auto& spec, double half) {
    if (spec.x_mm && spec.y_mm) m.reserved.push_back({*spec.x_mm, *spec.y_mm, half});
  };
  for (auto& b : m.sc.boxes)
    reserve(b, b.kind == box_kind::heavy ? 0.5 * std::hypot(m.p.heavy_box_size_x_mm, m.p.heavy_box_size_y_mm)
                                         : 0.5 * std::hypot(m.p.light_box_size_x_mm, m.p.light_box_size_y_mm));
  for (auto& r : m.sc.robots) reserve(r, m.p.robot_diameter_mm / 2);
  for (auto& b : m.sc.boxes) m.add_box(b);
  for (auto& r : m.sc.robots) m.add_robot(r);
  m.reserved.clear();
}

world::~world() = default;

void world::step() {
  auto& m = *impl_;
  m.fired.clear();
  const double now = m.time_s();
  while (m.next_event < m.sc.events.size() && m.sc.events[m.next_event].time_s <= now + 1e-9)
    m.fire(m.sc.events[m.next_event++]);
  // Fast robots get finer steps: a body moving more than max_substep_travel_mm in one
  // substep sinks that deep into what it hits before the contact is seen (no continuous
  // collision). Slow cycles keep the cheap default.
  int n = m.p.substeps;
  if (m.p.max_substep_travel_mm > 0) {
    double vmax = 0;
    for (auto& r : m.robots) vmax = std::max(vmax, r->top_speed_mm_s());
    const double need = std::ceil(vmax * m.p.control_cycle_s / m.p.max_substep_travel_mm - 1e-9);
    n = std::max(n, static_cast<int>(std::min(need, 1000.0)));
  }
  const double dt = m.p.control_cycle_s / n;
  box2d_clock_mute mute;  // Box2D's step profile is never read: skip its clock reads
  for (auto& r : m.robots) r->drift_wheels();
  for (int k = 0; k < n; ++k) {
    for (auto& r : m.robots) r->apply_drive(dt);
    m.w.Step(static_cast<float>(dt), m.p.velocity_iterations, m.p.position_iterations);
    for (auto& r : m.robots) r->count_encoders(dt);
  }
  ++m.cycle;
}

double world::time_s() const { return impl_->time_s(); }
double world::cycle_s() const { return impl_->p.control_cycle_s; }
bool world::time_up() const { return impl_->time_s() >= impl_->sc.time_limit_s - 1e-9; }
std::size_t world::robot_count() const { return impl_->robots.size(); }
sbs::robot& world::robot(std::size_t i) { return *impl_->robots.at(i); }
const std::string& world::robot_name(std::size_t i) const { return impl_->robots.at(i)->name(); }
robot_state world::state(std::size_t i) const { return impl_->robots.at(i)->state(); }
pose world::robot_pose(std::size_t i) const { return impl_->robots.at(i)->current_pose(); }
std::array<double, 2> world::wheel_command(std::size_t i) const { return impl_->robots.at(i)->command(); }
std::size_t world::box_count() const { return impl_->boxes.size(); }
const std::string& world::box_name(std::size_t j) const { return impl_->boxes.at(j).name; }
box_kind world::kind(std::size_t j) const { return impl_->boxes.at(j).kind; }
bool world::box_present(std::size_t j) const { return impl_->boxes.at(j).body != nullptr; }

pose world::box_pose(std::size_t j) const {
  auto& b = impl_->boxes.at(j);
  if (!b.body) return b.last;
  const b2Vec2 c = b.body->GetPosition();
  return {units::mm(c.x), units::mm(c.y), units::deg(b.body->GetAngle())};
}

std::array<double, 2> world::box_size_mm(std::size_t j) const {
  auto& b = impl_->boxes.at(j);
  return {b.size_x_mm, b.size_y_mm};
}

bool world::box_at_goal(std::size_t j) const {
  auto& b = impl_->boxes.at(j);
  if (!b.body) return false;
  const auto* s = static_cast<const b2PolygonShape*>(b.body->GetFixtureList()->GetShape());
  const b2Transform& xf = b.body->GetTransform();
  double xmax = -1e300;
  for (int i = 0; i < s->m_count; ++i) xmax = std::max(xmax, static_cast<double>(b2Mul(xf, s->m_vertices[i]).x));
  // Box2D keeps bodies a polygon radius (0.1 mm) plus slop apart: allow that too.
  return units::mm(xmax) >= impl_->sc.arena.width_mm - impl_->p.goal_tolerance_mm -
                                 units::mm(b2_polygonRadius + b2_linearSlop);
}

bool world::all_boxes_at_goal() const {
  bool any = false;
  for (std::size_t j = 0; j < impl_->boxes.size(); ++j) {
    if (!box_present(j)) continue;
    any = true;
    if (!box_at_goal(j)) return false;
  }
  return any;
}

const std::vector<fired_event>& world::events() const { return impl_->fired; }

std::uint64_t world::state_hash() const {
  auto& m = *impl_;
  std::uint64_t h = 0xcbf29ce484222325ULL;
  mix(h, static_cast<std::uint64_t>(m.cycle));
  mix(h, m.placement_rng.state_word());
  for (auto& r : m.robots) r->hash(h);
  for (auto& b : m.boxes) {
    mix(h, static_cast<std::uint64_t>(b.body != nullptr));
    if (!b.body) continue;
    const b2Vec2 c = b.body->GetPosition(), v = b.body->GetLinearVelocity();
    mix(h, static_cast<double>(c.x));
    mix(h, static_cast<double>(c.y));
    mix(h, static_cast<double>(b.body->GetAngle()));
    mix(h, static_cast<double>(v.x));
    mix(h, static_cast<double>(v.y));
    mix(h, static_cast<double>(b.body->GetAngularVelocity()));
  }
  return h;
}

const scenario& world::scene() const { return impl_->sc; }

}  // namespace sbs::sim
