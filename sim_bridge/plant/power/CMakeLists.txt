# plant_power: the electrical power system's store (Battery) and the bus balance that
# limits what the switched loads (the DuPS) may draw; the mission's `power:` section.
add_library(plant_power STATIC battery.cpp)
target_include_directories(plant_power PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(plant_power PUBLIC plant_config_node)
pixelrig_warnings(plant_power)

pixelrig_plant_test(plant_power_test SOURCES test/battery_test.cpp LIBS plant_power)
