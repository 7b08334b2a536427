# sim_bridge/node: the plant as the roscpp node `sim_bridge` (see README.md).
# can_bridge (frames <-> plant) is a library of its own so that its tests need neither ROS
# nor a bus.
add_library(sim_bridge_can_bridge STATIC can_bridge.cpp)
target_include_directories(sim_bridge_can_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sim_bridge_can_bridge PUBLIC plant pixelrig_msgs socketcan)
pixelrig_warnings(sim_bridge_can_bridge)

# Debian's ROS 1 (catkin-style config files, no catkin needed).
find_package(roscpp REQUIRED)
find_package(rosgraph_msgs REQUIRED)
# rosbag_storage: ~truth_bag, the truth written into a bag by the node itself (a recorder
# process would cost the stepped loop a fifth of a core in the VM). Found by hand: Debian's
# rosbag_storageConfig.cmake pulls pluginlib's ROS 2 (ament) CMake, which needs ament_package.
find_library(ROSBAG_STORAGE_LIBRARY rosbag_storage REQUIRED)
find_library(CONSOLE_BRIDGE_LIBRARY console_bridge REQUIRED)  # bag.h's inline logging
find_path(ROSBAG_STORAGE_INCLUDE_DIR rosbag/bag.h REQUIRED)
# bag.h includes Debian's (ROS 2) pluginlib, whose headers live in /usr/include/<pkg>/<pkg>/.
set(ROSBAG_STORAGE_INCLUDE_DIRS ${ROSBAG_STORAGE_INCLUDE_DIR})
foreach(header pluginlib/class_loader.hpp class_loader/class_loader.hpp ament_index_cpp/get_resource.hpp
               rcpputils/shared_library.hpp rcutils/logging_macros.h)
  get_filename_component(pkg ${header} DIRECTORY)
  find_path(ROSBAG_DEP_${pkg} ${header} PATH_SUFFIXES ${pkg} REQUIRED)
  list(APPEND ROSBAG_STORAGE_INCLUDE_DIRS ${ROSBAG_DEP_${pkg}})
endforeach()
# loopback_only.cpp: keeps roscpp's XML-RPC server on 127.0.0.1 (see the file).
add_executable(sim_bridge sim_bridge_node.cpp loopback_only.cpp)
target_include_directories(sim_bridge SYSTEM PRIVATE ${roscpp_INCLUDE_DIRS} ${rosgraph_msgs_INCLUDE_DIRS}
  ${ROSBAG_STORAGE_INCLUDE_DIRS})
# plant_standalone for its time series (the truth CSV the campaign runner judges).
target_link_libraries(sim_bridge PRIVATE sim_bridge_can_bridge plant_standalone pixelrig_ros_msgs ${roscpp_LIBRARIES}
  ${ROSBAG_STORAGE_LIBRARY} ${CONSOLE_BRIDGE_LIBRARY} ${CMAKE_DL_LIBS})
pixelrig_warnings(sim_bridge)

if(PIXELRIG_BUILD_TESTS)
  add_executable(sim_bridge_can_bridge_test test/can_bridge_test.cpp)
  target_link_libraries(sim_bridge_can_bridge_test PRIVATE sim_bridge_can_bridge
    faraday_cup_config GTest::gtest_main)
  # Shares the composition tests' scenarios (plant/test/plant_test_scenarios.hpp).
  target_include_directories(sim_bridge_can_bridge_test PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/../plant/plant/test)
  target_compile_definitions(sim_bridge_can_bridge_test PRIVATE
    PIXELRIG_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
    PIXELRIG_PLANT_DATA_DIR="${PIXELRIG_PLANT_DATA_DIR}")
  pixelrig_warnings(sim_bridge_can_bridge_test)
  gtest_discover_tests(sim_bridge_can_bridge_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "plant")
endif()
