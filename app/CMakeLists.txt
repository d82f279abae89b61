# The CLI: dispatch and help (cli.cpp), what the commands share (common.cpp), the --json
# documents (json.cpp), one file per command (commands/<command>.cpp: `racsim bound` is
# commands/bound.cpp).
# nlohmann/json (Debian's nlohmann-json3-dev, header-only) writes every --json; json.cpp alone
# includes it (its header costs seconds per file), and the library does not use it.
find_package(nlohmann_json 3.2 REQUIRED)
add_executable(racsim main.cpp cli.cpp common.cpp json.cpp
  commands/run.cpp commands/check.cpp commands/analyze.cpp commands/sweep.cpp commands/merge.cpp
  commands/bound.cpp commands/tune.cpp commands/ablate.cpp)
target_include_directories(racsim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Compiled as two unity files: each command file costs about 3 s of the same headers (Boost's
# program_options, the library's sweep and scenario headers), so eleven separate files took about
# twice the wall time of the one cli.cpp on two cores; two halves take about what it took. Every
# file also compiles alone (nothing in one file's anonymous namespace clashes with another's).
set_target_properties(racsim PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
set_source_files_properties(cli.cpp common.cpp commands/run.cpp commands/check.cpp commands/analyze.cpp
                            commands/sweep.cpp commands/merge.cpp PROPERTIES UNITY_GROUP app_a)
set_source_files_properties(json.cpp commands/bound.cpp commands/tune.cpp commands/ablate.cpp
                            PROPERTIES UNITY_GROUP app_b)
target_link_libraries(racsim PRIVATE racsim_lib Boost::program_options nlohmann_json::nlohmann_json)
racsim_static_executable(racsim)
# The binary lands at build/racsim so the README commands stay short.
set_target_properties(racsim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
install(TARGETS racsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
