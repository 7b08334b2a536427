# fsw: the flight software application (firmware/fsw/README.md). One folder per module:
# header (the API and its documentation), source, test/. The application (app/) wires them
# into the executive's rate groups in one place, app/topology.cpp.
set(PIXELRIG_FSW_MODULES
  mutants
  yaml_file
  auth
  executive
  telemetry
  parameters
  build_info
  boot_count
  bus_input
  telecommand
  modes
  navigation
  detumble
  vat_deorbit
  hall_manoeuvre
  propellant_account
  wear_levelling
  dups_pointing
  configuration
  app
)
# The frames a mission's plant sends per step and signed telecommands, for the in-process
# tests and the in-process benchmark (header-only: testing/mission_frames.hpp).
add_library(fsw_mission_frames INTERFACE)
target_include_directories(fsw_mission_frames INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/testing)
target_link_libraries(fsw_mission_frames INTERFACE fsw_auth fsw_executive Eigen3::Eigen)
# Test support shared by the mission controllers' tests: a rig of bus input, modes,
# parameters (the shipped table) and output, with frame builders.
if(PIXELRIG_BUILD_TESTS)
  add_library(fsw_controller_testing INTERFACE)
  target_include_directories(fsw_controller_testing INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/testing)
  target_link_libraries(fsw_controller_testing INTERFACE fsw_executive_testing fsw_configuration yaml-cpp)
  target_compile_definitions(fsw_controller_testing INTERFACE PIXELRIG_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
endif()
foreach(module IN LISTS PIXELRIG_FSW_MODULES)
  add_subdirectory(${module})
endforeach()
