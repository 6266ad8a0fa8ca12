// What a simulated robot senses: one look-up of the bodies near it per read (all of them on a
// small table, else the world's grid), then analytic rays against the nearby walls, boxes and
// robots (sim/proximity_sensor.hpp), and the lamp through
// everything but robots (sim/light_sensor.hpp). Its drive: sim/simulated_robot.cpp.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "sim/robot_scene.hpp"
#include "sim/sim_model.hpp"
#include "sim/simulated_robot.hpp"
#include "sim/units.hpp"

namespace sbs::sim {

namespace {

using std::numbers::pi;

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

void simulated_robot::gather_near(double reach) const {
  near_.clear();
  fixtures_.clear();
  const b2Vec2 c = body_->GetPosition();
  const float rf = static_cast<float>(reach);
  b2AABB box;
  box.lowerBound = c - b2Vec2(rf, rf);
  box.upperBound = c + b2Vec2(rf, rf);
  if (scene_.robots.size() + scene_.boxes.size() <= robot_scene::scan_bodies_max) {
    // A small table: test every robot and box against the box directly, by its fixture's
    // swept AABB (which holds the shape now); cheaper than the broad-phase tree walk. The rays
    // can only hit shapes inside the box, and they take the nearest hit, so the set's order
    // and the bodies the tree's fatter AABBs add change no reading.
    auto consider = [&](b2Body* b) {
      if (!b || b == body_) return;
      b2Fixture* f = b->GetFixtureList();
      if (f && b2TestOverlap(f->GetAABB(0), box)) fixtures_.push_back(f);
    };
    for (auto& r : scene_.robots) consider(r->body());
    for (auto& b : scene_.boxes) consider(b.body);
  } else {
    // The same test against the robots and boxes whose centres lie within reach + the largest
    // half extent (every fixture whose AABB meets the box), from the cycle's grid; the walls,
    // which the tree query would add, are tested as planes below.
    scene_.build_grid();
    scene_.grid.find_near(c.x, c.y, rf + scene_.grid_pad, [&](b2Fixture* f) {
      if (f->GetBody() != body_ && b2TestOverlap(f->GetAABB(0), box)) fixtures_.push_back(f);
      return false;
    });
  }
  walls_near_ = 0;
  for (b2Fixture* f : fixtures_) {
    if (f->GetBody() == scene_.walls) continue;  // the table's edges: tested as planes below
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
  if (c.x + rf > scene_.width_u) walls_near_ |= 2;
  if (c.y - rf < 0) walls_near_ |= 4;
  if (c.y + rf > scene_.height_u) walls_near_ |= 8;
}

void simulated_robot::compute_frame() {
  const auto& p = scene_.p;
  frame_.time_s = scene_.time_s();
  frame_.encoders = {wrap(travel_[0]), wrap(travel_[1])};
  if (!body_) {  // removed: nothing to sense
    frame_.proximity.fill(0);
    frame_.light.fill(static_cast<int>(std::lround(model_.m.light_dark_reading)));
    return;
  }
  const b2Transform xf = body_->GetTransform();
  constexpr double back_mm = proximity_ray_back_mm;
  const double max_u = model_.ray_max_u;
  gather_near(model_.read_reach_u);
  const double back_u = units::len(back_mm);

  scene_.build_bearings();
  const b2Vec2 lamp = scene_.lamp_u;
  const b2Vec2 c = xf.p;
  const double my_rho = (c - lamp).Length();
  // The candidates that can shade this robot's sensors: not itself, not farther from the lamp.
  auto& occluders = occluders_;
  occluders.clear();
  // Every sensor's segment to the lamp lies within mount_reach_u of the segment c -> lamp, so
  // a robot whose centre is farther than radius + mount_reach_u from it shades none of them.
  const double lx = static_cast<double>(lamp.x) - c.x, ly = static_cast<double>(lamp.y) - c.y;
  const double ll = lx * lx + ly * ly;
  auto consider = [&](const robot_scene::bearing& b) {
    if (b.index == index_ || b.rho > my_rho + b.r) return;
    const double fx = static_cast<double>(b.c.x) - c.x, fy = static_cast<double>(b.c.y) - c.y;
    const double t = ll > 0 ? std::clamp((fx * lx + fy * ly) / ll, 0.0, 1.0) : 0.0;
    const double ex = fx - t * lx, ey = fy - t * ly;
    const double shade = b.r + model_.mount_reach_u + 0.01;
    if (ex * ex + ey * ey < shade * shade) occluders.push_back({b.c, b.r * b.r});
  };
  // The robots of bearings[first, last) whose bearing is within [from, to].
  auto take = [&](std::size_t first, std::size_t last, double from, double to) {
    const auto begin = scene_.bearings.begin() + static_cast<std::ptrdiff_t>(first);
    const auto finish = scene_.bearings.begin() + static_cast<std::ptrdiff_t>(last);
    auto lo = std::lower_bound(begin, finish, from, [](const robot_scene::bearing& b, double v) { return b.phi < v; });
    auto hi = std::upper_bound(lo, finish, to, [](double v, const robot_scene::bearing& b) { return v < b.phi; });
    // Whole blocks of robots all farther from the lamp than consider() admits are skipped.
    const double rho_max = my_rho + scene_.radius_max_u;
    constexpr std::size_t B = robot_scene::bearing_block;
    std::size_t k = static_cast<std::size_t>(lo - scene_.bearings.begin());
    const std::size_t end = static_cast<std::size_t>(hi - scene_.bearings.begin());
    while (k < end) {
      const std::size_t block_end = std::min(end, (k / B + 1) * B);
      if (!(scene_.block_rho_min[k / B] > rho_max))
        for (; k < block_end; ++k) consider(scene_.bearings[k]);
      k = block_end;
    }
  };
  constexpr double inf = std::numeric_limits<double>::infinity();
  // Otherwise robots nearer the lamp whose bearing from it is close to ours: in each tier, the
  // largest angle a robot of it subtends plus our sensors' spread.
  const double my_r = model_.radius_u, r_max = scene_.radius_max_u;
  if (scene_.bearings_all || !(scene_.rho_min > 2 * r_max && my_rho > 1.05 * my_r)) {
    for (const auto& b : scene_.bearings) consider(b);
  } else {
    const double my_phi = std::atan2(c.y - lamp.y, c.x - lamp.x);
    const double spread = std::asin(std::min(1.0, 1.05 * my_r / my_rho));
    for (std::size_t t = 0; t + 1 < scene_.tier_start.size(); ++t) {
      const std::size_t first = scene_.tier_start[t], last = scene_.tier_start[t + 1];
      const double tier_rho = scene_.rho_min * std::exp2(scene_.bearings[first].tier);  // its nearest possible
      if (tier_rho > my_rho + r_max) break;  // it and the tiers after it are farther than us
      const double window = std::asin(std::min(1.0, r_max / tier_rho)) + spread + 1e-6;
      if (window >= pi) {
        for (std::size_t k = first; k < last; ++k) consider(scene_.bearings[k]);
        continue;
      }
      take(first, last, my_phi - window, my_phi + window);
      // Bearings are cut at +-pi (atan2): the part of the window past the cut is at the other
      // end. (The lamp usually stands beyond a wall, so robots on either side of its horizontal
      // line have bearings near +pi and -pi: without this they never shade each other.)
      if (my_phi - window < -pi) take(first, last, my_phi - window + 2 * pi, inf);
      if (my_phi + window > pi) take(first, last, -inf, my_phi + window - 2 * pi);
    }
  }

  for (std::size_t s = 0; s < 8; ++s) {
    const auto& m = model_.mounts[s];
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
          if ((walls_near_ & 2) && dir.x > 0) tw = std::max(0.0, (scene_.width_u - origin.x) / dir.x);
          if ((walls_near_ & 4) && dir.y < 0) {
            const double ty = std::max(0.0, -static_cast<double>(origin.y) / dir.y);
            tw = tw < 0 ? ty : std::min(tw, ty);
          }
          if ((walls_near_ & 8) && dir.y > 0) {
            const double ty = std::max(0.0, (scene_.height_u - origin.y) / dir.y);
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
    const double best = nearest < 1e300 ? model_.proximity_curve(nearest) : 0.0;  // proximity_response
    frame_.proximity[s] = to_count(best + p.proximity_noise_sd * noise_.normal(), model_.m.ir_reading_max);

    // Light: cosine law toward the lamp, dark if a robot stands in between.
    const b2Vec2 axis = b2Mul(xf.q, m.axis);
    const b2Vec2 d = lamp - pos;
    const double dd = b2Dot(d, d);
    const double dist_u = std::sqrt(dd);
    const double cosang = b2Dot(axis, d) / std::max(dist_u, 1e-9);
    double light = model_.m.light_dark_reading;
    if (cosang > 0) {
      bool occluded = false;
      for (std::size_t o = 0; o < occluders.size() && !occluded; ++o) {
        // Segment pos -> lamp against the other robot's disc.
        const double fx = occluders[o].c.x - pos.x, fy = occluders[o].c.y - pos.y;
        const double t = std::clamp((fx * d.x + fy * d.y) / dd, 0.0, 1.0);
        const double ex = fx - t * d.x, ey = fy - t * d.y;
        occluded = ex * ex + ey * ey < occluders[o].r2;
      }
      // light_response (sim/sensor_curves.cpp), with the curve's bucket index.
      if (!occluded && cosang > 1e-9) {
        const double d_eq = (units::mm(dist_u) / scene_.light_scale) / std::sqrt(std::min(1.0, cosang));
        light = std::min(model_.m.light_dark_reading, model_.light_curve(d_eq));
      }
    }
    light *= 1.0 + p.light_noise_relative * noise_.normal();
    frame_.light[s] = to_count(light, model_.m.ir_reading_max);
  }
}
}  // namespace sbs::sim
