# propellant_account: fsw's book of the HexSat DuPS's propellant against the thrusters'
# reports, the mean drag, and the endurance they give (propellant_account.hpp).
add_library(fsw_propellant_account STATIC propellant_account.cpp)
target_include_directories(fsw_propellant_account PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fsw_propellant_account PUBLIC dups_propellant pixel_scheduler)
pixelrig_warnings(fsw_propellant_account)
if(PIXELRIG_BUILD_TESTS)
  add_executable(fsw_propellant_account_test test/propellant_account_test.cpp)
  target_include_directories(fsw_propellant_account_test PRIVATE
    ${PROJECT_SOURCE_DIR}/firmware/algorithms/pixel_scheduler/test)
  target_link_libraries(fsw_propellant_account_test PRIVATE fsw_propellant_account GTest::gtest_main heap_guard)
  pixelrig_warnings(fsw_propellant_account_test)
  gtest_discover_tests(fsw_propellant_account_test TEST_PREFIX "fsw_propellant_account." DISCOVERY_TIMEOUT 60)
endif()
