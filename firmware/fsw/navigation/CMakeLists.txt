# navigation: Earth orientation, Sun, geomagnetic field, orbit and attitude estimation.
add_library(fsw_navigation STATIC navigation.cpp)
target_include_directories(fsw_navigation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fsw_navigation PUBLIC frames Eigen3::Eigen)
pixelrig_warnings(fsw_navigation)

add_library(fsw_navigation_config STATIC geomagnetic_config.cpp)
target_link_libraries(fsw_navigation_config PUBLIC fsw_navigation PRIVATE fsw_yaml_file yaml-cpp)
pixelrig_warnings(fsw_navigation_config)

if(PIXELRIG_BUILD_TESTS)
  add_executable(fsw_navigation_test test/navigation_test.cpp)
  target_link_libraries(fsw_navigation_test PRIVATE fsw_navigation GTest::gtest_main heap_guard)
  pixelrig_warnings(fsw_navigation_test)
  gtest_discover_tests(fsw_navigation_test TEST_PREFIX "fsw_navigation." DISCOVERY_TIMEOUT 60)
  # Against the plant's models: host builds, where sim_bridge/plant is built (its targets
  # are defined after firmware/, hence the folder test; names resolve at generation).
  if(NOT PIXELRIG_FLIGHT_ONLY AND "sim_bridge" IN_LIST PIXELRIG_HOST_PARTS
     AND EXISTS ${PROJECT_SOURCE_DIR}/sim_bridge/plant/geomagnetic/CMakeLists.txt
     AND EXISTS ${PROJECT_SOURCE_DIR}/sim_bridge/plant/ephemeris/CMakeLists.txt)
    add_executable(fsw_navigation_plant_test test/navigation_plant_test.cpp)
    target_link_libraries(fsw_navigation_plant_test PRIVATE fsw_navigation_config plant_earth plant_ephemeris
      plant_geomagnetic GTest::gtest_main)
    target_compile_definitions(fsw_navigation_plant_test PRIVATE
      PIXELRIG_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config" PIXELRIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    pixelrig_warnings(fsw_navigation_plant_test)
    gtest_discover_tests(fsw_navigation_plant_test TEST_PREFIX "fsw_navigation." DISCOVERY_TIMEOUT 60)
  endif()
endif()
