# The simulator's suites (sim/): physical facts, sensors, determinism, scenario files.
sbs_add_test(sim_physics_test SOURCES sim_physics_test.cpp LIBS sbs_sim TIMEOUT 120)
sbs_add_test(sim_sensor_test SOURCES sim_sensor_test.cpp LIBS sbs_sim TIMEOUT 60)
sbs_add_test(sim_scenario_test SOURCES sim_scenario_test.cpp LIBS sbs_sim TIMEOUT 60)
sbs_add_test(sim_emulation_test SOURCES sim_emulation_test.cpp LIBS sbs_sim TIMEOUT 60)
sbs_add_test(sim_convergence_test SOURCES sim_convergence_test.cpp LIBS sbs_sim TIMEOUT 300)
sbs_add_test(sim_wheel_light_test SOURCES sim_wheel_light_test.cpp LIBS sbs_sim TIMEOUT 60)
sbs_add_test(sim_robot_model_test SOURCES sim_robot_model_test.cpp LIBS sbs_sim TIMEOUT 120)
sbs_add_test(sim_free_robots_test SOURCES sim_free_robots_test.cpp LIBS sbs_sim TIMEOUT 120)
sbs_add_test(sim_threads_test SOURCES sim_threads_test.cpp LIBS sbs_sim TIMEOUT 120)
sbs_add_test(sim_line_test SOURCES sim_line_test.cpp LIBS sbs_sim sbs_lang TIMEOUT 120)
sbs_add_test(sim_world_ranges_test SOURCES sim_world_ranges_test.cpp LIBS sbs_sim sbs_lang TIMEOUT 120)
sbs_add_test(sim_golden_hash_test SOURCES sim_golden_hash_test.cpp LIBS sbs_sim sbs_lang TIMEOUT 300)
# The same runs on the reference Box2D (cmake/box2d.cmake): the work-saving patches change none.
sbs_add_test(sim_box2d_reference_test SOURCES sim_box2d_reference_test.cpp LIBS sbs_sim_reference sbs_lang TIMEOUT 300)
# The patched Box2D's own behaviour (third_party/box2d/patches).
sbs_add_test(box2d_patches_test SOURCES box2d_patches_test.cpp LIBS sbs_box2d TIMEOUT 120)
