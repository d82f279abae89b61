# The two Debian packages, `cpack -G DEB` in the build folder (tests/install/install_and_package.sh
# builds them, runs lintian on them and checks what they hold):
#   racsim         the executable, its man page and bash completion, the scenarios, the docs,
#                  the scripts and the Python package (install component `runtime`)
#   libracsim-dev  libracsim.a, its headers and the relocatable CMake package behind
#                  find_package(racsim) (install component `dev`)
# Included from the top CMakeLists.txt after the install rules.
set(_pkg ${CMAKE_SOURCE_DIR}/scripts/packaging)

# ---- the version: git's, so that every commit has its own and a later one sorts after it -------
# From a tag vX.Y.Z: RACSIM_VERSION (X.Y.Z, or X.Y.Z+N.gHASH[.dirty] N commits after it); without
# a tag: PROJECT_VERSION+gitN.gHASH[.dirty], N the commits in the history; outside git: PROJECT_VERSION.
if(RACSIM_VERSION MATCHES "^[0-9]+\\.[0-9]+\\.[0-9]+(\\+[0-9]+\\.g[0-9a-f]+(\\.dirty)?)?$")
  set(RACSIM_DEB_VERSION ${RACSIM_VERSION})
else()
  execute_process(COMMAND git rev-list --count HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                  OUTPUT_VARIABLE _count OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _rc)
  if(_rc EQUAL 0 AND RACSIM_GIT_DESCRIBE MATCHES "^([0-9a-f]+)(-dirty)?$")
    set(RACSIM_DEB_VERSION "${PROJECT_VERSION}+git${_count}.g${CMAKE_MATCH_1}")
    if(CMAKE_MATCH_2)
      string(APPEND RACSIM_DEB_VERSION ".dirty")
    endif()
  else()
    set(RACSIM_DEB_VERSION ${PROJECT_VERSION})
  endif()
endif()
# The commit's date: the Debian changelog's date and the man page's (reproducible packages).
execute_process(COMMAND git log -1 --format=%ct WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE RACSIM_SOURCE_DATE_EPOCH OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT RACSIM_SOURCE_DATE_EPOCH MATCHES "^[0-9]+$")
  string(TIMESTAMP RACSIM_SOURCE_DATE_EPOCH "%s" UTC)
endif()
execute_process(COMMAND date -u -R -d @${RACSIM_SOURCE_DATE_EPOCH} OUTPUT_VARIABLE RACSIM_DEB_DATE
                OUTPUT_STRIP_TRAILING_WHITESPACE)

# ---- the maintainer: Debian's DEBFULLNAME and DEBEMAIL, else git's user.name and user.email, else
# the author of the newest commit (a clone on a machine without a git identity) ----------------
if(NOT RACSIM_DEB_MAINTAINER)
  set(_name "$ENV{DEBFULLNAME}")
  set(_mail "$ENV{DEBEMAIL}")
  if(NOT _name OR NOT _mail)
    execute_process(COMMAND git config user.name WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                    OUTPUT_VARIABLE _name OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    execute_process(COMMAND git config user.email WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                    OUTPUT_VARIABLE _mail OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  endif()
  if(NOT _name OR NOT _mail MATCHES "^[^@ ]+@[^@ ]+\\.[^@ ]+$")  # no identity here: the newest commit's author
    execute_process(COMMAND git log -1 --format=%an WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                    OUTPUT_VARIABLE _name OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    execute_process(COMMAND git log -1 --format=%ae WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                    OUTPUT_VARIABLE _mail OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  endif()
  if(_name AND _mail MATCHES "^[^@ ]+@[^@ ]+\\.[^@ ]+$")
    set(RACSIM_DEB_MAINTAINER "${_name} <${_mail}>" CACHE STRING "the Maintainer field of the .deb packages")
  else()
    message(STATUS "racsim packages: no maintainer (set DEBFULLNAME and DEBEMAIL, or -DRACSIM_DEB_MAINTAINER=...)")
    set(RACSIM_DEB_MAINTAINER "The racsim developers <racsim@localhost>")  # lintian: an error
  endif()
endif()

# ---- what the packages hold beside the install rules of lib/, app/ and the top ----------------
# Debian's copyright (DEP-5) and changelog in each package's doc folder.
configure_file(${_pkg}/changelog.in ${CMAKE_BINARY_DIR}/packaging/changelog @ONLY)
execute_process(COMMAND gzip -9n -c ${CMAKE_BINARY_DIR}/packaging/changelog
                OUTPUT_FILE ${CMAKE_BINARY_DIR}/packaging/changelog.gz)
foreach(p racsim libracsim-dev)
  if(p STREQUAL racsim)
    set(_component runtime)
  else()
    set(_component dev)
  endif()
  install(FILES ${_pkg}/copyright ${CMAKE_BINARY_DIR}/packaging/changelog.gz
          DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/${p} COMPONENT ${_component})
endforeach()
install(FILES ${_pkg}/racsim.bash-completion RENAME racsim
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions COMPONENT runtime)
install(FILES ${_pkg}/racsim.lintian-overrides RENAME racsim
        DESTINATION ${CMAKE_INSTALL_DATADIR}/lintian/overrides COMPONENT runtime)
# The man page, from the built executable's --help (help2man: scripts/bootstrap.sh --tests installs
# it): built with every target, or by `cmake --install` after `--target racsim` alone.
find_program(RACSIM_HELP2MAN help2man)
if(RACSIM_HELP2MAN)
  set(_man ${CMAKE_BINARY_DIR}/packaging/racsim.1.gz)
  set(_make_man ${CMAKE_COMMAND} -E env SOURCE_DATE_EPOCH=${RACSIM_SOURCE_DATE_EPOCH}
                ${_pkg}/make_manpage.sh $<TARGET_FILE:racsim> ${_man})
  add_custom_command(OUTPUT ${_man} COMMAND ${_make_man} DEPENDS racsim ${_pkg}/make_manpage.sh VERBATIM)
  add_custom_target(racsim_manpage ALL DEPENDS ${_man})
  string(REPLACE ";" " " _make_man "${_make_man}")
  install(CODE "if(NOT EXISTS \"${_man}\")\n  execute_process(COMMAND ${_make_man} COMMAND_ERROR_IS_FATAL ANY)\nendif()"
          COMPONENT runtime)
  install(FILES ${_man} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT runtime)
else()
  message(STATUS "racsim packages: help2man not found, no man page")
endif()

# ---- CPack ------------------------------------------------------------------------------------
set(CPACK_PACKAGE_NAME racsim)
set(CPACK_PACKAGE_VERSION ${RACSIM_DEB_VERSION})
set(CPACK_PACKAGE_CONTACT "${RACSIM_DEB_MAINTAINER}")
set(CPACK_RESOURCE_FILE_LICENSE ${CMAKE_SOURCE_DIR}/LICENSE)
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)  # the executable: 9.7 MB with its symbols
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime dev)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # racsim_<version>_amd64.deb, libracsim-dev_<version>_amd64.deb
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)

set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME racsim)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SECTION science)
set(CPACK_DEBIAN_RUNTIME_DESCRIPTION "batch simulator of robust adaptive control of robot manipulators
racsim simulates the control laws of a 1990 thesis on robust adaptive
trajectory control as a digital controller, with explicit sampling,
zero-order hold and one-sample delays, on the thesis's two-link PUMA 560
arm or on any serial arm of up to 8 joints read from a URDF file or a DH
table, rigid or with flexible joints. Every run writes an HDF5 (netCDF-4)
log of tracking errors, inputs and parameter estimates.
.
Its commands run a YAML scenario, sweep a grid of variations in parallel
worker processes, search a stability bound by bisection, analyze the
loop's stability along its run, tune gains (CMA-ES) and remove
compensators one by one. The package holds the thesis's scenarios, the
documentation, the plotting and sweep scripts, and the Python package
racsim, which reads the files into xarray and pandas and runs racsim.")
# The static executable needs no library (dpkg-shlibdeps finds none); a dynamic build's
# libraries are found by dpkg-shlibdeps. python3 and the modules the Python package imports.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS "python3, python3-numpy, python3-h5py, python3-xarray, python3-pandas")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_RECOMMENDS "python3-matplotlib, python3-h5netcdf, hdf5-tools")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SUGGESTS "python3-pint, parallel, slurm-client, libracsim-dev")

set(CPACK_DEBIAN_DEV_PACKAGE_NAME libracsim-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEV_DESCRIPTION "robust adaptive control of robot manipulators (static library)
racsim simulates the control laws of a 1990 thesis on robust adaptive
trajectory control of robot manipulators as a digital controller, on the
thesis's two-link arm or on any serial arm of up to 8 joints.
.
This package holds libracsim.a, its C++17 headers and the CMake package:
find_package(racsim) and target_link_libraries(app PRIVATE racsim::racsim)
load scenarios, simulate them and write their HDF5 files from another
program.")
# What find_package(racsim) finds and links (lib/cmake/racsimConfig.cmake.in).
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS
    "libeigen3-dev, libyaml-cpp-dev, libhdf5-dev, libaec-dev, zlib1g-dev, libtinyxml-dev")
set(CPACK_DEBIAN_DEV_PACKAGE_SUGGESTS "racsim, cmake")
include(CPack)
