# bench/rig: the full rig's stepped loop against the raw C++ ping-pong on the same bus
# (./pixelrig bench rig = bench/rig/bench_rig.py under bus/vcan-run).
add_executable(rig_pingpong rig_pingpong.cpp)
target_link_libraries(rig_pingpong PRIVATE socketcan pixelrig_msgs)
pixelrig_warnings(rig_pingpong)
