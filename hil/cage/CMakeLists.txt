# hil/cage: the Helmholtz cage (README.md). One library per model folder, all ROS-free;
# node/ holds the programs: cage_node (the only ROS code), cage_calibrate and cage_bench.
function(cage_library name)
  add_library(${name} STATIC ${ARGN})
  pixelrig_warnings(${name})
endfunction()

cage_library(cage_coil coil/coil.cpp)
target_include_directories(cage_coil PUBLIC coil)
target_link_libraries(cage_coil PUBLIC Eigen3::Eigen)

cage_library(cage_power_supply power_supply/power_supply.cpp power_supply/supply_watchdog.cpp)
target_include_directories(cage_power_supply PUBLIC power_supply)
target_link_libraries(cage_power_supply PUBLIC cage_coil)

cage_library(cage_magnetometer magnetometer/magnetometer.cpp)
target_include_directories(cage_magnetometer PUBLIC magnetometer)
target_link_libraries(cage_magnetometer PUBLIC Eigen3::Eigen)

cage_library(cage_controller controller/field_controller.cpp)
target_include_directories(cage_controller PUBLIC controller)
target_link_libraries(cage_controller PUBLIC Eigen3::Eigen)

cage_library(cage_safety safety/safety.cpp)
target_include_directories(cage_safety PUBLIC safety)
target_link_libraries(cage_safety PUBLIC cage_coil)

cage_library(cage_loop loop/cage_loop.cpp)
target_include_directories(cage_loop PUBLIC loop)
target_link_libraries(cage_loop PUBLIC cage_controller cage_safety)

cage_library(cage_model model/cage_model.cpp)
target_include_directories(cage_model PUBLIC model)
target_link_libraries(cage_model PUBLIC cage_power_supply cage_magnetometer cage_loop)

cage_library(cage_calibration calibration/calibration.cpp)
target_include_directories(cage_calibration PUBLIC calibration)
target_link_libraries(cage_calibration PUBLIC cage_loop PRIVATE yaml-cpp)

find_package(Threads REQUIRED)
cage_library(cage_scpi scpi/scpi_client.cpp scpi/line_server.cpp scpi/simulated_instrument.cpp)
target_include_directories(cage_scpi PUBLIC scpi)
target_link_libraries(cage_scpi PUBLIC cage_power_supply Threads::Threads)

cage_library(cage_config config/cage_config.cpp)
target_include_directories(cage_config PUBLIC config)
target_link_libraries(cage_config PUBLIC cage_model cage_calibration PRIVATE yaml-cpp)

cage_library(cage_lab bench/cage_bench.cpp)
target_include_directories(cage_lab PUBLIC bench)
target_link_libraries(cage_lab PUBLIC cage_model cage_scpi)

add_subdirectory(node)

if(PIXELRIG_BUILD_TESTS)
  foreach(module coil power_supply magnetometer controller safety loop calibration scpi config bench)
    add_executable(cage_${module}_test ${module}/test/${module}_test.cpp)
    target_link_libraries(cage_${module}_test PRIVATE cage_config cage_scpi cage_lab GTest::gtest_main)
    target_include_directories(cage_${module}_test PRIVATE model/test)
    target_compile_definitions(cage_${module}_test PRIVATE
      PIXELRIG_CAGE_CONFIG="${PROJECT_SOURCE_DIR}/config/cage/cage.yaml")
    pixelrig_warnings(cage_${module}_test)
    gtest_discover_tests(cage_${module}_test TEST_PREFIX "cage_${module}." DISCOVERY_TIMEOUT 60)
  endforeach()
endif()
