cmake_minimum_required(VERSION 3.20)
project(racsim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Bit-reproducible arithmetic: no fused multiply-add contraction, no fast-math.
# The noise generator depends on this (SPEC 2: same bits with any compiler).
add_compile_options(-ffp-contract=off -Wall -Wextra -Wpedantic)
if(RACSIM_FUZZ)  # every object instrumented for the fuzzer and the sanitizers
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# The CI's second build (.ci/run): the whole ctest under AddressSanitizer and UBSan, with gcc.
# The sanitizers' runtime is a shared library: racsim is then linked dynamically.
option(RACSIM_SANITIZE "Build with ASan and UBSan (links dynamically)" OFF)
if(RACSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  set(RACSIM_STATIC OFF CACHE BOOL "" FORCE)
endif()

option(RACSIM_STATIC "Link HDF5, zlib, szip, yaml-cpp and Boost.Program_options statically (start-up time)" ON)
if(RACSIM_STATIC)
  set(Boost_USE_STATIC_LIBS ON)
endif()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C HL)  # HL: the dimension scales (H5DS) of the netCDF-4 layout
find_package(Boost REQUIRED COMPONENTS program_options)
find_package(urdfdom_headers REQUIRED)  # header-only: the URDF model types
include(lib/cmake/link_deps.cmake)

# Build speed (docs/performance.md, "Build time"): the library's sources compiled as
# a few unity translation units (Eigen's templates parsed, instantiated and optimized once per
# batch, not once per file), and optionally behind a precompiled header of Eigen and the standard
# library. Neither changes a result bit (-ffp-contract=off, no fast-math: inlining across files
# cannot change IEEE arithmetic); the tests still build file by file.
option(RACSIM_UNITY "Compile racsim's library as unity batches" ON)
set(RACSIM_UNITY_BATCH 8 CACHE STRING "source files per unity batch")
option(RACSIM_PCH "Precompile Eigen and the standard headers for the library" OFF)
function(racsim_fast_build target)
  if(RACSIM_UNITY)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${RACSIM_UNITY_BATCH})
  endif()
  if(RACSIM_PCH)
    target_precompile_headers(${target} PRIVATE <Eigen/Dense> <string> <vector> <map> <memory> <functional>
                                                <sstream> <stdexcept> <cmath> <algorithm>)
  endif()
endfunction()

# The version from the newest git tag vX.Y.Z (fixed at configure time): X.Y.Z on the
# tagged commit, X.Y.Z+<commits since>.g<hash>[.dirty] after it; without a tag (a clone
# without tags, a tarball), the project's VERSION and the commit.
execute_process(COMMAND git describe --tags --match "v[0-9]*" --long --dirty
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE RACSIM_GIT_DESCRIBE
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(RACSIM_GIT_DESCRIBE MATCHES "^v([0-9]+\\.[0-9]+\\.[0-9]+)-([0-9]+)-(g[0-9a-f]+)(-dirty)?$")
  set(RACSIM_VERSION "${CMAKE_MATCH_1}")
  if(NOT CMAKE_MATCH_2 STREQUAL "0" OR CMAKE_MATCH_4)
    string(REPLACE "-" "." dirty "${CMAKE_MATCH_4}")
    set(RACSIM_VERSION "${RACSIM_VERSION}+${CMAKE_MATCH_2}.${CMAKE_MATCH_3}${dirty}")
  endif()
else()
  execute_process(COMMAND git describe --always --dirty WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                  OUTPUT_VARIABLE RACSIM_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT RACSIM_GIT_DESCRIBE)
    set(RACSIM_GIT_DESCRIBE "unknown")
  endif()
  set(RACSIM_VERSION "${PROJECT_VERSION}+${RACSIM_GIT_DESCRIBE}")
endif()

include(GNUInstallDirs)
# Every install rule without a COMPONENT is the package racsim's (scripts/packaging/packaging.cmake);
# lib/ puts the archive, the headers and the CMake package in `dev` (libracsim-dev).
set(CMAKE_INSTALL_DEFAULT_COMPONENT_NAME runtime)
add_subdirectory(lib)
add_subdirectory(app)

# ---- install: scenarios, docs, scripts; and the .deb packages (cpack -G DEB) --------------------
install(DIRECTORY scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/racsim/scenarios)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES README.md LICENSE CHANGELOG.md CITATION.cff DESTINATION ${CMAKE_INSTALL_DOCDIR})
# The scripts the README names that work from an installed tree (the rest regenerate the source
# tree's docs/ and build/).
install(PROGRAMS scripts/plot_run.py scripts/plot_sweep.py scripts/plot_compare.py scripts/plot_ablation.py
                 scripts/six_dof_ablation.py scripts/parallel_sweep.sh scripts/slurm_sweep.sh
        DESTINATION ${CMAKE_INSTALL_DATADIR}/racsim/scripts)
install(FILES scripts/_racsim_path.py DESTINATION ${CMAKE_INSTALL_DATADIR}/racsim/scripts)
# The Python package (python/racsim) where Debian's python3 looks: <prefix>/lib/python3/dist-packages
# (for another prefix, PYTHONPATH=<prefix>/lib/python3/dist-packages; the installed scripts find it).
set(RACSIM_PYTHON_DIR "lib/python3/dist-packages" CACHE STRING "install folder of the Python package, under the prefix")
install(DIRECTORY python/racsim DESTINATION ${RACSIM_PYTHON_DIR} FILES_MATCHING PATTERN "*.py" PATTERN __pycache__ EXCLUDE)
include(scripts/packaging/packaging.cmake)

option(RACSIM_BUILD_TESTS "Build the tests" ON)
if(RACSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

option(RACSIM_BUILD_BENCH "Build the benchmarks" ON)
if(RACSIM_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# The scenario loader's fuzz target (scripts/fuzz.sh): a build of its own, with clang.
option(RACSIM_FUZZ "Build the libFuzzer target tests/fuzz (clang; with ASan and UBSan)" OFF)
if(RACSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RACSIM_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang)")
  endif()
  add_subdirectory(tests/fuzz)
endif()
