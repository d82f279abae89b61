add_executable(racsim main.cpp cli.cpp)
target_link_libraries(racsim PRIVATE racsim_lib Boost::program_options)
racsim_static_executable(racsim)
# The binary lands at build/racsim so the README commands stay short.
set_target_properties(racsim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
install(TARGETS racsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
