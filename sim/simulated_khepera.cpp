// The simulated Khepera's drive: wheel servos, lateral grip, encoders, speed drift (see
// sim/simulated_khepera.hpp). Its sensing: sim/simulated_khepera_sensors.cpp.
#include "sim/simulated_khepera.hpp"

#include "runtime/angles.hpp"
#include "sim/world_impl.hpp"

namespace sbs::sim {

simulated_khepera::simulated_khepera(world::impl& w, std::size_t index, std::string name, b2Body* body,
                                     std::uint64_t seed)
    : w_(w), index_(index), name_(std::move(name)), body_(body), noise_(seed),
      wheel_rng_(seed ^ 0x77686565'6c6e6f69ULL) {}

sensor_frame simulated_khepera::read_sensors() {
  if (cache_cycle_ != w_.cycle) {
    compute_frame();
    cache_cycle_ = w_.cycle;
  }
  return frame_;
}

void simulated_khepera::set_wheel_speeds(double left_mm_s, double right_mm_s) {
  if (state_ != robot_state::active) return;
  cmd_[0] = w_.p.robot.quantize(left_mm_s);
  cmd_[1] = w_.p.robot.quantize(right_mm_s);
}

void simulated_khepera::apply_drive(double dt) {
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

void simulated_khepera::cache_drive(double dt) {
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

void simulated_khepera::mark_substep() {
  if (!body_) return;
  mark_pos_ = body_->GetPosition();
  mark_left_ = body_->GetWorldVector(b2Vec2(0, 1));
}

// After b2World::Step: no sideways slip (AS-2). The contact solver resolves a robot
// pressed into a wall at a slant by sliding it along the wall, sideways to its wheels; the
// lateral force of apply_drive, applied before the step, cannot see that within a 50 ms
// substep, so the robot would skid along the wall with its wheels turning. Real wheels
// grip: the sideways part of the substep's motion is taken back (position and velocity),
// except where taking it back would press into what the robot touches, and only as much
// as the wheels' lateral friction can stop in one substep.
void simulated_khepera::hold_lateral(double dt) {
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
    // The normal of b2Contact::GetWorldManifold (Box2D 2.4.1's b2WorldManifold::Initialize,
    // the same float operations), without its points, which are not needed here. It points
    // from fixture A to fixture B: make it point away from the other body.
    const b2Manifold* mf = c->GetManifold();
    const b2Transform& xa = c->GetFixtureA()->GetBody()->GetTransform();
    const b2Transform& xb = c->GetFixtureB()->GetBody()->GetTransform();
    b2Vec2 wn(1.0f, 0.0f);
    if (mf->type == b2Manifold::e_circles) {
      const b2Vec2 pa = b2Mul(xa, mf->localPoint), pb = b2Mul(xb, mf->points[0].localPoint);
      if (b2DistanceSquared(pa, pb) > b2_epsilon * b2_epsilon) {
        wn = pb - pa;
        wn.Normalize();
      }
    } else if (mf->type == b2Manifold::e_faceA) {
      wn = b2Mul(xa.q, mf->localNormal);
    } else {
      wn = -b2Mul(xb.q, mf->localNormal);
    }
    const b2Vec2 n = c->GetFixtureA()->GetBody() == body_ ? -wn : wn;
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

// Once a control cycle: the wheels' speed errors drift (physics.wheel_speed_noise_*).
// Its own stream, so sensor noise is the same with or without it; none drawn at 0.
void simulated_khepera::drift_wheels() {
  const auto& p = w_.p;
  if (p.wheel_speed_noise_relative <= 0) return;
  const double a = w_.wheel_drift_a, k = w_.wheel_drift_k;
  for (auto& e : wheel_err_) e = std::clamp(a * e + k * wheel_rng_.normal(), -0.9, 0.9);
}

// Encoders count the real travel of each wheel's contact point during the substep
// (Box2D moves bodies by the post-solve velocity times dt).
void simulated_khepera::count_encoders(double dt) {
  if (!body_) return;
  const b2Vec2 fwd = body_->GetWorldVector(b2Vec2(1, 0));
  const double vf = b2Dot(body_->GetLinearVelocity(), fwd);
  const double omega = body_->GetAngularVelocity();
  const double per_pulse = units::len(w_.p.robot.mm_per_pulse);
  travel_[0] += (vf - omega * w_.half_base_u) * dt / per_pulse;
  travel_[1] += (vf + omega * w_.half_base_u) * dt / per_pulse;
}

double simulated_khepera::top_speed_mm_s() const {
  if (!body_) return 0;
  const double v = units::mm(body_->GetLinearVelocity().Length()) +
                   units::mm(std::abs(body_->GetAngularVelocity()) * w_.radius_u);
  return std::max({std::abs(cmd_[0]), std::abs(cmd_[1]), v});
}

pose simulated_khepera::current_pose() const {
  if (!body_) return last_;
  const b2Vec2 c = body_->GetPosition();
  return {units::mm(c.x), units::mm(c.y), normalize_deg(units::deg(body_->GetAngle()))};
}

void simulated_khepera::remove() {
  last_ = current_pose();
  state_ = robot_state::removed;
  cmd_ = {0, 0};
  w_.w.DestroyBody(body_);
  body_ = nullptr;
  cache_cycle_ = -1;
}

void simulated_khepera::brake() {
  state_ = robot_state::broken;
  cmd_ = {0, 0};  // the servo keeps its wheels still: it stays as an obstacle
}

void simulated_khepera::hash(std::uint64_t& h) const {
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

std::int32_t simulated_khepera::wrap(double pulses) {
  // Signed 32-bit counter that wraps like the robot's.
  const double f = std::floor(pulses);
  // Within +-2^62 the integer's low 32 bits are fmod's (below); no call.
  if (std::abs(f) < 4.6e18) return static_cast<std::int32_t>(static_cast<std::uint32_t>(static_cast<std::int64_t>(f)));
  const auto i = static_cast<std::int64_t>(std::fmod(f, 4294967296.0));
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(i));
}

}  // namespace sbs::sim
