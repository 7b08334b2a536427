# wear_levelling: when the HexSat turns in yaw to bring its fullest side aft, and the yaw
# it flies meanwhile (wear_levelling.hpp).
add_library(fsw_wear_levelling STATIC wear_levelling.cpp)
target_include_directories(fsw_wear_levelling PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fsw_wear_levelling PUBLIC dups_propellant hexsat_attitude)
pixelrig_warnings(fsw_wear_levelling)
if(PIXELRIG_BUILD_TESTS)
  add_executable(fsw_wear_levelling_test test/wear_levelling_test.cpp)
  target_link_libraries(fsw_wear_levelling_test PRIVATE fsw_wear_levelling GTest::gtest_main heap_guard)
  pixelrig_warnings(fsw_wear_levelling_test)
  gtest_discover_tests(fsw_wear_levelling_test TEST_PREFIX "fsw_wear_levelling." DISCOVERY_TIMEOUT 60)
endif()
