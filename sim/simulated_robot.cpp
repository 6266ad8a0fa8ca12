// The simulated robot's drive: the speed PID's response, the drive joint, encoders, speed drift (see
// sim/simulated_robot.hpp). Its sensing: sim/simulated_robot_sensors.cpp.
#include "sim/simulated_robot.hpp"

#include <algorithm>
#include <cmath>

#include "runtime/angles.hpp"
#include "sim/robot_scene.hpp"
#include "sim/sim_model.hpp"
#include "sim/state_hash.hpp"
#include "sim/units.hpp"

namespace sbs::sim {

simulated_robot::simulated_robot(robot_scene& scene, const sim_model& model, std::size_t index, std::string name,
                                     b2Body* body, std::uint64_t seed)
    : scene_(scene), model_(model), index_(index), name_(std::move(name)), body_(body), noise_(seed),
      wheel_rng_(seed ^ 0x77686565'6c6e6f69ULL) {
  make_drive();
}

simulated_robot::~simulated_robot() = default;  // the world destroys every body with itself

// The drive (ARGoS's control body, in Box2D's terms): a kinematic body with no fixtures that
// moves as the wheels command, put on the robot at each step's start, and a friction joint at
// each wheel's contact point that drives that point toward the drive body's velocity there.
// Along the heading the joint pushes with at most the motor's force (so a robot that pushes
// with both wheels cannot also turn with full torque); across it, it holds with what the
// tyre's friction leaves (no sideways slip below it, AS-2; Box2D's friction joint with
// lateralMaxForce caps the two axes apart, third_party/box2d/patches).
// The impulses are capped at step x force, so a stalled push, a slide and the free response do
// not depend on the step: the solver meets the drive and the contacts in one solve.
void simulated_robot::make_drive() {
  b2BodyDef bd;
  bd.type = b2_kinematicBody;
  bd.position = body_->GetPosition();
  bd.angle = body_->GetAngle();
  drive_body_ = scene_.box2d.CreateBody(&bd);
  // The tyre's friction circle (tyre_friction x the wheel's share of the weight) holds the
  // motor's push along the heading and what is left of it across: the most a wheel can push
  // with in any direction is the circle's radius, whatever the two caps share (the corners of
  // the caps' rectangle lie on it).
  const double grip_n = scene_.p.tyre_friction * units::kg(model_.m.body_mass_g) * scene_.p.gravity_m_s2 / 2;
  const double push_n = std::min(model_.m.wheel_force_max_n, grip_n);
  lateral_max_force_ = static_cast<float>(units::force(std::sqrt(grip_n * grip_n - push_n * push_n)));
  push_max_force_ = static_cast<float>(units::force(push_n));
  for (int wheel = 0; wheel < 2; ++wheel) {
    const float side = wheel == 0 ? 1.0f : -1.0f;  // left (+y), right
    b2FrictionJointDef jd;
    jd.bodyA = drive_body_;
    jd.bodyB = body_;
    jd.localAnchorA.Set(0, side * static_cast<float>(model_.half_base_u));  // the wheel's contact point
    jd.localAnchorB = jd.localAnchorA;
    jd.maxForce = static_cast<float>(units::force(push_n));
    jd.maxTorque = 0;
    jd.lateralMaxForce = lateral_max_force_;
    wheel_joints_[wheel] = static_cast<b2FrictionJoint*>(scene_.box2d.CreateJoint(&jd));
  }
}

sensor_frame simulated_robot::read_sensors() {
  if (cache_cycle_ != scene_.cycle) {
    compute_frame();
    cache_cycle_ = scene_.cycle;
  }
  return frame_;
}

void simulated_robot::set_wheel_speeds(double left_mm_s, double right_mm_s) {
  if (state_ != robot_state::active) return;
  cmd_[0] = model_.m.quantize(left_mm_s);
  cmd_[1] = model_.m.quantize(right_mm_s);
}

// Each wheel's speed u follows its command c as du/dt = (c - u) / tau: over a step,
// u1 = c + (u0 - c) a with a = exp(-dt / tau), and the step's mean is c + (u0 - c) k with
// k = tau (1 - a) / dt (robot_scene::lag_*; exact for any dt, the command being constant).
void simulated_robot::lag_step(std::array<double, 2>& wheel, double (&mean)[2]) const {
  const double a = scene_.lag_end, k = scene_.lag_mean;
  for (int i = 0; i < 2; ++i) {
    const double c = cmd_[i] * (1 + wheel_err_[i]);
    mean[i] = c + (wheel[i] - c) * k;
    wheel[i] = c + (wheel[i] - c) * a;
  }
}

void simulated_robot::drive([[maybe_unused]] double dt) {
  if (!body_) return;
  double mean[2];
  lag_step(wheel_, mean);
  // The drive body starts each step on the robot (the wheels' anchors on both coincide).
  drive_body_->SetTransform(body_->GetTransform(), body_->GetAngle());
  const b2Vec2 fwd = body_->GetWorldVector(b2Vec2(1, 0));
  const double v = units::len(0.5 * (mean[0] + mean[1]));
  const double omega = units::len(mean[1] - mean[0]) / (2 * model_.half_base_u);
  drive_body_->SetLinearVelocity(b2Vec2(static_cast<float>(v * fwd.x), static_cast<float>(v * fwd.y)));
  drive_body_->SetAngularVelocity(static_cast<float>(omega));
}

// Once a control cycle: the wheels' speed errors drift (physics.wheel_speed_noise_*).
// Its own stream, so sensor noise is the same with or without it; none drawn at 0.
void simulated_robot::drift_wheels() {
  const auto& p = scene_.p;
  if (p.wheel_speed_noise_relative <= 0) return;
  const double a = scene_.wheel_drift_a, k = scene_.wheel_drift_k;
  for (auto& e : wheel_err_) e = std::clamp(a * e + k * wheel_rng_.normal(), -0.9, 0.9);
}

// Encoders count the real travel of each wheel's contact point during the step
// (Box2D moves bodies by the post-solve velocity times dt).
void simulated_robot::count_encoders(double dt) {
  if (!body_) return;
  const b2Vec2 fwd = body_->GetWorldVector(b2Vec2(1, 0));
  const double vf = b2Dot(body_->GetLinearVelocity(), fwd);
  const double omega = body_->GetAngularVelocity();
  const double per_pulse = units::len(model_.m.mm_per_pulse);
  travel_[0] += (vf - omega * model_.half_base_u) * dt / per_pulse;
  travel_[1] += (vf + omega * model_.half_base_u) * dt / per_pulse;
}

// The wheels' speeds over the steps as plan_free_cycle has them.
double simulated_robot::free_cycle_travel_u(int steps, double dt) const {
  std::array<double, 2> wheel = wheel_;
  double travel_u = 0;
  for (int k = 0; k < steps; ++k) {
    double mean[2];
    lag_step(wheel, mean);
    const double u = units::len(0.5 * (mean[0] + mean[1]));
    travel_u += std::abs(u) * dt;
  }
  return travel_u;
}

// A robot that touches nothing: each step Box2D's solve gives its body the drive body's
// velocity (its two wheel joints' points are met exactly while their impulses stay under their
// caps), then moves it by that velocity (c += h v, a += h w) and the encoders count it. The
// same steps here, in double, without the solver: the wheels' lag as drive() has it, the
// velocity along the heading at the step's start, the encoders as count_encoders() reads them
// (the post-step velocity on the post-step heading). The impulses each wheel would need are
// checked against 90% of its caps, the push along the heading and the hold across it (all of
// the sideways impulse on one wheel: the solver may share it out unevenly).
bool simulated_robot::plan_free_cycle(int steps, double dt) {
  if (!body_) return false;
  const double b = model_.half_base_u;
  const double m = body_->GetMass(), inertia = body_->GetInertia();
  const double push_cap = 0.9 * dt * push_max_force_, side_cap = 0.9 * dt * lateral_max_force_;
  const double max_step_u = 0.75 * b2_maxTranslation;  // Box2D clamps a step's travel there
  const double per_pulse = units::len(model_.m.mm_per_pulse);
  free_plan f;
  const b2Vec2 c0 = body_->GetPosition(), v0 = body_->GetLinearVelocity();
  f.x = c0.x, f.y = c0.y, f.angle = body_->GetAngle();
  f.vx = v0.x, f.vy = v0.y, f.omega = body_->GetAngularVelocity();
  f.wheel = wheel_, f.travel = travel_;
  double fx = std::cos(f.angle), fy = std::sin(f.angle);  // the heading at the step's start
  for (int k = 0; k < steps; ++k) {
    double mean[2];
    lag_step(f.wheel, mean);
    const double u = units::len(0.5 * (mean[0] + mean[1]));
    const double omega = units::len(mean[1] - mean[0]) / (2 * b);
    const double vx = u * fx, vy = u * fy;
    // The impulses that take the body from its velocity to the drive's: along the heading
    // they share the push and the turn; across it, no torque (the wheels sit on that line).
    const double dvx = vx - f.vx, dvy = vy - f.vy;
    const double along = m * (dvx * fx + dvy * fy), side = m * (-dvx * fy + dvy * fx);
    const double turn = inertia * (omega - f.omega) / b;
    const double left = 0.5 * (along - turn), right = 0.5 * (along + turn);
    if (std::abs(left) > push_cap || std::abs(right) > push_cap || std::abs(side) > side_cap) return false;
    if (std::abs(u) * dt > max_step_u) return false;
    f.impulse[0].Set(static_cast<float>(left * fx - 0.5 * side * fy), static_cast<float>(left * fy + 0.5 * side * fx));
    f.impulse[1].Set(static_cast<float>(right * fx - 0.5 * side * fy), static_cast<float>(right * fy + 0.5 * side * fx));
    f.vx = vx, f.vy = vy, f.omega = omega;
    f.x += dt * vx, f.y += dt * vy, f.angle += dt * omega;
    fx = std::cos(f.angle), fy = std::sin(f.angle);  // after the step: the next one's start
    const double vf = vx * fx + vy * fy;
    f.travel[0] += (vf - omega * b) * dt / per_pulse;
    f.travel[1] += (vf + omega * b) * dt / per_pulse;
  }
  plan_ = f;
  return true;
}

void simulated_robot::start_free_cycle() {
  body_->SetAwake(false);
  drive_body_->SetAwake(false);
}

bool simulated_robot::finish_free_cycle() {
  if (body_->IsAwake()) return false;  // a contact began during the steps: Box2D took it over
  const auto& f = plan_;
  body_->SetAwake(true);
  drive_body_->SetAwake(true);
  body_->SetTransform(b2Vec2(static_cast<float>(f.x), static_cast<float>(f.y)), static_cast<float>(f.angle));
  body_->SetLinearVelocity(b2Vec2(static_cast<float>(f.vx), static_cast<float>(f.vy)));
  body_->SetAngularVelocity(static_cast<float>(f.omega));
  drive_body_->SetTransform(body_->GetTransform(), body_->GetAngle());
  wheel_ = f.wheel;
  travel_ = f.travel;
  for (int i = 0; i < 2; ++i) {
    wheel_joints_[i]->SetLinearImpulse(f.impulse[i]);
    wheel_joints_[i]->SetAngularImpulse(0);
  }
  return true;
}

double simulated_robot::speed_bound_u() const {
  if (!body_) return 0;
  double v = 0;
  for (int i = 0; i < 2; ++i)
    v = std::max({v, std::abs(wheel_[i]), std::abs(cmd_[i] * (1 + wheel_err_[i]))});
  const double body = body_->GetLinearVelocity().Length() + std::abs(body_->GetAngularVelocity()) * model_.radius_u;
  return std::max(units::len(v), body);
}

pose simulated_robot::current_pose() const {
  if (!body_) return last_;
  const b2Vec2 c = body_->GetPosition();
  return {units::mm(c.x), units::mm(c.y), normalize_deg(units::deg(body_->GetAngle()))};
}

void simulated_robot::remove() {
  last_ = current_pose();
  state_ = robot_state::removed;
  cmd_ = {0, 0};
  scene_.box2d.DestroyBody(body_);  // also destroys the drive joint
  scene_.box2d.DestroyBody(drive_body_);
  body_ = nullptr;
  drive_body_ = nullptr;
  cache_cycle_ = -1;
}

void simulated_robot::break_down() {
  state_ = robot_state::broken;
  cmd_ = {0, 0};  // the servo keeps its wheels still: it stays as an obstacle
}

void simulated_robot::hash(std::uint64_t& h) const {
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
  mix(h, wheel_[0]);
  mix(h, wheel_[1]);
  mix(h, cmd_[0]);
  mix(h, cmd_[1]);
  mix(h, noise_.state_word());
  mix(h, wheel_err_[0]);
  mix(h, wheel_err_[1]);
  mix(h, wheel_rng_.state_word());
}

std::int32_t simulated_robot::wrap(double pulses) {
  // Signed 32-bit counter that wraps like the robot's.
  const double f = std::floor(pulses);
  // Within +-2^62 the integer's low 32 bits are fmod's (below); no call.
  if (std::abs(f) < 4.6e18) return static_cast<std::int32_t>(static_cast<std::uint32_t>(static_cast<std::int64_t>(f)));
  const auto i = static_cast<std::int64_t>(std::fmod(f, 4294967296.0));
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(i));
}

}  // namespace sbs::sim
