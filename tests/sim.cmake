# The simulator's suites (sim/): physical facts, sensors, determinism, scenario files.
sbs_add_test(sim_physics_test SOURCES sim_physics_test.cpp LIBS sbs_sim TIMEOUT 120)
sbs_add_test(sim_sensor_test SOURCES sim_sensor_test.cpp LIBS sbs_sim TIMEOUT 60)
sbs_add_test(sim_scenario_test SOURCES sim_scenario_test.cpp LIBS sbs_sim TIMEOUT 60)
sbs_add_test(sim_convergence_test SOURCES sim_convergence_test.cpp LIBS sbs_sim TIMEOUT 300)
sbs_add_test(sim_wheel_light_test SOURCES sim_wheel_light_test.cpp LIBS sbs_sim TIMEOUT 60)
sbs_add_test(sim_robot_model_test SOURCES sim_robot_model_test.cpp LIBS sbs_sim TIMEOUT 120)
sbs_add_test(sim_threads_test SOURCES sim_threads_test.cpp LIBS sbs_sim TIMEOUT 120)
sbs_add_test(sim_line_test SOURCES sim_line_test.cpp LIBS sbs_sim sbs_lang TIMEOUT 120)
