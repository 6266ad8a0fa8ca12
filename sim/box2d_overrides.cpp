// The Box2D 2.4.1 members whose definitions here replace the library's, in one file.
//
// Why they take effect: Debian's libbox2d.so is a shared library built with default symbol
// visibility, so its own calls to b2Timer's members (from b2World::Step, b2World::Solve,
// b2Island::Solve), to b2DynamicTree::MoveProxy (from b2BroadPhase::MoveProxy) and to
// b2ContactManager::FindNewContacts (from b2World::Step and b2World::Solve) go through its PLT,
// and its vtables' slots for b2FrictionJoint::SolveVelocityConstraints are bound by symbol,
// and the dynamic linker binds them to the first definition in lookup order: the
// executable's, when it defines them. This object is in every link that has a world (world.cpp
// uses box2d_clock_mute, so the static archive pulls it in). Against a static libbox2d.a, a
// library built with -fvisibility=hidden or -Bsymbolic, or another Box2D version, the library
// would keep calling its own definitions (or the link would fail on duplicates) and the world
// would step with Box2D's margin and clock: still correct physics, but other contact order
// (other runs for the same seed) and slower. tests/sim_robot_model_test.cpp fails then:
// each definition counts its calls (box2d_override_calls) and the test steps a world.
#include "sim/box2d_overrides.hpp"

#include <box2d/b2_body.h>
#include <box2d/b2_broad_phase.h>
#include <box2d/b2_circle_shape.h>
#include <box2d/b2_contact_manager.h>
#include <box2d/b2_dynamic_tree.h>
#include <box2d/b2_friction_joint.h>
#include <box2d/b2_fixture.h>
#include <box2d/b2_time_step.h>
#include <box2d/b2_timer.h>
#include <box2d/b2_world.h>
#include <dlfcn.h>
#include <sys/time.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

#include "sim/units.hpp"

namespace sbs::sim {
namespace {
thread_local int mute_depth = 0;  // experiments step worlds on several threads
thread_local box2d_override_counts counts;
thread_local box2d_pair_search pair_search = box2d_pair_search::automatic;
thread_local int reference_depth = 0;
// The library's own definitions of what the overrides below replace (the next definition
// after this executable's in the dynamic linker's order), for box2d_reference_scope.
using synchronize_fixtures_fn = void (*)(b2Body*);
using init_velocity_fn = void (*)(b2FrictionJoint*, const b2SolverData&);
synchronize_fixtures_fn library_synchronize_fixtures = nullptr;
init_velocity_fn library_init_velocity = nullptr;
}  // namespace
box2d_reference_scope::box2d_reference_scope() {
  library_synchronize_fixtures =
      reinterpret_cast<synchronize_fixtures_fn>(dlsym(RTLD_NEXT, "_ZN6b2Body19SynchronizeFixturesEv"));
  library_init_velocity = reinterpret_cast<init_velocity_fn>(
      dlsym(RTLD_NEXT, "_ZN15b2FrictionJoint23InitVelocityConstraintsERK12b2SolverData"));
  if (!library_synchronize_fixtures || !library_init_velocity)
    throw std::runtime_error("box2d_reference_scope: the Box2D library's own definitions are not found (a static Box2D?)");
  ++reference_depth;
}
box2d_reference_scope::~box2d_reference_scope() { --reference_depth; }
namespace {
thread_local box2d_step_timer* step_timer = nullptr;
}  // namespace
box2d_step_timer::box2d_step_timer() : outer_(step_timer) { step_timer = this; }
box2d_step_timer::~box2d_step_timer() { step_timer = outer_; }
box2d_step_timer* box2d_step_timer::current() { return step_timer; }
box2d_pair_search_scope::box2d_pair_search_scope(box2d_pair_search how) : previous_(pair_search) { pair_search = how; }
box2d_pair_search_scope::~box2d_pair_search_scope() { pair_search = previous_; }
box2d_clock_mute::box2d_clock_mute() { ++mute_depth; }
box2d_clock_mute::~box2d_clock_mute() { --mute_depth; }
box2d_override_counts box2d_override_calls() { return counts; }
namespace {
bool box2d_clock_muted() {
  if (mute_depth == 0) return false;
  ++counts.muted_timer;
  return true;
}
}  // namespace
}  // namespace sbs::sim

// ---- b2Timer ----
// Box2D 2.4.1 profiles every b2World::Step with b2Timer (gettimeofday() about a dozen times a
// step); nothing here reads that profile, and on this machine the clock reads were a third of
// the 4-robot run's time. While muted (the world mutes it around its substeps), Reset stores 0
// and GetMilliseconds returns 0 without reading a clock.

// Box2D's own Linux timer (b2_timer.cpp, 2.4.1), with the clock read skipped while muted.
b2Timer::b2Timer() { Reset(); }

void b2Timer::Reset() {
  if (sbs::sim::box2d_clock_muted()) {
    m_start_sec = 0;
    m_start_usec = 0;
    return;
  }
  timeval t;
  gettimeofday(&t, nullptr);
  m_start_sec = static_cast<unsigned long long>(t.tv_sec);
  m_start_usec = static_cast<unsigned long long>(t.tv_usec);
}

float b2Timer::GetMilliseconds() const {
  if (sbs::sim::box2d_clock_muted()) return 0.0f;
  timeval t;
  gettimeofday(&t, nullptr);
  const double sec = static_cast<double>(t.tv_sec) - static_cast<double>(m_start_sec);
  const double usec = static_cast<double>(t.tv_usec) - static_cast<double>(m_start_usec);
  return static_cast<float>(1000.0 * sec + 0.001 * usec);
}

// ---- b2DynamicTree::MoveProxy ----
// Box2D's broad-phase tree keeps each proxy in a "fat" AABB: the shape's AABB grown by
// b2_aabbExtension, 0.1 unit (1 mm here: Box2D 2.4.1 as packaged is built for 1 unit = 1 m),
// and stretched 4 times the step's displacement ahead. A proxy whose shape leaves its fat AABB
// is removed from the tree and re-inserted, so at 1 mm a moving Khepera was re-filed nearly
// every substep (a third of Box2D's time). This definition replaces the library's (see the top of
// this file) and is Box2D 2.4.1's own with a wider margin, tree_margin_u. The margin only decides which pairs Box2D
// tests in its narrow phase: a wider one tests more pairs that do not touch, but contacts and
// forces come from the exact shapes as before. It files some contacts earlier, so in another
// order, and a run can part from the old one (s3 and swarm-400 in bench_sim_bench kept every
// hash; an hour of 1 m/s random driving did not). A larger scale (1 unit = 1 dm) would widen
// the margin too, but also Box2D's slop and skin, and that changed the pushing (sim/units.hpp).
// Proxies are still created with Box2D's margin; the first move widens them.
namespace {
/// The fat-AABB margin, units: 10 mm (5 mm cost 1% more instructions at s3, 20 mm saved 0.4%,
/// 40 mm cost 2%).
constexpr float tree_margin_u = static_cast<float>(sbs::sim::units::len(10));
}

bool b2DynamicTree::MoveProxy(int32 proxyId, const b2AABB& aabb, const b2Vec2& displacement) {
  ++sbs::sim::counts.move_proxy;
  const b2Vec2 r(tree_margin_u, tree_margin_u);
  b2AABB fat;
  fat.lowerBound = aabb.lowerBound - r;
  fat.upperBound = aabb.upperBound + r;
  // Predict the motion: stretch ahead by b2_aabbMultiplier steps.
  const b2Vec2 d = b2_aabbMultiplier * displacement;
  if (d.x < 0.0f) fat.lowerBound.x += d.x;
  else fat.upperBound.x += d.x;
  if (d.y < 0.0f) fat.lowerBound.y += d.y;
  else fat.upperBound.y += d.y;
  const b2AABB& tree_aabb = m_nodes[proxyId].aabb;
  if (tree_aabb.Contains(aabb)) {
    // Still inside; re-filed only if its node has grown much larger than needed (it moved
    // fast and then slowed down).
    b2AABB huge;
    huge.lowerBound = fat.lowerBound - 4.0f * r;
    huge.upperBound = fat.upperBound + 4.0f * r;
    if (huge.Contains(tree_aabb)) return false;
  }
  RemoveLeaf(proxyId);
  m_nodes[proxyId].aabb = fat;
  InsertLeaf(proxyId);
  m_nodes[proxyId].moved = true;
  return true;
}

// ---- b2ContactManager::FindNewContacts ----
// After every move Box2D 2.4.1 queries its tree with each moved proxy's fat AABB
// (b2BroadPhase::UpdatePairs) and files the pairs in the order the queries return them: the
// moved proxies in buffer order, each query's leaves in the tree's depth-first order (a node's
// child2 before its child1). The four walls are leaves with table-long AABBs, so every node
// above them spans the table and a query walks much of the tree: at 10,000 robots a fifth of
// the run. This definition (called through the PLT from b2World::Step and b2World::Solve, as
// MoveProxy is) files exactly the same pairs in exactly the same order: when many proxies
// moved it numbers the leaves in that depth-first order once, files the leaves' fat AABBs in a
// grid (the few long ones in a list of their own), and answers each query from the cells its
// AABB covers, sorted by that number. A leaf is in a tree query's answer exactly when its own
// AABB overlaps (every node's AABB contains its children's), so the set and order are the
// tree's. Few moves: the library's own query (the header's template, instantiated here).
namespace {
// b2BroadPhase's and b2DynamicTree's private members, through explicit instantiation (which
// may name private members): the broad-phase's state is read and reset exactly as
// UpdatePairs does, and the pairs go through the library's own b2BroadPhase::QueryCallback.
template <typename Tag, typename Tag::type member>
struct private_access {
  friend typename Tag::type get(Tag) { return member; }
};
#define SBS_PRIVATE(tag_name, type_, member_)         \
  struct tag_name {                                   \
    using type = type_;                               \
    friend type get(tag_name);                        \
  };                                                  \
  template struct private_access<tag_name, &member_>;
SBS_PRIVATE(bp_tree, b2DynamicTree b2BroadPhase::*, b2BroadPhase::m_tree)
SBS_PRIVATE(bp_move_buffer, int32* b2BroadPhase::*, b2BroadPhase::m_moveBuffer)
SBS_PRIVATE(bp_move_count, int32 b2BroadPhase::*, b2BroadPhase::m_moveCount)
SBS_PRIVATE(bp_pair_buffer, b2Pair* b2BroadPhase::*, b2BroadPhase::m_pairBuffer)
SBS_PRIVATE(bp_pair_count, int32 b2BroadPhase::*, b2BroadPhase::m_pairCount)
SBS_PRIVATE(bp_query_proxy, int32 b2BroadPhase::*, b2BroadPhase::m_queryProxyId)
SBS_PRIVATE(bp_query_callback, bool (b2BroadPhase::*)(int32), b2BroadPhase::QueryCallback)
SBS_PRIVATE(fj_linear_impulse, b2Vec2 b2FrictionJoint::*, b2FrictionJoint::m_linearImpulse)
SBS_PRIVATE(fj_angular_impulse, float b2FrictionJoint::*, b2FrictionJoint::m_angularImpulse)
SBS_PRIVATE(body_xf, b2Transform b2Body::*, b2Body::m_xf)
SBS_PRIVATE(body_sweep, b2Sweep b2Body::*, b2Body::m_sweep)
SBS_PRIVATE(tree_root, int32 b2DynamicTree::*, b2DynamicTree::m_root)
SBS_PRIVATE(tree_nodes, b2TreeNode* b2DynamicTree::*, b2DynamicTree::m_nodes)
SBS_PRIVATE(tree_capacity, int32 b2DynamicTree::*, b2DynamicTree::m_nodeCapacity)
#undef SBS_PRIVATE

/// Fewer moved proxies than this: the tree's own queries (the grid costs about one pass over
/// the leaves; swarm-400, 10 s, 480 mm cells: 1,226M instructions with the tree only, 1,207M
/// at 16, 1,203M at 32, 1,208M at 64).
constexpr int32 grid_moves_min = 32;
/// Grid cell, units (480 mm; a moving Khepera's fat AABB is about 100 mm). swarm-10k, 3 s,
/// whole process: 10,990M instructions at 160 mm, 10,677M at 240, 10,613M at 320, 10,564M
/// at 480 (the tree's queries alone: 15,771M). A leaf longer than long_leaf_cells cells goes
/// to the list every query tests.
constexpr double grid_cell_u = 48;
constexpr double long_leaf_cells = 4;
constexpr long grid_cells_max = 1L << 20;

struct pair_grid {
  std::vector<int32> stamp;   // by node id: the last query that looked at it
  std::vector<int32> leaves, longs, found, fill;
  std::vector<std::pair<std::uint64_t, int32>> keyed;  // (path from the root, leaf)
  std::vector<int32> start, items;
  std::vector<std::array<int32, 4>> span;  // by leaf index: its cell range
};
thread_local pair_grid scratch;

void grid_update_pairs(b2BroadPhase& bp, b2ContactManager& cm) {
  pair_grid& g = scratch;
  b2DynamicTree& tree = bp.*get(bp_tree{});
  const b2TreeNode* nodes = tree.*get(tree_nodes{});
  const int32 capacity = tree.*get(tree_capacity{});
  const int32 root = tree.*get(tree_root{});
  if (root == b2_nullNode) return bp.UpdatePairs(&cm);
  g.stamp.assign(static_cast<std::size_t>(capacity), -1);
  // The leaves in node order (memory order: one pass over the node array).
  g.leaves.clear();
  for (int32 id = 0; id < capacity; ++id)
    if (nodes[id].height == 0) g.leaves.push_back(id);
  // The grid spans the root's AABB; cell coordinates are clamped, which keeps every
  // overlapping pair in a common cell (the mapping is monotone).
  const b2AABB& all = nodes[root].aabb;
  const double x0 = all.lowerBound.x, y0 = all.lowerBound.y;
  double cell = grid_cell_u;
  const double wx = static_cast<double>(all.upperBound.x) - x0, wy = static_cast<double>(all.upperBound.y) - y0;
  while ((wx / cell + 1) * (wy / cell + 1) > static_cast<double>(grid_cells_max)) cell *= 2;
  const long nx = static_cast<long>(wx / cell) + 1, ny = static_cast<long>(wy / cell) + 1;
  const double inv = 1.0 / cell;
  // Every AABB lies within the root's, so (x - x0) >= 0 and truncation is floor.
  auto cx = [&](float x) { return std::min(static_cast<long>((x - x0) * inv), nx - 1); };
  auto cy = [&](float y) { return std::min(static_cast<long>((y - y0) * inv), ny - 1); };
  g.start.assign(static_cast<std::size_t>(nx * ny) + 1, 0);
  g.longs.clear();
  g.span.resize(g.leaves.size());
  const double long_u = long_leaf_cells * cell;
  for (std::size_t k = 0; k < g.leaves.size(); ++k) {
    const b2AABB& a = nodes[g.leaves[k]].aabb;
    auto& s = g.span[k];
    if (a.upperBound.x - a.lowerBound.x > long_u || a.upperBound.y - a.lowerBound.y > long_u) {
      g.longs.push_back(g.leaves[k]);
      s = {0, -1, 0, -1};
      continue;
    }
    s = {static_cast<int32>(cx(a.lowerBound.x)), static_cast<int32>(cx(a.upperBound.x)),
         static_cast<int32>(cy(a.lowerBound.y)), static_cast<int32>(cy(a.upperBound.y))};
    for (long y = s[2]; y <= s[3]; ++y)
      for (long x = s[0]; x <= s[1]; ++x) ++g.start[static_cast<std::size_t>(y * nx + x) + 1];
  }
  for (std::size_t c = 0; c + 1 < g.start.size(); ++c) g.start[c + 1] += g.start[c];
  g.items.resize(static_cast<std::size_t>(g.start.back()));
  {
    std::vector<int32>& fill = g.fill;
    fill.assign(g.start.begin(), g.start.end() - 1);
    for (std::size_t k = 0; k < g.leaves.size(); ++k) {
      const auto& s = g.span[k];
      for (long y = s[2]; y <= s[3]; ++y)
        for (long x = s[0]; x <= s[1]; ++x)
          g.items[static_cast<std::size_t>(fill[static_cast<std::size_t>(y * nx + x)]++)] = g.leaves[k];
    }
  }

  // UpdatePairs, with each query answered from the grid.
  int32& pair_count = bp.*get(bp_pair_count{});
  int32& query_proxy = bp.*get(bp_query_proxy{});
  int32*& move_buffer = bp.*get(bp_move_buffer{});
  int32& move_count = bp.*get(bp_move_count{});
  const auto callback = get(bp_query_callback{});
  pair_count = 0;
  for (int32 i = 0; i < move_count; ++i) {
    query_proxy = move_buffer[i];
    if (query_proxy == b2BroadPhase::e_nullProxy) continue;
    const b2AABB q = nodes[query_proxy].aabb;
    g.found.clear();
    for (const int32 id : g.longs)
      if (b2TestOverlap(nodes[id].aabb, q)) g.found.push_back(id);
    const long qx0 = cx(q.lowerBound.x), qx1 = cx(q.upperBound.x);
    const long qy0 = cy(q.lowerBound.y), qy1 = cy(q.upperBound.y);
    for (long y = qy0; y <= qy1; ++y)
      for (long x = qx0; x <= qx1; ++x) {
        const std::size_t c = static_cast<std::size_t>(y * nx + x);
        for (int32 k = g.start[c]; k < g.start[c + 1]; ++k) {
          const int32 id = g.items[static_cast<std::size_t>(k)];
          int32& st = g.stamp[static_cast<std::size_t>(id)];
          if (st == i) continue;
          st = i;
          // QueryCallback files nothing for the proxy itself nor for a moved one with a
          // larger id (that pair comes from the other's query): left out before the sort.
          if (id == query_proxy || (id > query_proxy && tree.WasMoved(id))) continue;
          if (b2TestOverlap(nodes[id].aabb, q)) g.found.push_back(id);
        }
      }
    bool too_deep = false;
    if (g.found.size() > 1) {
      // The tree's depth-first order: each leaf's path from the root as bits (child2 = 0,
      // it is visited first), most significant first; distinct leaves differ in some bit.
      g.keyed.clear();
      for (const int32 id : g.found) {
        std::uint64_t path = 0;
        int depth = 0;
        for (int32 c = id, p = nodes[id].parent; p != b2_nullNode; c = p, p = nodes[p].parent, ++depth)
          path = (path >> 1) | (nodes[p].child1 == c ? std::uint64_t{1} << 63 : 0);
        too_deep = too_deep || depth > 64;
        g.keyed.push_back({path, id});
      }
      if (too_deep) {
        tree.Query(&bp, q);  // a path longer than the key (not seen: the tree is balanced)
        continue;
      }
      std::sort(g.keyed.begin(), g.keyed.end());
      for (std::size_t k = 0; k < g.keyed.size(); ++k) g.found[k] = g.keyed[k].second;
    }
    for (const int32 id : g.found) (bp.*callback)(id);
  }
  b2Pair* pairs = bp.*get(bp_pair_buffer{});
  for (int32 i = 0; i < pair_count; ++i)
    cm.AddPair(tree.GetUserData(pairs[i].proxyIdA), tree.GetUserData(pairs[i].proxyIdB));
  for (int32 i = 0; i < move_count; ++i) {
    const int32 id = move_buffer[i];
    if (id != b2BroadPhase::e_nullProxy) tree.ClearMoved(id);
  }
  move_count = 0;
}
}  // namespace

void sbs::sim::set_friction_joint_impulse(b2FrictionJoint& joint, b2Vec2 linear, float angular) {
  joint.*get(fj_linear_impulse{}) = linear;
  joint.*get(fj_angular_impulse{}) = angular;
}

void sbs::sim::place_drive_body(b2Body& drive, const b2Body& robot) {
  ++counts.place_drive_body;
  if (reference_depth > 0) return drive.SetTransform(robot.GetPosition(), robot.GetAngle());
  b2Transform& xf = drive.*get(body_xf{});
  b2Sweep& sweep = drive.*get(body_sweep{});
  xf = robot.GetTransform();
  sweep.c = b2Mul(xf, sweep.localCenter);
  sweep.a = robot.GetAngle();
  sweep.c0 = sweep.c;
  sweep.a0 = sweep.a;
}

void b2ContactManager::FindNewContacts() {
  ++sbs::sim::counts.find_new_contacts;
  using sbs::sim::box2d_pair_search;
  const box2d_pair_search how = sbs::sim::pair_search;
  if (how == box2d_pair_search::tree ||
      (how == box2d_pair_search::automatic && m_broadPhase.*get(bp_move_count{}) < grid_moves_min)) {
    m_broadPhase.UpdatePairs(this);
    return;
  }
  ++sbs::sim::counts.grid_pair_search;
  grid_update_pairs(m_broadPhase, *this);
}

// ---- b2Body::SynchronizeFixtures ----
// After a step Box2D re-files a moved body's fixtures in the broad-phase by the AABB swept from
// its pose at the step's start to its pose now, and builds the start's transform from its
// angle with a sincosf. A body without fixtures (a robot's drive body) has nothing to file,
// and a body whose fixtures are circles on its origin, which is its centre of mass (a robot),
// has AABBs that do not depend on its rotation: for both the sincosf is skipped. The AABBs,
// the displacements and the calls into the broad-phase are the same as Box2D 2.4.1's.
void b2Body::SynchronizeFixtures() {
  ++sbs::sim::counts.synchronize_fixtures;
  if (sbs::sim::reference_depth > 0) return sbs::sim::library_synchronize_fixtures(this);
  if (m_fixtureList == nullptr) return;
  b2BroadPhase* broad_phase = &m_world->m_contactManager.m_broadPhase;
  if ((m_flags & e_awakeFlag) == 0) {
    for (b2Fixture* f = m_fixtureList; f; f = f->m_next) f->Synchronize(broad_phase, m_xf, m_xf);
    return;
  }
  bool turns_nothing = m_sweep.localCenter.x == 0 && m_sweep.localCenter.y == 0;
  for (const b2Fixture* f = m_fixtureList; f && turns_nothing; f = f->m_next) {
    const b2Shape* shape = f->m_shape;
    turns_nothing = shape->m_type == b2Shape::e_circle && static_cast<const b2CircleShape*>(shape)->m_p.x == 0 &&
                    static_cast<const b2CircleShape*>(shape)->m_p.y == 0;
  }
  b2Transform start;
  if (turns_nothing) {
    start.q = m_xf.q;  // any rotation gives these AABBs; the start's is not needed
    ++sbs::sim::counts.synchronize_unturned;
  } else {
    start.q.Set(m_sweep.a0);
  }
  start.p = m_sweep.c0 - b2Mul(start.q, m_sweep.localCenter);
  for (b2Fixture* f = m_fixtureList; f; f = f->m_next) f->Synchronize(broad_phase, start, m_xf);
}

// ---- b2FrictionJoint::InitVelocityConstraints ----
// Each step, before its velocity iterations, a friction joint takes its anchors to the world
// frame at both bodies' angles, forms its effective masses and applies last step's impulses
// (warm starting). Box2D 2.4.1 computes each body's rotation from its angle with a sincosf;
// the island's angle at this point is the body's own, whose rotation its transform already
// holds (b2Body keeps m_xf.q as the rotation of m_sweep.a), so it is read from there. The
// arithmetic is Catto's, in Box2D's order: the same impulses to the bit (bench_sim_bench
// --hashes).
namespace {
b2Rot rotation_of(const b2Body& body, float angle) {
  if (angle == body.GetAngle()) return body.GetTransform().q;
  ++sbs::sim::counts.friction_init_turned;
  return b2Rot(angle);
}
}  // namespace

void b2FrictionJoint::InitVelocityConstraints(const b2SolverData& data) {
  ++sbs::sim::counts.friction_init;
  if (sbs::sim::reference_depth > 0) return sbs::sim::library_init_velocity(this, data);
  m_indexA = m_bodyA->m_islandIndex;
  m_indexB = m_bodyB->m_islandIndex;
  m_localCenterA = m_bodyA->m_sweep.localCenter;
  m_localCenterB = m_bodyB->m_sweep.localCenter;
  m_invMassA = m_bodyA->m_invMass;
  m_invMassB = m_bodyB->m_invMass;
  m_invIA = m_bodyA->m_invI;
  m_invIB = m_bodyB->m_invI;
  const b2Rot qA = rotation_of(*m_bodyA, data.positions[m_indexA].a);
  const b2Rot qB = rotation_of(*m_bodyB, data.positions[m_indexB].a);
  b2Vec2 vA = data.velocities[m_indexA].v, vB = data.velocities[m_indexB].v;
  float wA = data.velocities[m_indexA].w, wB = data.velocities[m_indexB].w;
  m_rA = b2Mul(qA, m_localAnchorA - m_localCenterA);
  m_rB = b2Mul(qB, m_localAnchorB - m_localCenterB);
  const float mA = m_invMassA, mB = m_invMassB, iA = m_invIA, iB = m_invIB;
  // The point constraint's effective mass: K = (mA + mB) I + iA [rA]x^T [rA]x + iB [rB]x^T [rB]x.
  b2Mat22 k;
  k.ex.x = mA + mB + iA * m_rA.y * m_rA.y + iB * m_rB.y * m_rB.y;
  k.ex.y = -iA * m_rA.x * m_rA.y - iB * m_rB.x * m_rB.y;
  k.ey.x = k.ex.y;
  k.ey.y = mA + mB + iA * m_rA.x * m_rA.x + iB * m_rB.x * m_rB.x;
  m_linearMass = k.GetInverse();
  m_angularMass = iA + iB;
  if (m_angularMass > 0.0f) m_angularMass = 1.0f / m_angularMass;
  if (!data.step.warmStarting) {
    m_linearImpulse.SetZero();
    m_angularImpulse = 0.0f;
  } else {
    m_linearImpulse *= data.step.dtRatio;
    m_angularImpulse *= data.step.dtRatio;
    const b2Vec2 p = m_linearImpulse;
    vA -= mA * p;
    wA -= iA * (b2Cross(m_rA, p) + m_angularImpulse);
    vB += mB * p;
    wB += iB * (b2Cross(m_rB, p) + m_angularImpulse);
  }
  data.velocities[m_indexA].v = vA;
  data.velocities[m_indexA].w = wA;
  data.velocities[m_indexB].v = vB;
  data.velocities[m_indexB].w = wB;
}

// ---- b2FrictionJoint::SolveVelocityConstraints ----
// One sequential-impulse pass of a friction joint (Catto's method, as Box2D solves it): the
// relative angular and linear velocities driven to zero, each accumulated impulse capped at
// step x the joint's torque and force. A wheel (user data: a sbs::sim::wheel_grip) caps its
// linear impulse per axis of body B's heading instead, the motor's push along it and the
// tyre's hold across it (Box2D 2.4.1 has no joint with two caps).
namespace sbs::sim {
namespace {
/// A wheel's accumulated impulse with its two caps: `push_cap` along body B's heading (the
/// motor's push), step h x lateral_max_force across it (the tyre's hold).
inline b2Vec2 wheel_capped(const wheel_grip& wheel, b2Vec2 impulse, float push_cap, float h) {
  const b2Rot& q = wheel.heading;
  const float side_cap = h * wheel.lateral_max_force;
  const float along = b2Clamp(b2Dot(impulse, q.GetXAxis()), -push_cap, push_cap);
  const float side = b2Clamp(b2Dot(impulse, q.GetYAxis()), -side_cap, side_cap);
  return along * q.GetXAxis() + side * q.GetYAxis();
}
}  // namespace
}  // namespace sbs::sim

void b2FrictionJoint::SolveVelocityConstraints(const b2SolverData& data) {
  const auto* wheel = reinterpret_cast<const sbs::sim::wheel_grip*>(GetUserData().pointer);
  if (wheel && m_maxTorque == 0 && m_invMassA == 0 && m_invIA == 0 && sbs::sim::reference_depth == 0) {
    // A wheel: no torque (its angular impulse stays 0) and a kinematic drive body A, whose
    // velocity no impulse changes; only B's is solved (the same numbers as the general case).
    ++sbs::sim::counts.wheel_solve;
    const b2Vec2 vA = data.velocities[m_indexA].v;
    const float wA = data.velocities[m_indexA].w;
    b2Vec2 vB = data.velocities[m_indexB].v;
    float wB = data.velocities[m_indexB].w;
    const float h = data.step.dt;
    const b2Vec2 cdot = vB + b2Cross(wB, m_rB) - vA - b2Cross(wA, m_rA);
    const b2Vec2 before = m_linearImpulse;
    m_linearImpulse += -b2Mul(m_linearMass, cdot);
    m_linearImpulse = sbs::sim::wheel_capped(*wheel, m_linearImpulse, h * m_maxForce, h);
    const b2Vec2 impulse = m_linearImpulse - before;
    vB += m_invMassB * impulse;
    wB += m_invIB * b2Cross(m_rB, impulse);
    data.velocities[m_indexB].v = vB;
    data.velocities[m_indexB].w = wB;
    return;
  }
  b2Vec2 vA = data.velocities[m_indexA].v, vB = data.velocities[m_indexB].v;
  float wA = data.velocities[m_indexA].w, wB = data.velocities[m_indexB].w;
  const float h = data.step.dt;
  {
    const float cdot = wB - wA;
    const float before = m_angularImpulse, cap = h * m_maxTorque;
    m_angularImpulse = b2Clamp(before - m_angularMass * cdot, -cap, cap);
    const float impulse = m_angularImpulse - before;
    wA -= m_invIA * impulse;
    wB += m_invIB * impulse;
  }
  {
    const b2Vec2 cdot = vB + b2Cross(wB, m_rB) - vA - b2Cross(wA, m_rA);
    const b2Vec2 before = m_linearImpulse;
    m_linearImpulse += -b2Mul(m_linearMass, cdot);
    const float cap = h * m_maxForce;
    if (wheel) {
      ++sbs::sim::counts.wheel_solve;
      m_linearImpulse = sbs::sim::wheel_capped(*wheel, m_linearImpulse, cap, h);
    } else if (m_linearImpulse.LengthSquared() > cap * cap) {
      m_linearImpulse.Normalize();
      m_linearImpulse *= cap;
    }
    const b2Vec2 impulse = m_linearImpulse - before;
    vA -= m_invMassA * impulse;
    wA -= m_invIA * b2Cross(m_rA, impulse);
    vB += m_invMassB * impulse;
    wB += m_invIB * b2Cross(m_rB, impulse);
  }
  data.velocities[m_indexA].v = vA;
  data.velocities[m_indexA].w = wA;
  data.velocities[m_indexB].v = vB;
  data.velocities[m_indexB].w = wB;
}
