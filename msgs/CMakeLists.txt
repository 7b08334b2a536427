# msgs/: the one definition of the bus. Both layers below are generated at build time from
# pixelrig.dbc and never committed:
#   cantools' C code (bit-exact pack/unpack of raw values)            -> pixelrig.h/.c
#   codegen/generate_cpp.py (physical-value structs, range checks,
#   and the frame catalog)                                            -> pixelrig_*.hpp/.cpp
set(dbc ${CMAKE_CURRENT_SOURCE_DIR}/pixelrig.dbc)
set(gen ${CMAKE_CURRENT_BINARY_DIR}/generated)

add_custom_command(
  OUTPUT ${gen}/pixelrig.h ${gen}/pixelrig.c
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}
  COMMAND ${PIXELRIG_PYTHON} -m cantools generate_c_source --use-round -o ${gen} ${dbc}
  DEPENDS ${dbc}
  COMMENT "cantools: generating C pack/unpack code from msgs/pixelrig.dbc"
  VERBATIM)
add_custom_command(
  OUTPUT ${gen}/pixelrig_messages.hpp ${gen}/pixelrig_catalog.hpp ${gen}/pixelrig_messages.cpp
  COMMAND ${PIXELRIG_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/codegen/generate_cpp.py ${dbc} ${gen}
  DEPENDS ${dbc} ${CMAKE_CURRENT_SOURCE_DIR}/codegen/generate_cpp.py
  COMMENT "Generating checked C++ messages and catalog from msgs/pixelrig.dbc"
  VERBATIM)

# The generated code builds with the project's strictest warnings: if cantools' output ever
# stops compiling cleanly with -Wconversion, the build says so.
add_library(pixelrig_msgs STATIC
  ${gen}/pixelrig.c ${gen}/pixelrig_messages.cpp cpp/catalog_lookup.cpp)
target_include_directories(pixelrig_msgs PUBLIC ${gen} ${CMAKE_CURRENT_SOURCE_DIR}/cpp)
pixelrig_warnings(pixelrig_msgs)
target_link_libraries(pixelrig_msgs PRIVATE m)

if(PIXELRIG_BUILD_TESTS)
  add_executable(msgs_codec_test test/msgs_codec_test.cpp)
  target_link_libraries(msgs_codec_test PRIVATE pixelrig_msgs GTest::gtest_main)
  pixelrig_warnings(msgs_codec_test)
  gtest_discover_tests(msgs_codec_test)
endif()

if(NOT PIXELRIG_FLIGHT_ONLY AND ("sim_bridge" IN_LIST PIXELRIG_HOST_PARTS OR "hil" IN_LIST PIXELRIG_HOST_PARTS))
  add_subdirectory(ros)  # the ROS messages: only the ROS nodes use them
endif()
