# hil/cage/node: cage_node (roscpp, the only ROS code of the cage), cage_calibrate and
# cage_bench (the lab as a process of its own).
set(cage_defaults
  PIXELRIG_CAGE_CONFIG="${PROJECT_SOURCE_DIR}/config/cage/cage.yaml"
  PIXELRIG_CAGE_CALIBRATION="${PROJECT_SOURCE_DIR}/.pixelrig/cage/calibration.yaml")

add_executable(cage_calibrate cage_calibrate.cpp)
target_link_libraries(cage_calibrate PRIVATE cage_config cage_scpi)
target_compile_definitions(cage_calibrate PRIVATE ${cage_defaults})
pixelrig_warnings(cage_calibrate)

add_executable(cage_bench cage_bench_main.cpp)
target_link_libraries(cage_bench PRIVATE cage_config cage_lab)
target_compile_definitions(cage_bench PRIVATE ${cage_defaults})
pixelrig_warnings(cage_bench)

find_package(roscpp REQUIRED)
find_package(std_msgs REQUIRED)
add_executable(cage_node cage_node.cpp)
target_include_directories(cage_node SYSTEM PRIVATE ${roscpp_INCLUDE_DIRS} ${std_msgs_INCLUDE_DIRS})
target_link_libraries(cage_node PRIVATE cage_config cage_scpi pixelrig_msgs socketcan pixelrig_ros_msgs
  ${roscpp_LIBRARIES})
target_compile_definitions(cage_node PRIVATE ${cage_defaults})
pixelrig_warnings(cage_node)
