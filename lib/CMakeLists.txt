# The default scenario is embedded in the binary from its file in scenarios/.
set(RACSIM_DEFAULT_SCENARIO ${CMAKE_SOURCE_DIR}/scenarios/thesis/ch3_slotine_single_zero.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${RACSIM_DEFAULT_SCENARIO})
file(READ ${RACSIM_DEFAULT_SCENARIO} RACSIM_DEFAULT_SCENARIO_TEXT)
configure_file(racsim/io/embedded.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded.cpp @ONLY)
configure_file(racsim/core/version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/version.cpp @ONLY)

add_library(racsim_lib STATIC
  racsim/core/strings.cpp
  racsim/model/rigid_arm.cpp
  racsim/model/regressor.cpp
  racsim/model/trajectory.cpp
  racsim/model/msd.cpp
  racsim/model/flexible_arm.cpp
  racsim/model/serial_arm.cpp
  racsim/model/serial_description.cpp
  racsim/model/serial_regressors.cpp
  racsim/model/flexible_serial_arm.cpp
  racsim/model/kinematics.cpp
  racsim/model/environment.cpp
  racsim/model/task_trajectory.cpp
  racsim/model/inverse_kinematics.cpp
  racsim/control/adaptation.cpp
  racsim/control/blocks.cpp
  racsim/control/controller.cpp
  racsim/control/siso.cpp
  racsim/control/lyapunov.cpp
  racsim/control/flex_loop.cpp
  racsim/control/coupled_loop.cpp
  racsim/control/task_space.cpp
  racsim/control/force_blocks.cpp
  racsim/sim/noise.cpp
  racsim/sim/scheduler.cpp
  racsim/sim/plants.cpp
  racsim/sim/siso_run.cpp
  racsim/sim/scenario.cpp
  racsim/sim/run_size.cpp
  racsim/sim/check_report.cpp
  racsim/sim/expect.cpp
  racsim/sim/ensemble.cpp
  racsim/sim/task_reference.cpp
  racsim/analysis/linearize.cpp
  racsim/analysis/spectrum.cpp
  racsim/analysis/analyze.cpp
  racsim/analysis/report.cpp
  racsim/analysis/force_loop.cpp
  racsim/io/input_file.cpp
  racsim/io/output_file.cpp
  racsim/io/yaml_guard.cpp
  racsim/io/yaml_archive.cpp
  racsim/io/scenario_yaml.cpp
  racsim/io/hdf5_util.cpp
  racsim/io/hdf5_reader.cpp
  racsim/io/hdf5_writer.cpp
  racsim/io/urdf_reader.cpp
  racsim/sweep/grid.cpp
  racsim/sweep/pool.cpp
  racsim/sweep/sweep.cpp
  racsim/sweep/kept_rows.cpp
  racsim/sweep/summary.cpp
  racsim/sweep/bound.cpp
  racsim/sweep/predict.cpp
  racsim/sweep/sample.cpp
  racsim/design/objective.cpp
  racsim/design/cmaes.cpp
  racsim/design/tune.cpp
  racsim/design/ablate.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/version.cpp
)
target_include_directories(racsim_lib PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Installed as libracsim.a and exported as racsim::racsim (find_package(racsim)).
set_target_properties(racsim_lib PROPERTIES OUTPUT_NAME racsim EXPORT_NAME racsim)
add_library(racsim::racsim ALIAS racsim_lib)
racsim_fast_build(racsim_lib)
# The version changes with every commit: its file alone recompiles, not a unity batch.
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/generated/version.cpp
                            ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# HDF5, yaml-cpp, TinyXML: static or shared as lib/cmake/link_deps.cmake chose; once installed,
# as find_package(racsim) chooses them again on the consumer's machine (racsimDependencies.cmake).
target_link_libraries(racsim_lib PUBLIC Eigen3::Eigen
  $<BUILD_INTERFACE:racsim_yaml_cpp> $<BUILD_INTERFACE:racsim_hdf5>
  $<INSTALL_INTERFACE:racsim::yaml_cpp> $<INSTALL_INTERFACE:racsim::hdf5>)
# URDF: TinyXML reads the file (with the elements' line numbers) into urdfdom_headers' model types.
target_include_directories(racsim_lib SYSTEM PRIVATE ${urdfdom_headers_INCLUDE_DIRS})
target_link_libraries(racsim_lib PRIVATE $<BUILD_INTERFACE:racsim_tinyxml>
                                 INTERFACE $<INSTALL_INTERFACE:racsim::tinyxml>)
if(RACSIM_SANITIZE)  # an instrumented archive needs the sanitizers' runtime in whatever links it
  target_link_options(racsim_lib INTERFACE -fsanitize=address,undefined)
endif()

# ---- install: the library, its headers and the CMake package ----------------------------------
# The component `dev` (the package libracsim-dev). The link-choice targets are not exported: the
# installed racsimDependencies.cmake (this folder's link_deps.cmake) defines them again where the
# package is used, from that machine's libraries.
install(TARGETS racsim_lib EXPORT racsimTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY racsim/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/racsim COMPONENT dev FILES_MATCHING PATTERN "*.h")
install(EXPORT racsimTargets NAMESPACE racsim:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/racsim COMPONENT dev)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/racsimConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/racsimConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/racsim)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/racsimConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/racsimConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/racsimConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/racsim COMPONENT dev)
install(FILES cmake/link_deps.cmake RENAME racsimDependencies.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/racsim
        COMPONENT dev)
