# hexsat_attitude: HexSat attitude references (Nadir pointing, active ground tracking), the
# attitude controller, mass properties and the operation-energy analysis. OS-free.
add_library(hexsat_attitude STATIC
  attitude_reference.cpp attitude_controller.cpp operation_energy.cpp rate_filter.cpp rigid_body.cpp yaw_turn.cpp)
target_include_directories(hexsat_attitude PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# frames: the quaternion convention; pixel_scheduler: platform figures and the DuPS's peak
# torques (Eqs. 16-17), the limits of the controller's demand.
target_link_libraries(hexsat_attitude PUBLIC frames pixel_scheduler Eigen3::Eigen)
pixelrig_warnings(hexsat_attitude)

# hexsat_attitude_config: the mission-YAML loader (yaml-cpp; start-up only, never in the cycle).
if(TARGET pixel_scheduler_config)
  add_library(hexsat_attitude_config STATIC hexsat_attitude_config.cpp)
  target_link_libraries(hexsat_attitude_config PUBLIC hexsat_attitude pixel_scheduler_config)
  pixelrig_warnings(hexsat_attitude_config)
endif()

if(PIXELRIG_BUILD_TESTS)
  set(test_sources
    test/attitude_reference_test.cpp
    test/attitude_controller_test.cpp
    test/operation_energy_test.cpp
    test/rate_filter_test.cpp
    test/yaw_turn_test.cpp)
  if(TARGET hexsat_attitude_config)
    list(APPEND test_sources test/hexsat_attitude_mission_test.cpp)
  endif()
  add_executable(hexsat_attitude_test ${test_sources})
  target_link_libraries(hexsat_attitude_test PRIVATE hexsat_attitude GTest::gtest_main heap_guard)
  if(TARGET hexsat_attitude_config)
    target_link_libraries(hexsat_attitude_test PRIVATE hexsat_attitude_config)
  endif()
  target_compile_definitions(hexsat_attitude_test PRIVATE
    PIXELRIG_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  pixelrig_warnings(hexsat_attitude_test)
  # Test names carry the module (ctest -R hexsat_attitude).
  gtest_discover_tests(hexsat_attitude_test TEST_PREFIX "hexsat_attitude." DISCOVERY_TIMEOUT 60)
endif()
