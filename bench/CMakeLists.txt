find_package(benchmark REQUIRED)

add_executable(bench_kernels bench_kernels.cpp)
target_link_libraries(bench_kernels PRIVATE scarasim_lib benchmark::benchmark)

find_package(orocos_kdl QUIET)
if(orocos_kdl_FOUND)
  add_executable(bench_kdl bench_kdl.cpp)
  target_include_directories(bench_kdl PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(bench_kdl PRIVATE scarasim_lib benchmark::benchmark ${orocos_kdl_LIBRARIES})
  message(STATUS "Orocos KDL found: building bench_kdl")
else()
  message(STATUS "Orocos KDL not found: bench_kdl is not built (apt-get install liborocos-kdl-dev)")
endif()
