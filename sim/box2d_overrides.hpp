#pragma once
// Definitions of Box2D 2.4.1 members that replace the library's (sim/box2d_overrides.cpp
// says how and why): b2DynamicTree::MoveProxy with a wider broad-phase margin, b2Timer
// that reads no clock while a box2d_clock_mute is alive on the thread, and
// b2ContactManager::FindNewContacts that finds the same pairs in the same order from a grid
// when many proxies moved. All count their calls,
// so a test can see that the library really calls them (box2d_override_calls): with a static
// or differently built Box2D they would be silently bypassed, changing contact order and speed.
#include <box2d/b2_friction_joint.h>
#include <box2d/b2_math.h>

namespace sbs::sim {

/// RAII: mutes Box2D's profiling clock on this thread for the scope (nestable). Outside it,
/// and on other threads, b2Timer is Box2D's own gettimeofday timer.
class box2d_clock_mute {
 public:
  box2d_clock_mute();
  ~box2d_clock_mute();
  box2d_clock_mute(const box2d_clock_mute&) = delete;
  box2d_clock_mute& operator=(const box2d_clock_mute&) = delete;
};

/// A friction joint whose user data points to one of these is a wheel: its linear impulse is
/// capped along body B's heading at step x maxForce (the motor's push) and across it at
/// step x lateral_max_force (the tyre's hold), instead of Box2D's one cap on its length.
struct wheel_grip {
  float lateral_max_force = 0;  ///< Box2D force units (kg cm / s^2)
  /// Body B's rotation at the step's start (its transform's, set by the robot before each
  /// step): the solver's angle does not change during the velocity iterations, so its sine and
  /// cosine are taken once a step instead of once an iteration (the same numbers).
  b2Rot heading;
};

/// Sets a friction joint's accumulated impulses (Box2D units, world frame), which the next
/// step's solve starts from (warm starting): a robot moved outside the solver for a cycle hands
/// back the impulses of its last step. Box2D 2.4.1 has no public setter.
void set_friction_joint_impulse(b2FrictionJoint& joint, b2Vec2 linear, float angular);

/// Puts a drive body (no fixtures) on the robot's pose, as b2Body::SetTransform does with the
/// robot's position and angle, but with the rotation copied from the robot's transform instead
/// of a sincosf of its angle (the same numbers). No broad-phase work: the drive has no
/// fixtures, so it does not set the world's new-contacts flag either.
void place_drive_body(b2Body& drive, const b2Body& robot);

/// RAII: within the scope, on this thread, the overrides that only save work do it Box2D's
/// way: b2Body::SynchronizeFixtures and b2FrictionJoint::InitVelocityConstraints call the
/// library's own definitions (found with dlsym(RTLD_NEXT); throws std::runtime_error when
/// there are none), a wheel's solve takes the general friction joint's path and
/// place_drive_body calls b2Body::SetTransform. For tests: a run must be the same either way.
class box2d_reference_scope {
 public:
  box2d_reference_scope();
  ~box2d_reference_scope();
  box2d_reference_scope(const box2d_reference_scope&) = delete;
  box2d_reference_scope& operator=(const box2d_reference_scope&) = delete;
};

/// RAII: while alive, the worlds stepped on this thread add the wall time of each
/// b2World::Step to it (two clock reads a step: for benchmarks, which say so). Nestable: the
/// innermost counts.
class box2d_step_timer {
 public:
  box2d_step_timer();
  ~box2d_step_timer();
  box2d_step_timer(const box2d_step_timer&) = delete;
  box2d_step_timer& operator=(const box2d_step_timer&) = delete;
  /// Seconds spent in b2World::Step so far.
  double seconds() const { return seconds_; }
  void add(double s) { seconds_ += s; }
  /// This thread's innermost live timer, or null.
  static box2d_step_timer* current();

 private:
  double seconds_ = 0;
  box2d_step_timer* outer_;
};

/// How FindNewContacts searches pairs: from the tree or the grid by the number of moved proxies
/// (automatic), or always one way (for tests: both must give the same pairs in the same order).
enum class box2d_pair_search { automatic, tree, grid };

/// RAII: sets this thread's pair search for the scope, then restores the previous one.
class box2d_pair_search_scope {
 public:
  explicit box2d_pair_search_scope(box2d_pair_search how);
  ~box2d_pair_search_scope();
  box2d_pair_search_scope(const box2d_pair_search_scope&) = delete;
  box2d_pair_search_scope& operator=(const box2d_pair_search_scope&) = delete;

 private:
  box2d_pair_search previous_;
};

/// How often this thread's Box2D called the overriding definitions.
struct box2d_override_counts {
  long move_proxy = 0;   ///< b2DynamicTree::MoveProxy (a body moved in the broad-phase)
  long muted_timer = 0;  ///< b2Timer::Reset / GetMilliseconds under a box2d_clock_mute
  long find_new_contacts = 0;  ///< b2ContactManager::FindNewContacts (the pair search after moves)
  long grid_pair_search = 0;   ///< of those, the ones that searched a grid instead of the tree
  long wheel_solve = 0;        ///< b2FrictionJoint::SolveVelocityConstraints on a wheel (a wheel_grip)
  long friction_init = 0;        ///< b2FrictionJoint::InitVelocityConstraints
  long friction_init_turned = 0;  ///< of those, a body's rotation computed (its angle was not its own)
  long synchronize_fixtures = 0;  ///< b2Body::SynchronizeFixtures (a body re-filed after a step)
  long synchronize_unturned = 0;  ///< of those, a body of centred circles (no rotation computed)
  long place_drive_body = 0;      ///< place_drive_body
};
/// The counts of this thread since it started (each call is one thread-local increment).
box2d_override_counts box2d_override_calls();

}  // namespace sbs::sim
