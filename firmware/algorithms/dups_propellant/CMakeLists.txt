# dups_propellant: the HexSat DuPS's propellant side by side, and the along-track impulse
# and endurance it gives (docs/physics.md section 2, "Propellant endurance"). OS-free.
add_library(dups_propellant STATIC dups_propellant.cpp)
target_include_directories(dups_propellant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dups_propellant PUBLIC pixel_scheduler)
pixelrig_warnings(dups_propellant)

if(PIXELRIG_BUILD_TESTS)
  add_executable(dups_propellant_test test/dups_propellant_test.cpp)
  target_include_directories(dups_propellant_test PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/../pixel_scheduler/test)
  target_link_libraries(dups_propellant_test PRIVATE dups_propellant GTest::gtest_main heap_guard)
  pixelrig_warnings(dups_propellant_test)
  gtest_discover_tests(dups_propellant_test TEST_PREFIX "dups_propellant." DISCOVERY_TIMEOUT 60)
endif()
