# Flight algorithm libraries: no sockets, threads, files, heap after initialisation or
# exceptions, so each builds unchanged for fsw, the tests and a bare-metal target.
# Each folder: <module>.hpp (the API), <module>.cpp, <module>_config.* (loading its
# parameters from the mission YAML, host/fsw only) and test/.
set(PIXELRIG_ALGORITHM_MODULES
  frames
  faraday_cup
  quadrant_selector
  hall_gating
  pixel_scheduler
  dups_propellant
  hexsat_attitude
  bdot
  free_molecular_drag
  harris_priester
)
foreach(module IN LISTS PIXELRIG_ALGORITHM_MODULES)
  # Transitional guard while the modules are written in parallel; removed once all exist.
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

include(bare_metal.cmake)
