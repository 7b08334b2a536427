# bus/: tools of the bus itself. vcan-run (shell) provides vcan0/vcan1 on any machine;
# probe/can_probe is the C++ end used by the cross-language tests and the demo.
add_executable(can_probe probe/can_probe.cpp)
target_link_libraries(can_probe PRIVATE pixelrig_msgs socketcan)
pixelrig_warnings(can_probe)
# log/bus_log: the rig's bus log (candump -L's format), drained on a timer, not per frame.
add_executable(bus_log log/bus_log.cpp)
target_link_libraries(bus_log PRIVATE socketcan)
pixelrig_warnings(bus_log)
