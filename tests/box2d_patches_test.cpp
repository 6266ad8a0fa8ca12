// The patched Box2D's own behaviour (third_party/box2d/patches): a friction joint's caps along
// and across its body's heading, the broad-phase margin as a setting, the profiling clock's
// off switch, the impulse and transform setters, the grid pair search that files the tree's
// pairs in the tree's order, the solve from the awake bodies, and the islands solved on a task
// runner's threads.
#include <box2d/box2d.h>
#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <thread>
#include <utility>
#include <vector>

namespace {

/// A kinematic body A moving at `va` and a dynamic disc B (1 unit radius, density 1) at the
/// origin facing `heading_rad`, joined at their centres by a friction joint with no torque.
struct wheel_rig {
  b2World world{b2Vec2(0, 0)};
  b2Body* a = nullptr;
  b2Body* b = nullptr;
  b2FrictionJoint* joint = nullptr;
  wheel_rig(b2Vec2 va, float heading_rad, float max_force, float lateral_max_force) {
    b2BodyDef bd;
    bd.type = b2_kinematicBody;
    a = world.CreateBody(&bd);
    a->SetLinearVelocity(va);
    bd.type = b2_dynamicBody;
    bd.angle = heading_rad;
    b = world.CreateBody(&bd);
    b2CircleShape disc;
    disc.m_radius = 1;
    b->CreateFixture(&disc, 1.0f);
    b2FrictionJointDef jd;
    jd.bodyA = a;
    jd.bodyB = b;
    jd.maxForce = max_force;
    jd.maxTorque = 0;
    jd.lateralMaxForce = lateral_max_force;
    joint = static_cast<b2FrictionJoint*>(world.CreateJoint(&jd));
  }
};

constexpr float h = 0.1f;  // s

}  // namespace

TEST_CASE("a friction joint with lateralMaxForce caps its force across body B's heading apart") {
  const float pi = 3.14159265f;
  for (const float heading : {0.0f, 0.5f * pi, 0.3f}) {
    CAPTURE(heading);
    const b2Vec2 across(-std::sin(heading), std::cos(heading)), along(std::cos(heading), std::sin(heading));
    {
      // Driven across the heading: the joint holds with at most lateralMaxForce, so the disc
      // (mass pi) gains h x 1 N / pi of speed across, however strong the push along may be.
      wheel_rig r(across, heading, 100, 1);
      CHECK(r.joint->GetLateralMaxForce() == 1);
      r.world.Step(h, 8, 3);
      const b2Vec2 f = r.joint->GetReactionForce(1 / h);
      CHECK(b2Dot(f, across) == doctest::Approx(1).epsilon(1e-5));
      CHECK(std::abs(b2Dot(f, along)) < 1e-4);
      CHECK(b2Dot(r.b->GetLinearVelocity(), across) == doctest::Approx(h / r.b->GetMass()).epsilon(1e-5));
    }
    {
      // Driven along it: maxForce (100 N) is enough to follow at once.
      wheel_rig r(along, heading, 100, 1);
      r.world.Step(h, 8, 3);
      CHECK(b2Dot(r.b->GetLinearVelocity(), along) == doctest::Approx(1).epsilon(1e-4));
    }
    {
      // Box2D's friction joint (lateralMaxForce negative, the default): one cap on the
      // force's length, so the disc follows across too.
      wheel_rig r(across, heading, 100, -1);
      r.world.Step(h, 8, 3);
      CHECK(b2Dot(r.b->GetLinearVelocity(), across) == doctest::Approx(1).epsilon(1e-4));
    }
  }
  b2FrictionJointDef def;
  CHECK(def.lateralMaxForce < 0);
}

TEST_CASE("SetLinearImpulse and SetAngularImpulse set the impulses the joint reports") {
  wheel_rig r(b2Vec2(0, 0), 0, 100, 1);
  r.joint->SetLinearImpulse(b2Vec2(0.25f, -0.5f));
  r.joint->SetAngularImpulse(0.125f);
  CHECK(r.joint->GetLinearImpulse() == b2Vec2(0.25f, -0.5f));
  CHECK(r.joint->GetAngularImpulse() == 0.125f);
  CHECK(r.joint->GetReactionForce(10) == b2Vec2(2.5f, -5.0f));
  CHECK(r.joint->GetReactionTorque(10) == 1.25f);
}

TEST_CASE("SetTransform from a transform places a body as SetTransform from its angle does") {
  b2World world(b2Vec2(0, 0));
  b2BodyDef bd;
  bd.type = b2_dynamicBody;
  b2Body* from = world.CreateBody(&bd);
  b2Body* by_angle = world.CreateBody(&bd);
  b2Body* by_transform = world.CreateBody(&bd);
  b2PolygonShape box;
  box.SetAsBox(1, 0.5f, b2Vec2(0.3f, 0.1f), 0.2f);  // off its origin: the rotation matters
  by_angle->CreateFixture(&box, 1);
  by_transform->CreateFixture(&box, 1);
  from->SetTransform(b2Vec2(3.5f, -2.25f), 1.234f);
  by_angle->SetTransform(from->GetPosition(), from->GetAngle());
  by_transform->SetTransform(from->GetTransform(), from->GetAngle());
  const b2Transform x1 = by_angle->GetTransform(), x2 = by_transform->GetTransform();
  CHECK(std::memcmp(&x1, &x2, sizeof x1) == 0);
  CHECK(by_transform->GetAngle() == by_angle->GetAngle());
  CHECK(by_transform->GetWorldCenter() == by_angle->GetWorldCenter());
  const b2AABB a1 = by_angle->GetFixtureList()->GetAABB(0), a2 = by_transform->GetFixtureList()->GetAABB(0);
  CHECK(std::memcmp(&a1, &a2, sizeof a1) == 0);  // the broad-phase re-filed it
}

namespace {
/// Whether the broad-phase files a fixture whose fat AABB overlaps the point `p` (a query
/// reports every fixture whose fat AABB overlaps, touching or not).
bool filed_at(b2World& world, b2Vec2 p) {
  struct any : b2QueryCallback {
    bool found = false;
    bool ReportFixture(b2Fixture*) override { return !(found = true); }
  } cb;
  b2AABB box;
  box.lowerBound = box.upperBound = p;
  world.QueryAABB(&cb, box);
  return cb.found;
}
}  // namespace

TEST_CASE("SetAABBMargin sets the margin of a moved fixture's broad-phase AABB") {
  for (const float margin : {0.1f, 2.0f}) {
    CAPTURE(margin);
    b2World world(b2Vec2(0, 0));
    CHECK(world.GetAABBMargin() == b2_aabbExtension);
    world.SetAABBMargin(margin);
    CHECK(world.GetAABBMargin() == margin);
    b2BodyDef bd;
    bd.type = b2_dynamicBody;
    b2Body* body = world.CreateBody(&bd);
    b2CircleShape disc;
    disc.m_radius = 1;
    body->CreateFixture(&disc, 1);
    // Created with Box2D's margin; moved out of it (0.5 units a step, along x), re-filed
    // with the world's: filed up to the margin above and below the disc, not beyond.
    CHECK(filed_at(world, b2Vec2(0, 1 + 0.9f * b2_aabbExtension)));
    CHECK_FALSE(filed_at(world, b2Vec2(0, 1 + 1.1f * b2_aabbExtension)));
    body->SetLinearVelocity(b2Vec2(30, 0));
    world.Step(1.0f / 60, 8, 3);
    const b2Vec2 c = body->GetPosition();
    CHECK(filed_at(world, c + b2Vec2(0, 1 + 0.9f * margin)));
    CHECK(filed_at(world, c - b2Vec2(0, 1 + 0.9f * margin)));
    CHECK_FALSE(filed_at(world, c + b2Vec2(0, 1 + 1.1f * margin)));
    CHECK_FALSE(filed_at(world, c - b2Vec2(0, 1 + 1.1f * margin)));
  }
}

TEST_CASE("b2Timer reads no clock on a thread whose clock is off, and other threads' still do") {
  REQUIRE(b2Timer::IsClockEnabled());
  b2Timer::SetClockEnabled(false);
  b2Timer off;
  std::this_thread::sleep_for(std::chrono::milliseconds(3));
  CHECK(off.GetMilliseconds() == 0);
  b2World world(b2Vec2(0, -10));
  b2BodyDef bd;
  bd.type = b2_dynamicBody;
  b2CircleShape disc;
  disc.m_radius = 1;
  world.CreateBody(&bd)->CreateFixture(&disc, 1);
  world.Step(h, 8, 3);
  CHECK(world.GetProfile().step == 0);
  float other_thread_ms = 0;
  bool other_thread_on = false;
  std::thread([&] {
    other_thread_on = b2Timer::IsClockEnabled();
    b2Timer on;
    std::this_thread::sleep_for(std::chrono::milliseconds(3));
    other_thread_ms = on.GetMilliseconds();
  }).join();
  CHECK(other_thread_on);
  CHECK(other_thread_ms >= 2.0f);
  b2Timer::SetClockEnabled(true);
  b2Timer on;
  std::this_thread::sleep_for(std::chrono::milliseconds(3));
  CHECK(on.GetMilliseconds() >= 2.0f);
}

namespace {

/// A walled table of `n` discs bouncing about (no gravity, elastic), in a world whose
/// broad-phase searches pairs as `search` says. Each fixture's user data is its index.
struct bouncing_discs {
  b2World world{b2Vec2(0, 0)};
  std::vector<b2Body*> bodies;
  bouncing_discs(int n, b2PairSearch search) {
    world.SetPairSearch(search);
    world.SetAABBMargin(0.5f);
    std::uintptr_t tag = 1;
    b2BodyDef wd;
    b2Body* walls = world.CreateBody(&wd);
    const float w = 100;
    for (const auto& [c, half] : {std::pair{b2Vec2(w / 2, -1), b2Vec2(w / 2 + 2, 1)}, std::pair{b2Vec2(w / 2, w + 1), b2Vec2(w / 2 + 2, 1)},
                                  std::pair{b2Vec2(-1, w / 2), b2Vec2(1, w / 2 + 2)}, std::pair{b2Vec2(w + 1, w / 2), b2Vec2(1, w / 2 + 2)}}) {
      b2PolygonShape wall;
      wall.SetAsBox(half.x, half.y, c, 0);
      b2FixtureDef fd;
      fd.shape = &wall;
      fd.userData.pointer = tag++;
      walls->CreateFixture(&fd);
    }
    std::uint32_t s = 12345;
    auto uniform = [&](float lo, float hi) {
      s = s * 1664525u + 1013904223u;
      return lo + (hi - lo) * static_cast<float>(s >> 8) / static_cast<float>(1u << 24);
    };
    for (int i = 0; i < n; ++i) {
      b2BodyDef bd;
      bd.type = b2_dynamicBody;
      bd.position.Set(uniform(2, w - 2), uniform(2, w - 2));
      bd.linearVelocity.Set(uniform(-20, 20), uniform(-20, 20));
      b2Body* b = world.CreateBody(&bd);
      b2CircleShape disc;
      disc.m_radius = uniform(0.4f, 1.2f);
      b2FixtureDef fd;
      fd.shape = &disc;
      fd.density = 1;
      fd.restitution = 1;
      fd.friction = 0.3f;
      fd.userData.pointer = tag++;
      b->CreateFixture(&fd);
      bodies.push_back(b);
    }
  }
  /// The world's contacts in its list's order, as pairs of fixture tags.
  std::vector<std::pair<std::uintptr_t, std::uintptr_t>> contacts() {
    std::vector<std::pair<std::uintptr_t, std::uintptr_t>> out;
    for (b2Contact* c = world.GetContactList(); c; c = c->GetNext())
      out.emplace_back(c->GetFixtureA()->GetUserData().pointer, c->GetFixtureB()->GetUserData().pointer);
    return out;
  }
};

}  // namespace

TEST_CASE("the grid pair search files the tree's pairs in the tree's order (the same contacts)") {
  // Hundreds of discs at up to 20 units/s among long walls: many moved proxies and new pairs
  // every step. The world's contact list is built in the order the pairs are filed, so the
  // lists (and every body's state) must match step by step.
  bouncing_discs tree(600, b2_pairSearchTree), grid(600, b2_pairSearchGrid), automatic(600, b2_pairSearchAuto);
  CHECK(automatic.world.GetPairSearch() == b2_pairSearchAuto);
  std::size_t most = 0;
  int first_differing = -1;
  for (int step = 0; step < 200 && first_differing < 0; ++step) {
    for (auto* w : {&tree, &grid, &automatic}) w->world.Step(1.0f / 60, 8, 3);
    const auto t = tree.contacts();
    most = std::max(most, t.size());
    if (grid.contacts() != t || automatic.contacts() != t) first_differing = step;
    for (std::size_t i = 0; i < tree.bodies.size() && first_differing < 0; ++i) {
      const b2Transform a = tree.bodies[i]->GetTransform(), b = grid.bodies[i]->GetTransform();
      if (std::memcmp(&a, &b, sizeof a) != 0) first_differing = step;
    }
  }
  CHECK(first_differing == -1);
  CHECK(most > 100);  // the run had contacts to order
}

namespace {

/// Runs the tasks on two threads, each from the far end of its share: any order must give
/// the same numbers.
struct reversing_runner final : b2TaskRunner {
  int calls = 0;
  void ParallelFor(int32 count, void (*task)(void* context, int32 index), void* context) override {
    ++calls;
    std::thread other([&] {
      for (int32 i = count - 1; i >= 0; i -= 2) task(context, i);
    });
    for (int32 i = count - 2; i >= 0; i -= 2) task(context, i);
    other.join();
  }
};

}  // namespace

TEST_CASE("islands solved on a task runner's threads give the same numbers as on one") {
  // The discs among the walls (static, in many islands at once), every other one held by a
  // friction joint to a static ground body (a joint to a body that every such island shares).
  bouncing_discs one(600, b2_pairSearchAuto), many(600, b2_pairSearchAuto);
  for (auto* d : {&one, &many}) {
    b2BodyDef gd;
    b2Body* ground = d->world.CreateBody(&gd);
    for (std::size_t i = 0; i < d->bodies.size(); i += 2) {
      b2FrictionJointDef jd;
      jd.Initialize(ground, d->bodies[i], d->bodies[i]->GetPosition());
      jd.maxForce = 2;
      jd.maxTorque = 1;
      d->world.CreateJoint(&jd);
    }
  }
  reversing_runner runner;
  many.world.SetTaskRunner(&runner);
  CHECK(many.world.GetTaskRunner() == &runner);
  int first_differing = -1;
  for (int step = 0; step < 200 && first_differing < 0; ++step) {
    one.world.Step(1.0f / 60, 8, 3);
    many.world.Step(1.0f / 60, 8, 3);
    for (std::size_t i = 0; i < one.bodies.size() && first_differing < 0; ++i) {
      const b2Body& a = *one.bodies[i];
      const b2Body& b = *many.bodies[i];
      const b2Transform ta = a.GetTransform(), tb = b.GetTransform();
      const b2Vec2 va = a.GetLinearVelocity(), vb = b.GetLinearVelocity();
      const float wa = a.GetAngularVelocity(), wb = b.GetAngularVelocity();
      if (std::memcmp(&ta, &tb, sizeof ta) != 0 || std::memcmp(&va, &vb, sizeof va) != 0 ||
          std::memcmp(&wa, &wb, sizeof wa) != 0 || a.IsAwake() != b.IsAwake())
        first_differing = step;
    }
    if (one.contacts() != many.contacts()) first_differing = step;
  }
  CHECK(first_differing == -1);
  CHECK(runner.calls > 100);  // the islands did go to the runner
}

TEST_CASE("the solve from the awake bodies solves every body woken, created or enabled awake") {
  b2World world(b2Vec2(0, -10));
  b2BodyDef bd;
  bd.type = b2_dynamicBody;
  bd.awake = false;
  b2Body* asleep = world.CreateBody(&bd);
  bd.awake = true;
  bd.position.Set(10, 0);  // apart: no contact wakes one body from another
  b2Body* created = world.CreateBody(&bd);
  bd.position.Set(20, 0);
  b2Body* disabled = world.CreateBody(&bd);
  b2CircleShape disc;
  disc.m_radius = 1;
  for (b2Body* b : {asleep, created, disabled}) b->CreateFixture(&disc, 1.0f);
  disabled->SetEnabled(false);
  world.Step(0.1f, 4, 2);
  CHECK(asleep->GetPosition().y == 0.0f);
  CHECK(created->GetPosition().y < 0.0f);
  CHECK(disabled->GetPosition().y == 0.0f);
  asleep->SetAwake(true);
  disabled->SetEnabled(true);
  const float was = created->GetPosition().y;
  world.Step(0.1f, 4, 2);
  CHECK(asleep->GetPosition().y < 0.0f);
  CHECK(disabled->GetPosition().y < 0.0f);
  CHECK(created->GetPosition().y < was);
  // Put to sleep and destroyed while awake: the next steps neither solve nor touch it.
  asleep->SetAwake(false);
  const float slept = asleep->GetPosition().y;
  world.DestroyBody(created);
  for (int i = 0; i < 3; ++i) world.Step(0.1f, 4, 2);
  CHECK(asleep->GetPosition().y == slept);
  CHECK(disabled->GetPosition().y < 0.0f);
}
