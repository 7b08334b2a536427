# plant/: what the plant's models share (a seeded random stream, configuration reading) and
# the composition of dynamics, environment, sensors and actuators into one Plant.

# plant_random: the one source of randomness (RandomStream, derive_seed). Header-only.
add_library(plant_random INTERFACE)
target_include_directories(plant_random INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/..)

# plant_config_node: YAML fields that name themselves in errors (ConfigNode).
add_library(plant_config_node STATIC config_node.cpp)
target_include_directories(plant_config_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(plant_config_node PUBLIC yaml-cpp Eigen3::Eigen)
pixelrig_warnings(plant_config_node)

# plant: the composition (Plant) and the scenario it runs (Scenario, faults). What the
# sim_bridge node and the standalone plant_run both drive.
add_library(plant STATIC plant.cpp scenario.cpp)
target_include_directories(plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(plant PUBLIC plant_propagator plant_sensors plant_actuators plant_power
  plant_config_node plant_earth)
pixelrig_warnings(plant)

pixelrig_plant_test(plant_test
  SOURCES test/scenario_test.cpp test/plant_test.cpp test/random_stream_test.cpp
  LIBS plant faraday_cup_config)
