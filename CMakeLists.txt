# pixelrig: one CMake build for the flight software, the plant, the HIL nodes and their tests.
# Presets (CMakePresets.json): dev (debug + tests), release, cross-aarch64 (flight computer).
cmake_minimum_required(VERSION 3.22)
project(pixelrig VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

# The flight computer only needs the flight code and its tests; the rig's ROS and DDS parts
# are host-only.
option(PIXELRIG_FLIGHT_ONLY "Build only firmware/ and msgs/ (cross builds)" ${CMAKE_CROSSCOMPILING})
# The host-only parts of the rig to build. A preset may take fewer: tsan builds the ground
# alone beside the flight code (its recorder and DDS link have threads; the ROS nodes would
# only add uninstrumented roscpp).
set(PIXELRIG_HOST_PARTS "sim_bridge;hil;ground" CACHE STRING "Host-only parts to build (of sim_bridge;hil;ground)")
option(PIXELRIG_BUILD_TESTS "Build the GoogleTest suites" ON)
option(PIXELRIG_BUILD_BENCH "Build the Google Benchmark programs in bench/" ON)
# libFuzzer targets (tests/fuzz): only the `fuzz` preset sets it, with clang and the
# sanitizers in its flags.
option(PIXELRIG_FUZZ "Build the libFuzzer targets of tests/fuzz" OFF)
# fsw broken on purpose, for the campaigns to reject (firmware/fsw/mutants): only the
# `mutants` preset sets it; a build with it is never flown or released.
option(PIXELRIG_MUTANTS "Compile the fsw mutants in (--mutant NAME); never for flight" OFF)
if(PIXELRIG_MUTANTS)
  message(STATUS "pixelrig: fsw with MUTANTS compiled in: a test build, never for flight")
endif()

# Host and flight computer must make the same decisions from the same input (./pixelrig
# verify-target): no fused multiply-add the source does not ask for. GCC contracts a*b+c
# into one rounding by default outside ISO C, on aarch64 always and on x86-64 never (its
# baseline has no FMA), so the two builds would round differently.
add_compile_options(-ffp-contract=off)
# For the same reason Eigen's explicit SIMD goes: on aarch64 its NEON products use fused
# multiply-add intrinsics (-ffp-contract cannot reach those), on x86-64 SSE2 separate ones.
# Everywhere, so that every translation unit sees one layout of Eigen's types.
add_compile_definitions(EIGEN_DONT_VECTORIZE)

include(PixelrigWarnings)
include(PixelrigDependencies)

if(PIXELRIG_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
endif()

add_subdirectory(msgs)
add_subdirectory(firmware)
if(NOT PIXELRIG_FLIGHT_ONLY)
  add_subdirectory(bus)
  # Each folder joins the build once it has a CMakeLists.txt.
  foreach(part ${PIXELRIG_HOST_PARTS})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
      add_subdirectory(${part})
    endif()
  endforeach()
endif()
if(PIXELRIG_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(PIXELRIG_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(PIXELRIG_BUILD_BENCH AND NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(bench)
endif()
