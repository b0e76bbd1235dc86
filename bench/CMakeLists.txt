find_package(benchmark REQUIRED)

add_executable(bench_kernels bench_kernels.cpp)
target_link_libraries(bench_kernels PRIVATE scarasim::scarasim benchmark::benchmark scarasim_warnings)
target_compile_definitions(bench_kernels PRIVATE SCARASIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

find_package(orocos_kdl QUIET)
if(orocos_kdl_FOUND)
  add_executable(bench_kdl bench_kdl.cpp)
  target_include_directories(bench_kdl PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(bench_kdl PRIVATE scarasim::scarasim benchmark::benchmark scarasim_warnings ${orocos_kdl_LIBRARIES})
  message(STATUS "Orocos KDL found: building bench_kdl")
else()
  message(STATUS "Orocos KDL not found: bench_kdl is not built (apt-get install liborocos-kdl-dev)")
endif()

# Failure rate of the numerical IK over random starts and targets (README "Analysis commands"). (Guarded:
# bench/ab.sh builds an older revision with this file, where the program may not exist yet.)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/numerical_ik_sweep.cpp)
  add_executable(numerical_ik_sweep numerical_ik_sweep.cpp)
  target_link_libraries(numerical_ik_sweep PRIVATE scarasim::scarasim scarasim_warnings)
endif()

# Whole processes side by side: CPU time (task clock), page faults and wall time, medians of N runs
# started round-robin (bench/process_floor.sh, bench/ab.sh). Linux only; needs no library.
if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/process_cost.cpp)
  add_executable(process_cost process_cost.cpp)
  target_link_libraries(process_cost PRIVATE scarasim_warnings)
endif()
