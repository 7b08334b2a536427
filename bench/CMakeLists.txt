# Benchmarks: never part of the test suite's pass/fail; run by ./pixelrig bench <area>.
find_package(benchmark REQUIRED)
foreach(area algorithms plant cage ground fsw rig)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
