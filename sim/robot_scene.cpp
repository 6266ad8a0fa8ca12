// The indexes every robot's read of a cycle shares (sim/robot_scene.hpp): the robots' bearings
// from the lamp and the grid of the robots' and boxes' centres.
#include "sim/robot_scene.hpp"

#include "sim/sim_model.hpp"
#include "sim/simulated_robot.hpp"

namespace sbs::sim {

void robot_scene::build_bearings() {
  if (bearings_cycle == cycle) return;
  bearings_cycle = cycle;
  bearings.clear();
  const double lx = lamp_x_u, ly = lamp_y_u;
  rho_min = 1e300;
  // A few robots: every sensor tests them all (no bearings, no sort, no atan2).
  bearings_all = robots.size() <= bearings_all_max;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    b2Body* b = robots[i]->body();
    if (!b) continue;
    const b2Vec2 c = b->GetPosition();
    const double rho = std::hypot(c.x - lx, c.y - ly);
    bearings.push_back({bearings_all ? 0.0 : std::atan2(c.y - ly, c.x - lx), rho, c, i, 0, robots[i]->model().radius_u});
    rho_min = std::min(rho_min, rho);
  }
  tier_start.assign({0, bearings.size()});
  if (bearings_all) return;
  auto tier = [&](const bearing& b) { return static_cast<int>(std::floor(std::log2(b.rho / rho_min))); };
  for (auto& b : bearings) b.tier = std::max(0, tier(b));
  std::sort(bearings.begin(), bearings.end(), [](const bearing& a, const bearing& b) {
    return a.tier < b.tier || (a.tier == b.tier && (a.phi < b.phi || (a.phi == b.phi && a.index < b.index)));
  });
  tier_start.assign(1, 0);
  for (std::size_t k = 1; k < bearings.size(); ++k)
    if (bearings[k].tier != bearings[k - 1].tier) tier_start.push_back(k);
  tier_start.push_back(bearings.size());
  block_rho_min.assign((bearings.size() + bearing_block - 1) / bearing_block, 1e300);
  for (std::size_t k = 0; k < bearings.size(); ++k)
    block_rho_min[k / bearing_block] = std::min(block_rho_min[k / bearing_block], bearings[k].rho);
}

void robot_scene::build_grid() {
  if (grid_cycle == cycle) return;
  grid_cycle = cycle;
  const double cell = grid_cell_u;
  grid.reset(-cell, -cell, cell, static_cast<long>(width_u / cell) + 3, static_cast<long>(height_u / cell) + 3);
  grid_pad = 0;
  auto file = [&](b2Fixture* f) {
    const b2AABB& a = f->GetAABB(0);
    const b2Vec2 c = f->GetBody()->GetPosition();
    grid_pad = std::max({grid_pad, static_cast<double>(c.x - a.lowerBound.x), static_cast<double>(a.upperBound.x - c.x),
                         static_cast<double>(c.y - a.lowerBound.y), static_cast<double>(a.upperBound.y - c.y)});
    grid.add(f, c.x, c.y);
  };
  for (auto& r : robots)
    if (r->body()) file(r->body()->GetFixtureList());
  for (auto& b : boxes)
    if (b.body) file(b.body->GetFixtureList());
  grid.finish();
}

}  // namespace sbs::sim
