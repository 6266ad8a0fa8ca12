// The Box2D arena: table, walls, boxes with table friction, timed events and stepping. The
// robots are sim/simulated_robot.hpp; Box2D's own behaviour is adjusted by the patches in
// third_party/box2d/patches (cmake/box2d.cmake). Scale and unit conversions: sim/units.hpp.
#include "sim/world_impl.hpp"

#include <tuple>

#include "runtime/angles.hpp"
#include "sim/box2d_step_timer.hpp"
#include "sim/simulated_robot.hpp"

namespace sbs::sim {

// The broad-phase margin of a moved body's AABB (b2World::SetAABBMargin), units: 10 mm. At
// Box2D's 0.1 unit (1 mm here) a moving Khepera was re-filed nearly every substep; 5 mm cost 1%
// more instructions at s3, 20 mm saved 0.4%, 40 mm cost 2%. It decides only which pairs reach
// Box2D's narrow phase, but contacts begin in another order: it is part of every run.
constexpr float aabb_margin_u = static_cast<float>(units::len(10));

void world::impl::build_table() {
  w.SetAABBMargin(aabb_margin_u);
  w.SetContinuousPhysics(false);  // robots are slow and walls thick: no tunnelling
  // Nothing here applies a force or torque (the wheels and the table's friction are joints):
  // Box2D's walk over every body after each step to clear them is skipped.
  w.SetAutoClearForces(false);
  b2BodyDef gd;
  ground = w.CreateBody(&gd);
  scene.walls = w.CreateBody(&gd);  // its own body: joint partners never collide with each other
  const float W = static_cast<float>(units::len(sc.arena.width_mm));
  const float H = static_cast<float>(units::len(sc.arena.height_mm));
  const float t = 10;  // wall thickness, units (10 cm): nothing fast enough to cross it
  auto wall = [&](float cx, float cy, float hx, float hy) {
    b2PolygonShape s;
    s.SetAsBox(hx, hy, b2Vec2(cx, cy), 0);
    b2FixtureDef fd;
    fd.shape = &s;
    fd.friction = static_cast<float>(p.wall_friction);
    fd.userData.pointer = static_cast<std::uintptr_t>(tag::wall);
    scene.walls->CreateFixture(&fd);
  };
  wall(-t / 2, H / 2, t / 2, H / 2 + t);      // left
  wall(W + t / 2, H / 2, t / 2, H / 2 + t);   // right: the goal
  wall(W / 2, -t / 2, W / 2 + t, t / 2);      // bottom
  wall(W / 2, H + t / 2, W / 2 + t, t / 2);   // top
}

void world::impl::place(double half_extent_mm, bool is_box, std::optional<double>& x,
                        std::optional<double>& y, const std::string& what, const std::string& where) {
  if (x && y) return;
  const auto& pl = sc.placement;
  const double lo = pl.wall_clearance_mm + half_extent_mm;
  double xhi = sc.arena.width_mm - lo - (is_box ? std::max(0.0, pl.box_goal_clearance_mm - pl.wall_clearance_mm) : 0);
  // A box never starts at the goal, whatever the clearances (a wide goal_tolerance_mm): its
  // rightmost point (within its half-diagonal) stays 0.5 mm short of the goal line.
  if (is_box) xhi = std::min(xhi, sim::goal_line_mm(sc) - half_extent_mm - 0.5);
  const double yhi = sc.arena.height_mm - lo;
  if (xhi < lo || yhi < lo)
    throw scenario_error(fmt::format("{}: no room on the table for {}", where, what));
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
    if (placing_grid) {
      // The same test, against the bodies in the cells within reach only.
      const double reach = half_extent_mm + placed_half_max + pl.clearance_mm;
      const long x0 = static_cast<long>(std::floor((cx - reach) / placed_cell_mm));
      const long x1 = static_cast<long>(std::floor((cx + reach) / placed_cell_mm));
      const long y0 = static_cast<long>(std::floor((cy - reach) / placed_cell_mm));
      const long y1 = static_cast<long>(std::floor((cy + reach) / placed_cell_mm));
      for (long gy = y0; gy <= y1 && ok; ++gy)
        for (long gx = x0; gx <= x1 && ok; ++gx) {
          auto it = placed_cells.find({gx, gy});
          if (it == placed_cells.end()) continue;
          for (auto& q : it->second) {
            const double need = half_extent_mm + q.half + pl.clearance_mm;
            const double dx = q.x - cx, dy = q.y - cy;
            if (!(dx * dx + dy * dy >= need * need)) {
              ok = false;
              break;
            }
          }
        }
    } else {
      for (auto& r : robots)
        if (ok && r->body() && !clear(r->body()->GetPosition(), r->model().m.body_radius_mm())) ok = false;
      for (auto& b : boxes)
        if (ok && b.body && !clear(b.body->GetPosition(), 0.5 * std::hypot(b.size_x_mm, b.size_y_mm))) ok = false;
    }
    if (ok) {
      x = cx;
      y = cy;
      return;
    }
  }
  throw scenario_error(fmt::format("{}: could not place {} with the clearances after {} tries", where, what,
                                   pl.max_attempts));
}

void world::impl::note_placed(b2Body* b, double half_mm) {
  if (!placing_grid) return;
  // The position as place() reads it (units::mm of the body's float position).
  const b2Vec2 c = b->GetPosition();
  const double x = units::mm(c.x), y = units::mm(c.y);
  placed_cells[{static_cast<long>(std::floor(x / placed_cell_mm)), static_cast<long>(std::floor(y / placed_cell_mm))}]
      .push_back({x, y, half_mm});
}

namespace {
/// Mean distance from a box's centre of the points of its rim, mm: a box of boards rests on its
/// rim, so its table friction's torque is mu * m * g times this (40.2 mm for 70 x 70 mm, 73.0
/// for 90 x 170). Each side at distance c, half-length l: the integral of sqrt(x^2 + c^2).
double rim_mean_distance_mm(double size_x_mm, double size_y_mm) {
  const auto side = [](double l, double c) { return l * std::hypot(l, c) + c * c * std::asinh(l / c); };
  const double a = size_x_mm / 2, b = size_y_mm / 2;
  return (2 * side(a, b) + 2 * side(b, a)) / (4 * (a + b));
}
}  // namespace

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
  // Table friction: Coulomb-like, max force mu*m*g and the torque of that force on the rim.
  b2FrictionJointDef jd;
  jd.bodyA = ground;
  jd.bodyB = body;
  jd.localAnchorA = body->GetPosition();
  jd.localAnchorB.SetZero();
  const double fmax = units::force(p.box_table_friction * mass * p.gravity_m_s2);
  jd.maxForce = static_cast<float>(fmax);
  jd.maxTorque = static_cast<float>(fmax * units::len(rim_mean_distance_mm(b.size_x_mm, b.size_y_mm)));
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
  place(0.5 * std::hypot(b.size_x_mm, b.size_y_mm), true, x, y, "box '" + spec.name + "'", where(spec));
  b.body = make_box_body(b, *x, *y, spec.angle_deg.value_or(0));
  note_placed(b.body, 0.5 * std::hypot(b.size_x_mm, b.size_y_mm));
  box_index[b.name] = boxes.size();
  boxes.push_back(std::move(b));
}

void world::impl::replace_boxes_at_goal() {
  for (auto& b : boxes) {
    if (!b.body || !at_goal(b)) continue;
    std::optional<double> x, y;
    try {
      place(0.5 * std::hypot(b.size_x_mm, b.size_y_mm), true, x, y, "box '" + b.name + "'", sc.path.empty() ? sc.name : sc.path);
    } catch (const scenario_error&) {
      continue;  // no room now (robots crowd the table): it stays at the goal, tried next cycle
    }
    w.DestroyBody(b.body);  // also destroys its friction joint
    b.body = make_box_body(b, *x, *y, 0);
    ++boxes_replaced;
  }
}

void world::impl::add_robot(const robot_spec& spec) {
  const sim_model& model = *model_by_name.at(spec.model);
  std::optional<double> x = spec.x_mm, y = spec.y_mm;
  place(model.m.body_radius_mm(), false, x, y, "robot '" + spec.name + "'", where(spec));
  const double heading = spec.heading_deg ? *spec.heading_deg : placement_rng.uniform(-180, 180);
  b2BodyDef bd;
  bd.type = b2_dynamicBody;
  bd.position.Set(static_cast<float>(units::len(*x)), static_cast<float>(units::len(*y)));
  bd.angle = static_cast<float>(units::rad(heading));
  b2Body* body = w.CreateBody(&bd);
  b2CircleShape s;
  s.m_radius = static_cast<float>(model.radius_u);
  b2FixtureDef fd;
  fd.shape = &s;
  fd.density = static_cast<float>(units::kg(model.m.body_mass_g) / (pi * model.radius_u * model.radius_u));
  fd.friction = static_cast<float>(p.robot_friction);
  fd.restitution = static_cast<float>(p.robot_restitution);
  fd.userData.pointer = static_cast<std::uintptr_t>(tag::robot);
  body->CreateFixture(&fd);
  note_placed(body, model.m.body_radius_mm());
  const std::size_t i = robots.size();
  std::uint64_t sub = seed ^ (0xa5a5a5a5ULL + i * fnv_prime);
  robots.push_back(std::make_unique<simulated_robot>(scene, model, i, spec.name, body, splitmix64(sub)));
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
        r.break_down();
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
        b.last = {units::mm(c.x), units::mm(c.y), normalize_deg(units::deg(b.body->GetAngle()))};
        w.DestroyBody(b.body);  // also destroys its friction joint
        b.body = nullptr;
      }
      break;
    }
  }
  fired.push_back(std::move(f));
  scene.grid_cycle = -1;  // the sensing grid holds this cycle's bodies: an event adds or destroys one
}

world::world(const scenario& s, std::uint64_t seed) : impl_(std::make_unique<impl>(s, seed)) {
  auto& m = *impl_;
  // The scenario's own model with its [physics] keys, then the others robots name.
  const double half = units::rad(m.p.proximity_ray_half_angle_deg);
  m.models.emplace_back(m.p.robot, half);
  m.model_by_name[""] = &m.models.front();
  for (const auto& [name, model] : m.sc.models) m.model_by_name[name] = &m.models.emplace_back(model, half);
  double read_reach_max_u = 0;
  for (const auto& sm : m.models) {
    m.scene.radius_max_u = std::max(m.scene.radius_max_u, sm.radius_u);
    read_reach_max_u = std::max(read_reach_max_u, sm.read_reach_u);
    if (std::abs(sm.m.control_cycle_s - m.p.robot.control_cycle_s) > 1e-9)
      throw scenario_error(fmt::format("{}: robot model '{}' has a {} s control cycle, the scenario {} s: one world, one cycle",
                                       m.sc.path.empty() ? m.sc.name : m.sc.path, sm.m.name, sm.m.control_cycle_s,
                                       m.p.robot.control_cycle_s));
  }
  m.scene.grid_cell_u = read_reach_max_u + units::len(std::max(0.5 * std::hypot(m.p.heavy_box_size_x_mm, m.p.heavy_box_size_y_mm),
                                                                0.5 * std::hypot(m.p.light_box_size_x_mm, m.p.light_box_size_y_mm)));
  m.scene.light_scale = std::sqrt(m.sc.lamp.power_w / 50.0);
  m.scene.wheel_drift_a = m.p.wheel_speed_noise_time_s > 0
                        ? std::exp(-m.p.robot.control_cycle_s / m.p.wheel_speed_noise_time_s) : 0.0;
  m.scene.wheel_drift_k = std::sqrt(1 - m.scene.wheel_drift_a * m.scene.wheel_drift_a) * m.p.wheel_speed_noise_relative;
  m.steps_per_cycle = m.p.steps_per_cycle();
  m.box2d_step_s = m.p.robot.control_cycle_s / m.steps_per_cycle;
  const double tau = m.p.wheel_response_time_s;
  m.solved_substeps = m.p.solved_substeps();
  const auto lag = [tau](double h) {
    const double end = tau > 0 ? std::exp(-h / tau) : 0.0;
    return std::pair{end, tau > 0 ? tau * (1 - end) / h : 0.0};
  };
  std::tie(m.step_lag_end, m.step_lag_mean) = lag(m.box2d_step_s);
  std::tie(m.sub_lag_end, m.sub_lag_mean) = lag(m.box2d_step_s / m.solved_substeps);
  m.scene.lag_end = m.step_lag_end;
  m.scene.lag_mean = m.step_lag_mean;
  m.build_table();
  m.scene.width_u = units::len(m.sc.arena.width_mm);
  m.scene.height_u = units::len(m.sc.arena.height_mm);
  m.scene.lamp_x_u = units::len(m.sc.lamp.x_mm);
  m.scene.lamp_y_u = units::len(m.sc.lamp.y_mm);
  m.scene.lamp_u.Set(static_cast<float>(m.scene.lamp_x_u), static_cast<float>(m.scene.lamp_y_u));
  // Random poses keep clear of the fixed ones, whatever the file order.
  auto reserve = [&](const auto& spec, double half) {
    if (spec.x_mm && spec.y_mm) m.reserved.push_back({*spec.x_mm, *spec.y_mm, half});
  };
  for (auto& b : m.sc.boxes)
    reserve(b, b.kind == box_kind::heavy ? 0.5 * std::hypot(m.p.heavy_box_size_x_mm, m.p.heavy_box_size_y_mm)
                                         : 0.5 * std::hypot(m.p.light_box_size_x_mm, m.p.light_box_size_y_mm));
  for (auto& r : m.sc.robots) reserve(r, m.model_by_name.at(r.model)->m.body_radius_mm());
  // Many bodies: place() looks up its neighbours in cells (the same test, the same draws).
  m.placing_grid = m.sc.boxes.size() + m.sc.robots.size() > 64;
  m.placed_half_max = std::max({units::mm(m.scene.radius_max_u), 0.5 * std::hypot(m.p.heavy_box_size_x_mm, m.p.heavy_box_size_y_mm),
                                0.5 * std::hypot(m.p.light_box_size_x_mm, m.p.light_box_size_y_mm)});
  m.placed_cell_mm = 2 * m.placed_half_max + m.sc.placement.clearance_mm;
  for (auto& b : m.sc.boxes) m.add_box(b);
  for (auto& r : m.sc.robots) m.add_robot(r);
  m.reserved.clear();
  m.placing_grid = false;
  m.placed_cells.clear();
}

world::~world() = default;

void world::step() {
  auto& m = *impl_;
  m.fired.clear();
  const double now = m.time_s();
  while (m.next_event < m.sc.events.size() && m.sc.events[m.next_event].time_s <= now + 1e-9)
    m.fire(m.sc.events[m.next_event++]);
  const double dt = m.box2d_step_s;
  box2d_clock_off clock_off;  // Box2D's step profile is never read: skip its clock reads
  for (auto& r : m.robots) r->drift_wheels();
  m.start_free_robots();
  // (Each step's drives and encoders stay on this thread: a hand-off each step cost more than
  // they take, at 400 and at 10,000 robots.)
  box2d_step_timer* timer = box2d_step_timer::current();
  if (timer) timer->start_cycle();
  for (int k = 0; k < m.steps_per_cycle; ++k) {
    // A robot in the solver (not free, awake) may touch, meet or push at its motors' cap: the
    // step is cut into sub-steps, each with its own drive and encoder count.
    bool solved = false;
    for (auto& r : m.robots)
      if (!r->free() && r->body() && r->body()->IsAwake()) {
        solved = true;
        break;
      }
    const int n = solved ? m.solved_substeps : 1;
    const double h = dt / n;
    m.scene.lag_end = n > 1 ? m.sub_lag_end : m.step_lag_end;
    m.scene.lag_mean = n > 1 ? m.sub_lag_mean : m.step_lag_mean;
    for (int j = 0; j < n; ++j) {
      for (auto& r : m.robots)
        if (!r->free()) r->drive(h);
      if (timer) timer->start();
      m.w.Step(static_cast<float>(h), m.p.velocity_iterations, m.p.position_iterations);
      if (timer) timer->stop();
      for (auto& r : m.robots)
        if (!r->free()) r->count_encoders(h);
    }
    m.scene.lag_end = m.step_lag_end;  // the free robots' plans read the step's
    m.scene.lag_mean = m.step_lag_mean;
  }
  if (timer) timer->stop_cycle();
  for (auto* r : m.free_now) {
    if (!r->finish_free_cycle()) ++m.free_interrupted;
    r->set_free(false);
  }
  if (m.sc.placement.replace_boxes_at_goal) m.replace_boxes_at_goal();
  ++m.cycle;
}

// The robots that move outside the solver this cycle: nothing touches them now, and nothing
// can reach them before the cycle ends. Every body's speed is bounded by the fastest point of
// the world now or of a robot's wheels this cycle (boxes and robots move only when pushed by
// robots), so a robot is clear when its disc, grown by its own path and that bound's travel,
// meets no other body and no wall. Decided on the poses at the cycle's start, in robot order.
void world::impl::start_free_robots() {
  free_now.clear();
  if (!p.robots_outside_solver) return;
  double v_max = 0;
  for (auto& r : robots) v_max = std::max(v_max, r->speed_bound_u());
  for (auto& b : boxes) {
    if (!b.body) continue;
    const double half = units::len(0.5 * std::hypot(b.size_x_mm, b.size_y_mm));
    v_max = std::max(v_max, b.body->GetLinearVelocity().Length() + std::abs(b.body->GetAngularVelocity()) * half);
  }
  const double others_u = v_max * p.robot.control_cycle_s + units::len(free_margin_mm);
  if (robots.size() + boxes.size() > robot_scene::scan_bodies_max) scene.build_grid();
  // Each robot's choice reads the world at the cycle's start and plans only its own path.
  free_pick.assign(robots.size(), 0);
  for_each_robot([&](std::size_t i) {
    simulated_robot& r = *robots[i];
    b2Body* body = r.body();
    if (!body) return;
    bool touching = false;
    for (b2ContactEdge* e = body->GetContactList(); e && !touching; e = e->next) touching = e->contact->IsTouching();
    if (touching) return;
    // The cheap tests first: the path's length is known without planning it.
    const double travel_u = r.free_cycle_travel_u(steps_per_cycle, box2d_step_s);
    const double reach = travel_u + others_u;
    const double to_wall = travel_u + units::len(free_margin_mm);  // walls stay put
    const b2Vec2 c = body->GetPosition();
    const double radius_u = r.model().radius_u;
    if (c.x - radius_u < to_wall || c.y - radius_u < to_wall || scene.width_u - c.x - radius_u < to_wall ||
        scene.height_u - c.y - radius_u < to_wall)
      return;
    if (!clear_of_bodies(r, reach) || !r.plan_free_cycle(steps_per_cycle, box2d_step_s)) return;
    free_pick[i] = 1;
  });
  for (std::size_t i = 0; i < robots.size(); ++i)
    if (free_pick[i]) free_now.push_back(robots[i].get());
  for (auto* r : free_now) {
    r->set_free(true);
    r->start_free_cycle();
  }
  free_cycles += free_now.size();
}

bool world::impl::clear_of_bodies(const simulated_robot& r, double reach_u) {
  const b2Vec2 c = r.body()->GetPosition();
  const double radius_u = r.model().radius_u;
  // The gap from the robot's disc to a body: a robot's disc, or the box's AABB at the cycle's start.
  auto clear = [&](const b2Fixture* f) {
    if (f->GetBody() == r.body()) return true;
    if (f->GetShape()->GetType() == b2Shape::e_circle) {
      const double d = (f->GetBody()->GetPosition() - c).Length();
      return d - radius_u - f->GetShape()->m_radius >= reach_u;
    }
    const b2AABB& a = f->GetAABB(0);
    const double dx = std::max({0.0, static_cast<double>(a.lowerBound.x - c.x), static_cast<double>(c.x - a.upperBound.x)});
    const double dy = std::max({0.0, static_cast<double>(a.lowerBound.y - c.y), static_cast<double>(c.y - a.upperBound.y)});
    return std::hypot(dx, dy) - radius_u >= reach_u;
  };
  if (robots.size() + boxes.size() <= robot_scene::scan_bodies_max) {
    for (auto& o : robots)
      if (o->body() && !clear(o->body()->GetFixtureList())) return false;
    for (auto& b : boxes)
      if (b.body && !clear(b.body->GetFixtureList())) return false;
    return true;
  }
  return !scene.grid.find_near(c.x, c.y, reach_u + radius_u + scene.grid_pad,
                               [&](const b2Fixture* f) { return !clear(f); });
}

void world::impl::for_each_robot(const std::function<void(std::size_t)>& f) {
  if (parallel && robots.size() >= world::parallel_robots_min) return parallel(robots.size(), f);
  for (std::size_t i = 0; i < robots.size(); ++i) f(i);
}

void world::set_parallel_for(parallel_for run) {
  auto& m = *impl_;
  m.parallel = std::move(run);
#ifdef B2_HAS_TASK_RUNNER
  m.island_solves.run = &m.parallel;
  m.w.SetTaskRunner(m.parallel ? &m.island_solves : nullptr);
#endif
}

std::size_t world::free_robot_cycles() const { return impl_->free_cycles; }
std::size_t world::free_robot_cycles_interrupted() const { return impl_->free_interrupted; }

double world::time_s() const { return impl_->time_s(); }
double world::cycle_s() const { return impl_->p.robot.control_cycle_s; }
bool world::time_up() const { return impl_->time_s() >= impl_->sc.time_limit_s - 1e-9; }
std::size_t world::robot_count() const { return impl_->robots.size(); }
sbs::robot& world::robot(std::size_t i) { return *impl_->robots.at(i); }
void world::prepare_reads() {
  impl_->scene.build_bearings();
  if (impl_->robots.size() + impl_->boxes.size() > robot_scene::scan_bodies_max) impl_->scene.build_grid();
}
const std::string& world::robot_name(std::size_t i) const { return impl_->robots.at(i)->name(); }
robot_state world::state(std::size_t i) const { return impl_->robots.at(i)->state(); }
const robot_model& world::model(std::size_t i) const { return impl_->robots.at(i)->model().m; }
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
  return {units::mm(c.x), units::mm(c.y), normalize_deg(units::deg(b.body->GetAngle()))};
}

std::array<double, 2> world::box_size_mm(std::size_t j) const {
  auto& b = impl_->boxes.at(j);
  return {b.size_x_mm, b.size_y_mm};
}

bool world::box_at_goal(std::size_t j) const {
  auto& b = impl_->boxes.at(j);
  return b.body && impl_->at_goal(b);
}

std::size_t world::boxes_replaced() const { return impl_->boxes_replaced; }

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
  std::uint64_t h = fnv_offset_basis;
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
