# harris_priester: the modified Harris-Priester density (Montenbruck & Gill 3.5.2), the
# on-board atmosphere of fsw's drag estimate; OS-free.
add_library(harris_priester STATIC harris_priester.cpp)
target_include_directories(harris_priester PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(harris_priester PUBLIC Eigen3::Eigen)
pixelrig_warnings(harris_priester)

if(PIXELRIG_BUILD_TESTS)
  add_executable(harris_priester_test test/harris_priester_test.cpp)
  target_link_libraries(harris_priester_test PRIVATE harris_priester GTest::gtest_main heap_guard)
  pixelrig_warnings(harris_priester_test)
  gtest_discover_tests(harris_priester_test TEST_PREFIX "harris_priester." DISCOVERY_TIMEOUT 60)
endif()
