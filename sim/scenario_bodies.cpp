// The bodies a scenario places itself: wholly on the table, not in one another, no box already
// at the goal of a static trial. Checked on the final scenario (after includes and --physics),
// so that a run never starts from a world Box2D would have to tear apart at its first step.
#include <box2d/box2d.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/scenario.hpp"
#include "sim/units.hpp"

namespace sbs::sim {
namespace {

/// "FILE:LINE" of a spec's table (the top-level file when it has none).
template <class Spec>
std::string place_of(const Spec& sp, const scenario& s) {
  const std::string& f = !sp.file.empty() ? sp.file : (s.path.empty() ? s.name : s.path);
  return sp.line > 0 ? fmt::format("{}:{}", f, sp.line) : f;
}

/// A box's size, mm, by its kind.
std::pair<double, double> box_size_mm(const scenario& s, box_kind k) {
  const auto& p = s.physics;
  return k == box_kind::heavy ? std::pair{p.heavy_box_size_x_mm, p.heavy_box_size_y_mm}
                              : std::pair{p.light_box_size_x_mm, p.light_box_size_y_mm};
}

/// The body radius of a robot spec: its own model's, or the scenario's ([physics] included).
double robot_radius_mm(const scenario& s, const robot_spec& r) {
  if (r.model.empty()) return s.physics.robot.body_radius_mm();
  auto it = s.models.find(r.model);
  return it != s.models.end() ? it->second.body_radius_mm() : s.physics.robot.body_radius_mm();
}

/// Half extents, mm, along x and y of a size_x by size_y rectangle turned by angle_deg.
std::pair<double, double> half_extents(double size_x, double size_y, double angle_deg) {
  const double a = units::rad(angle_deg), c = std::abs(std::cos(a)), sn = std::abs(std::sin(a));
  return {0.5 * (size_x * c + size_y * sn), 0.5 * (size_x * sn + size_y * c)};
}

/// A body of half extents (ex, ey) at the spec's fixed coordinates lies on the table.
template <class Spec>
void check_on_table(const scenario& s, const Spec& sp, double ex, double ey, const std::string& what,
                    const std::string& flags) {
  constexpr double slop = 1e-9;  // mm: a body touching a wall is on the table
  auto refuse = [&](const char* axis, double at, double half) {
    throw scenario_error(fmt::format("{}: key '{}.{}_mm': position outside the {} x {} mm table{}: {} spans {} = {:g} to "
                                     "{:g} mm",
                                     place_of(sp, s), sp.key, axis, s.arena.width_mm, s.arena.height_mm, flags, what,
                                     axis, at - half, at + half));
  };
  if (sp.x_mm && (*sp.x_mm - ex < -slop || *sp.x_mm + ex > s.arena.width_mm + slop)) refuse("x", *sp.x_mm, ex);
  if (sp.y_mm && (*sp.y_mm - ey < -slop || *sp.y_mm + ey > s.arena.height_mm + slop)) refuse("y", *sp.y_mm, ey);
}

void check_box(const scenario& s, const box_spec& b, const std::string& flags) {
  const auto [sx, sy] = box_size_mm(s, b.kind);
  const double angle = b.angle_deg.value_or(0);
  const auto [ex, ey] = half_extents(sx, sy, angle);
  const std::string what = fmt::format("box '{}' ({}, {:g} x {:g} mm at {:g} deg)", b.name, to_string(b.kind), sx, sy, angle);
  check_on_table(s, b, ex, ey, what, flags);
  if (b.x_mm && !s.placement.replace_boxes_at_goal && *b.x_mm + ex >= goal_line_mm(s))
    throw scenario_error(fmt::format(
        "{}: key '{}.x_mm': {} starts at the goal{}: its right edge at x = {:g} mm is within goal_tolerance_mm = {:g} "
        "mm of the goal wall (x = {:g} mm), so a static trial would be done before a robot moved; place it farther "
        "left, or set placement.replace_boxes_at_goal = true",
        place_of(b, s), b.key, what, flags, *b.x_mm + ex, s.physics.goal_tolerance_mm, s.arena.width_mm));
}

/// A body of fixed pose, as Box2D would make it (float positions, 1 unit = 1 cm).
struct fixed_body {
  b2PolygonShape box;
  b2CircleShape disc;
  bool is_box = false;
  b2Transform at;
  double lo = 0, hi = 0;  ///< x extent, mm
  std::string what, key, place, file;
  int line = 0;
  const b2Shape& shape() const { return is_box ? static_cast<const b2Shape&>(box) : disc; }
};

// Two bodies given fixed poses must not overlap: Box2D would push them apart at the first step
// (a robot thrown 38 mm in one cycle). Touching is allowed: each shape is shrunk by 0.5 mm, so
// only an overlap deeper than 1 mm is refused. Sweep over x, so 10,000 fixed poses stay cheap.
void refuse_overlaps(const scenario& s, const std::string& flags) {
  const float shrink = static_cast<float>(units::len(0.5));
  std::vector<fixed_body> all;
  auto at = [](double x_mm, double y_mm, double deg) {
    b2Transform t;
    t.Set(b2Vec2(static_cast<float>(units::len(x_mm)), static_cast<float>(units::len(y_mm))),
          static_cast<float>(units::rad(deg)));
    return t;
  };
  for (const auto& b : s.boxes) {
    if (!(b.x_mm && b.y_mm)) continue;
    const auto [sx, sy] = box_size_mm(s, b.kind);
    fixed_body f;
    f.is_box = true;
    f.box.SetAsBox(static_cast<float>(units::len(sx / 2)) - shrink, static_cast<float>(units::len(sy / 2)) - shrink);
    f.at = at(*b.x_mm, *b.y_mm, b.angle_deg.value_or(0));
    const double half = 0.5 * std::hypot(sx, sy);
    f.lo = *b.x_mm - half, f.hi = *b.x_mm + half;
    f.what = "box '" + b.name + "'", f.key = b.key, f.place = place_of(b, s), f.file = b.file, f.line = b.line;
    all.push_back(std::move(f));
  }
  for (const auto& r : s.robots) {
    if (!(r.x_mm && r.y_mm)) continue;
    const double r_mm = robot_radius_mm(s, r);
    fixed_body f;
    f.disc.m_radius = static_cast<float>(units::len(r_mm)) - shrink;
    f.at = at(*r.x_mm, *r.y_mm, r.heading_deg.value_or(0));
    f.lo = *r.x_mm - r_mm, f.hi = *r.x_mm + r_mm;
    f.what = "robot '" + r.name + "'", f.key = r.key, f.place = place_of(r, s), f.file = r.file, f.line = r.line;
    all.push_back(std::move(f));
  }
  std::sort(all.begin(), all.end(),
            [](const fixed_body& a, const fixed_body& b) { return a.lo < b.lo || (a.lo == b.lo && a.line < b.line); });
  for (std::size_t i = 0; i < all.size(); ++i)
    for (std::size_t j = i + 1; j < all.size() && all[j].lo <= all[i].hi; ++j)
      if (b2TestOverlap(&all[i].shape(), 0, &all[j].shape(), 0, all[i].at, all[j].at)) {
        const fixed_body& first = all[i].line <= all[j].line ? all[i] : all[j];
        const fixed_body& second = &first == &all[i] ? all[j] : all[i];
        const std::string other = first.file == second.file ? fmt::format("line {}", first.line) : first.place;
        throw scenario_error(fmt::format("{}: key '{}': {} overlaps {} ({}, {}) at their fixed poses{}: move one of them",
                                         second.place, second.key, second.what, first.what, first.key, other, flags));
      }
}

}  // namespace

double goal_line_mm(const scenario& s) {
  return s.arena.width_mm - s.physics.goal_tolerance_mm - units::mm(b2_polygonRadius + b2_linearSlop);
}

void check_bodies(const scenario& s, const std::string& flags) {
  const std::string with = flags.empty() ? "" : " (with " + flags + ")";
  for (const auto& r : s.robots) {
    const double rr = robot_radius_mm(s, r);
    check_on_table(s, r, rr, rr, fmt::format("robot '{}' ({:g} mm across)", r.name, 2 * rr), with);
  }
  for (const auto& b : s.boxes) check_box(s, b, with);
  for (const auto& e : s.events) {
    if (e.action == event_action::add_robot) {
      const double rr = robot_radius_mm(s, e.robot);
      check_on_table(s, e.robot, rr, rr, fmt::format("robot '{}' ({:g} mm across)", e.robot.name, 2 * rr), with);
    } else if (e.action == event_action::add_box) {
      check_box(s, e.box, with);
    }
  }
  refuse_overlaps(s, with);
}

}  // namespace sbs::sim
