#pragma once
// The [physics] keys as tables: each key's name, the member of physics_params or robot_model it
// sets and its range, in one list that the scenario reader, --physics, the key list, the ranges
// and physics_json all read (sim/physics_keys.cpp). Internal to sim/.
#include <set>
#include <string>
#include <string_view>

#include "sim/scenario.hpp"

namespace sbs::sim {

/// The [physics] table's numeric keys: name, member, range (one list: read, override, print).
struct physics_key { std::string_view name; double physics_params::*m; double lo, hi; };
/// The robot model's keys in [physics] (runtime/robot_model.hpp).
struct robot_key { std::string_view name; double robot_model::*m; double lo, hi; };
inline constexpr physics_key physics_keys[] = {
    {"step_s", &physics_params::step_s, 1e-5, 10},
    {"solved_step_s", &physics_params::solved_step_s, 1e-5, 10},
    {"gravity_m_s2", &physics_params::gravity_m_s2, 0.01, 100},
    {"tyre_friction", &physics_params::tyre_friction, 0, 10},
    {"wheel_response_time_s", &physics_params::wheel_response_time_s, 0, 10},
    {"wheel_speed_noise_relative", &physics_params::wheel_speed_noise_relative, 0, 1},
    {"wheel_speed_noise_time_s", &physics_params::wheel_speed_noise_time_s, 0, 1e6},
    {"robot_restitution", &physics_params::robot_restitution, 0, 1},
    {"robot_friction", &physics_params::robot_friction, 0, 10},
    {"light_box_size_x_mm", &physics_params::light_box_size_x_mm, 5, 1e4},
    {"light_box_size_y_mm", &physics_params::light_box_size_y_mm, 5, 1e4},
    {"light_box_mass_g", &physics_params::light_box_mass_g, 0.1, 1e6},
    {"heavy_box_size_x_mm", &physics_params::heavy_box_size_x_mm, 5, 1e4},
    {"heavy_box_size_y_mm", &physics_params::heavy_box_size_y_mm, 5, 1e4},
    {"heavy_box_mass_g", &physics_params::heavy_box_mass_g, 0.1, 1e6},
    {"box_table_friction", &physics_params::box_table_friction, 0, 100},
    {"box_friction", &physics_params::box_friction, 0, 10},
    {"wall_friction", &physics_params::wall_friction, 0, 10},
    {"goal_tolerance_mm", &physics_params::goal_tolerance_mm, 0, 1000},
    {"proximity_ray_half_angle_deg", &physics_params::proximity_ray_half_angle_deg, 0, 89},
    {"proximity_noise_sd", &physics_params::proximity_noise_sd, 0, 1023},
    {"light_noise_relative", &physics_params::light_noise_relative, 0, 1},
};
inline constexpr robot_key robot_keys[] = {
    {"control_cycle_s", &robot_model::control_cycle_s, 1e-3, 10},
    {"robot_diameter_mm", &robot_model::body_diameter_mm, 5, 1000},
    {"wheel_base_mm", &robot_model::wheel_base_mm, 1, 1000},
    {"max_wheel_speed_mm_s", &robot_model::max_wheel_speed_mm_s, 1, 1e4},
    {"encoder_mm_per_pulse", &robot_model::mm_per_pulse, 1e-4, 100},
    {"speed_quantum_mm_s", &robot_model::speed_step_mm_s, 0, 1000},
    {"robot_mass_g", &robot_model::body_mass_g, 1, 1e5},
    {"wheel_force_max_n", &robot_model::wheel_force_max_n, 0, 1000},
    {"light_dark_reading", &robot_model::light_dark_reading, 0, 10000},
};
/// Integer keys: name, member, range.
struct physics_int_key { std::string_view name; int physics_params::*m; int lo, hi; };
inline constexpr physics_int_key physics_int_keys[] = {
    {"velocity_iterations", &physics_params::velocity_iterations, 1, 100},
    {"position_iterations", &physics_params::position_iterations, 0, 100},
};
/// Switches: name, member; written 0 or 1 (read and printed as the integers).
struct physics_switch_key { std::string_view name; bool physics_params::*m; };
inline constexpr physics_switch_key physics_switch_keys[] = {
    {"robots_outside_solver", &physics_params::robots_outside_solver},
};
/// Curve keys: distances, readings, the robot model's curve they set.
struct physics_curve_key { std::string_view x, y; response_curve robot_model::*curve; };
inline const physics_curve_key physics_curve_keys[] = {
    {"proximity_distance_mm", "proximity_reading", &robot_model::proximity_curve},
    {"light_distance_mm", "light_reading", &robot_model::light_curve},
};

/// Keys of an earlier model, whose step was cut by travel: refused with what replaced them.
inline constexpr const char* retired_physics_keys[] = {"substeps", "max_substep_travel_mm"};
/// Why a retired key is refused: `key` is step_s as the place names it (physics.step_s in a
/// file, step_s in a flag).
std::string retired_key_reason(std::string_view key);

/// Every [physics] key's name.
const std::set<std::string>& physics_key_names();

}  // namespace sbs::sim
