# The plant's models. One folder per model, each with its own CMakeLists.txt and test/.
# Headers are included relative to this folder ("earth/earth.hpp", "truth.hpp").

# truth.hpp: the contract between the dynamics/environment and the sensor/actuator models.
add_library(plant_truth INTERFACE)
target_include_directories(plant_truth INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(plant_truth INTERFACE Eigen3::Eigen)

# Where the coefficient and table files live (sim_bridge/data/, see its README).
set(PIXELRIG_PLANT_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../data CACHE INTERNAL "")

# A plant model's GoogleTest suite: pixelrig_plant_test(NAME SOURCES a.cpp.. LIBS lib..
# [LABELS slow]). Tests know the data and configuration folders; every test carries the
# ctest label "plant".
function(pixelrig_plant_test name)
  if(NOT PIXELRIG_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    PIXELRIG_PLANT_DATA_DIR="${PIXELRIG_PLANT_DATA_DIR}"
    PIXELRIG_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  pixelrig_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "plant;${T_LABELS}")
endfunction()

# ---- dynamics and environment (in dependency order) ----
add_subdirectory(earth)
add_subdirectory(ephemeris)
add_subdirectory(eclipse)
add_subdirectory(atmosphere)
add_subdirectory(ionosphere)
add_subdirectory(geomagnetic)
add_subdirectory(gravity)
add_subdirectory(spacecraft_geometry)
add_subdirectory(forces)
add_subdirectory(torques)
add_subdirectory(rigid_body)
add_subdirectory(propagator)
add_subdirectory(lifetime)

# ---- sensors and actuators (their own folders; added by their owners) ----
add_subdirectory(sensors)
add_subdirectory(actuators)
# the electrical power system: the battery between the array and the loads
add_subdirectory(power)
# the composition (Plant, Scenario): what the node and the standalone simulator drive
add_subdirectory(plant)
