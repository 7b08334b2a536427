# dups_pointing: the HexSat's pointing modes (navigation, attitude reference and
# controller, drag compensation, pixel scheduler -> DupsFireCommand).
add_library(fsw_dups_pointing STATIC dups_pointing.cpp)
target_include_directories(fsw_dups_pointing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fsw_dups_pointing PUBLIC fsw_mutants hexsat_attitude pixel_scheduler fsw_propellant_account fsw_wear_levelling frames free_molecular_drag harris_priester fsw_navigation
  fsw_bus_input fsw_modes fsw_parameters fsw_telemetry fsw_executive)
pixelrig_warnings(fsw_dups_pointing)
if(PIXELRIG_BUILD_TESTS)
  add_executable(fsw_dups_pointing_test test/dups_pointing_test.cpp)
  target_link_libraries(fsw_dups_pointing_test PRIVATE fsw_dups_pointing fsw_controller_testing GTest::gtest_main heap_guard)
  pixelrig_warnings(fsw_dups_pointing_test)
  gtest_discover_tests(fsw_dups_pointing_test TEST_PREFIX "fsw_dups_pointing." DISCOVERY_TIMEOUT 120)
endif()
