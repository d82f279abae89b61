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
