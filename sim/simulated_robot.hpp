#pragma once
// The simulated robot (a Khepera, an e-puck: whichever its robot model is): a disc on the table
// driven through a force-capped velocity constraint (a b2FrictionJoint to a kinematic "drive"
// body that moves as the wheels command), with no sideways slip below the traction limit, and
// encoders that count the real travel of each wheel's contact point (docs/simulator.md, AS-2). Its
// body, wheel base, speed step and limit, encoder scale and sensor mounts come from its robot
// model (runtime/robot_model.hpp). What it senses is in sim/simulated_robot_sensors.cpp; the world
// (sim/world.cpp) creates it, and calls, every Box2D step: drive, Box2D's step, count_encoders.
// Internal to sim/: it sees the world only through its robot_scene (sim/robot_scene.hpp).
#include <box2d/box2d.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "runtime/robot.hpp"
#include "sim/rng.hpp"
#include "sim/world.hpp"

namespace sbs::sim {

struct sim_model;
struct robot_scene;

/// One simulated robot of any model, an sbs::robot (read_sensors / set_wheel_speeds).
class simulated_robot final : public sbs::robot {
 public:
  /// Drives `body` in `scene`; `seed` seeds its sensor noise and (a derived stream) its
  /// wheel speed drift.
  simulated_robot(robot_scene& scene, const sim_model& model, std::size_t index, std::string name, b2Body* body,
                    std::uint64_t seed);
  ~simulated_robot() override;

  /// The frame of the present cycle; computed once a cycle, on the first read.
  sensor_frame read_sensors() override;
  /// Commands the wheels, mm/s, as the model's robot runs them (saturated, quantized to the
  /// speed step); ignored unless active.
  void set_wheel_speeds(double left_mm_s, double right_mm_s) override;

  /// Before b2World::Step of `dt` s: the wheels' speeds follow their commands (a first-order
  /// lag, in closed form) and the drive body takes their mean over the step.
  void drive(double dt);
  /// After b2World::Step: the encoders count the wheels' contact points' travel in the step.
  void count_encoders(double dt);
  /// Once a control cycle: the wheels' speed errors drift (physics.wheel_speed_noise_*).
  void drift_wheels();

  /// A cycle outside Box2D's solver, for a robot that touches nothing (world.cpp decides):
  /// plans `steps` steps of `dt` s as drive() and Box2D's solve would give them when nothing
  /// but the wheels acts (each step the body takes the drive's velocity, then moves by it).
  /// False when a wheel's push or hold would come near its cap in some step (the solver must
  /// share the force out then) or a step would reach Box2D's travel clamp.
  bool plan_free_cycle(int steps, double dt);
  /// The path length of the cycle plan_free_cycle(steps, dt) would plan, units (how far the
  /// robot may get from where it is), without planning it (no heading: no sine or cosine).
  double free_cycle_travel_u(int steps, double dt) const;
  /// Puts body and drive to sleep: Box2D's steps of this cycle leave them where they are.
  void start_free_cycle();
  /// Moves the robot to the plan's end (pose, velocities, encoders, wheels, the wheel joints'
  /// impulses) and wakes it. False, and nothing applied, when something woke it during the
  /// steps (it was then solved by Box2D from there).
  bool finish_free_cycle();
  /// Moving outside the solver this cycle (between start_free_cycle and finish_free_cycle).
  bool free() const { return free_; }
  void set_free(bool f) { free_ = f; }
  /// The fastest any point of the robot can move this cycle, units/s: its body's speed now,
  /// its wheels' speeds and their targets.
  double speed_bound_u() const;

  pose current_pose() const;
  /// Takes it off the table (its body is destroyed; it reads zeros/dark from now on).
  void remove();
  /// Breaks it (a break_robot event): it stays as an obstacle, wheels held still, commands ignored.
  void break_down();
  /// Mixes its whole state into `h` (world::state_hash).
  void hash(std::uint64_t& h) const;

  const std::string& name() const { return name_; }
  robot_state state() const { return state_; }
  /// Its robot model (body, drive, sensors), as the world precomputed it.
  const sim_model& model() const { return model_; }
  b2Body* body() const { return body_; }
  /// The wheel speeds in force, mm/s [left, right].
  std::array<double, 2> command() const { return cmd_; }

 private:
  /// The kinematic body the drive joint holds the robot to, and the joint (one per robot).
  void make_drive();
  /// One Box2D step of the wheels' speed servo (a first-order lag toward the commands):
  /// `wheel` becomes each wheel's speed after it, `mean` its mean over it, mm/s.
  void lag_step(std::array<double, 2>& wheel, double (&mean)[2]) const;
  /// A signed 32-bit counter that wraps like the robot's.
  static std::int32_t wrap(double pulses);
  void compute_frame();
  void gather_near(double reach_u) const;

  robot_scene& scene_;
  const sim_model& model_;
  std::size_t index_;
  std::string name_;
  b2Body* body_;
  rng noise_;
  rng wheel_rng_;                          ///< wheel speed drift only
  std::array<double, 2> wheel_err_{0, 0};  ///< relative speed error of each wheel
  b2Body* drive_body_ = nullptr;           ///< kinematic, no fixtures: moves as the wheels command
  float lateral_max_force_ = 0;            ///< a wheel joint's cap across the heading (the tyre's hold), units
  robot_state state_ = robot_state::active;
  std::array<double, 2> cmd_{0, 0};
  std::array<double, 2> travel_{0, 0};  ///< pulses, not yet wrapped
  std::array<double, 2> wheel_{0, 0};   ///< each wheel's speed as the PID has it, mm/s
  /// A planned free cycle's end state (plan_free_cycle), Box2D units, s and kg.
  struct free_plan {
    double x = 0, y = 0, angle = 0, vx = 0, vy = 0, omega = 0;
    std::array<double, 2> wheel{0, 0}, travel{0, 0};
    std::array<b2Vec2, 2> impulse;  ///< each wheel joint's last impulse (left, right), world frame
  } plan_;
  bool free_ = false;
  float push_max_force_ = 0;                 ///< a wheel joint's maxForce (the motor's push), units
  std::array<b2FrictionJoint*, 2> wheel_joints_{};  ///< left, right
  pose last_{};
  sensor_frame frame_{};
  std::int64_t cache_cycle_ = -1;
  /// What the proximity rays can hit, gathered once per read from the broad-phase.
  struct near_body {
    b2Transform xf;
    bool disc = false;
    double r = 0;   ///< disc radius, units
    b2Vec2 lo, hi;  ///< rectangle in its body's frame, units
    b2Vec2 centre;  ///< rectangle: its bounding disc's centre, world units (radius r)
  };
  mutable int walls_near_ = 0;           ///< bit set of the walls within sensing reach
  mutable std::vector<near_body> near_;  ///< reused: no allocation per read
  // Per robot, so that robots may be read on several threads (world::prepare_reads).
  mutable std::vector<b2Fixture*> fixtures_;  ///< reused: the broad-phase query's answer
  struct occluder { b2Vec2 c; double r2; };  ///< a disc that may shade the lamp: centre, radius^2 (units)
  std::vector<occluder> occluders_;            ///< reused: this read's light occluder candidates
};

}  // namespace sbs::sim
