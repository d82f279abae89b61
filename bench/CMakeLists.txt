find_package(benchmark REQUIRED)
add_executable(racsim_bench bench_sim.cpp)
target_link_libraries(racsim_bench PRIVATE racsim_lib benchmark::benchmark)
target_compile_definitions(racsim_bench PRIVATE RACSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(racsim_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The operating system's floor under a whole run (bench/process_floor.cpp): static like racsim.
add_executable(racsim_floor process_floor.cpp)
if(RACSIM_STATIC)
  target_link_options(racsim_floor PRIVATE -static)
endif()
set_target_properties(racsim_floor PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# KDL as the anchor of the serial arm's dynamics (bench/bench_kdl.cpp), when KDL is installed (the
# test command's bootstrap installs it; the run command's need not).
find_package(orocos_kdl QUIET)
if(orocos_kdl_FOUND)
  add_executable(racsim_bench_kdl bench_kdl.cpp)
  target_include_directories(racsim_bench_kdl PRIVATE ${CMAKE_SOURCE_DIR}/tests/model)
  target_include_directories(racsim_bench_kdl SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(racsim_bench_kdl PRIVATE racsim_lib benchmark::benchmark ${orocos_kdl_LIBRARIES})
  set_target_properties(racsim_bench_kdl PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()

# racsim's two-link default run against its hand-written floor (bench/floor_two_link.cpp, no racsim
# code in it), in one process: the metrics checked equal, then the time ratio (issue 22).
add_executable(racsim_bench_floor bench_floor.cpp floor_two_link.cpp)
target_link_libraries(racsim_bench_floor PRIVATE racsim_lib)
set_target_properties(racsim_bench_floor PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# A sweep point's CPU against its in-process simulation (bench/sweep_point.cpp; docs/performance.md).
add_executable(racsim_sweep_point sweep_point.cpp)
target_link_libraries(racsim_sweep_point PRIVATE racsim_lib)
target_compile_definitions(racsim_sweep_point PRIVATE RACSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(racsim_sweep_point PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
