# How racsim links its libraries (docs/performance.md, "Start-up").
#
# Debian's libhdf5_serial.so pulls in 35 shared libraries (curl, gnutls, krb5,
# ldap for its ROS3 driver) and the loader's relocations and page faults cost a
# `racsim --version` 26 ms of a 30-ms process. With RACSIM_STATIC (the default)
# HDF5 (with its high-level library libhdf5_hl for the dimension scales) and its
# filters (szip/libaec, zlib), yaml-cpp and Boost.Program_options
# are linked from the static archives that their -dev packages ship. Nothing
# racsim calls reaches HDF5's ROS3 or HDFS drivers, so their objects (and the
# curl and libcrypto references in them) stay out of the link: the extra
# libraries that h5cc reports for them are not linked at all, and if a future
# HDF5 needed them the link would fail, loudly.
#
# TinyXML (the URDF reader) likewise, and the racsim executable itself is then
# linked -static: with no shared library at all, the loader has nothing to map
# or relocate (`racsim --version`: 180 page faults with the static archives above
# but glibc and libstdc++ shared, 40-odd fully static).
#
# Defines the interface targets racsim_hdf5, racsim_yaml_cpp and racsim_tinyxml; RACSIM_STATIC is
# the option declared in the top CMakeLists.txt (before Boost is found).
#
# The same file is installed beside racsimConfig.cmake (as racsimDependencies.cmake): there,
# with RACSIM_DEPS_IMPORTED set, find_package(racsim) makes the same choice on the consumer's
# machine and defines the imported targets racsim::hdf5, racsim::yaml_cpp and racsim::tinyxml
# that the exported racsim::racsim names, so no path of the build machine is in the
# installed CMake package (it is relocatable).

if(RACSIM_DEPS_IMPORTED)
  set(_p racsim::)
  set(_kind INTERFACE IMPORTED)
else()
  set(_p racsim_)
  set(_kind INTERFACE)
endif()
add_library(${_p}hdf5 ${_kind})
target_include_directories(${_p}hdf5 SYSTEM INTERFACE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(${_p}hdf5 INTERFACE ${HDF5_DEFINITIONS})
add_library(${_p}yaml_cpp ${_kind})
add_library(${_p}tinyxml ${_kind})

if(RACSIM_STATIC)
  # The static archive beside the shared libhdf5 that FindHDF5 found (Debian: .../hdf5/serial/).
  set(_hdf5_so "${HDF5_C_LIBRARY_hdf5}")
  if(NOT _hdf5_so)
    list(GET HDF5_C_LIBRARIES 0 _hdf5_so)
  endif()
  get_filename_component(_hdf5_dir "${_hdf5_so}" DIRECTORY)
  find_library(RACSIM_HDF5_A NAMES libhdf5.a HINTS "${_hdf5_dir}" NO_DEFAULT_PATH)
  find_library(RACSIM_HDF5_HL_A NAMES libhdf5_hl.a HINTS "${_hdf5_dir}" NO_DEFAULT_PATH)
  find_library(RACSIM_SZ_A NAMES libsz.a)
  find_library(RACSIM_AEC_A NAMES libaec.a)
  find_library(RACSIM_Z_A NAMES libz.a)
  find_library(RACSIM_YAML_CPP_A NAMES libyaml-cpp.a)
  find_library(RACSIM_TINYXML_A NAMES libtinyxml.a)
  foreach(a RACSIM_HDF5_HL_A RACSIM_HDF5_A RACSIM_SZ_A RACSIM_AEC_A RACSIM_Z_A RACSIM_YAML_CPP_A RACSIM_TINYXML_A)
    if(NOT ${a})
      message(FATAL_ERROR "RACSIM_STATIC: ${a} not found (libhdf5-dev, libaec-dev, zlib1g-dev, libyaml-cpp-dev, "
                          "libtinyxml-dev ship these archives); configure with -DRACSIM_STATIC=OFF to link the shared libraries")
    endif()
  endforeach()
  find_package(Threads REQUIRED)
  # libhdf5_hl before libhdf5: the static linker resolves left to right.
  target_link_libraries(${_p}hdf5 INTERFACE ${RACSIM_HDF5_HL_A} ${RACSIM_HDF5_A} ${RACSIM_SZ_A} ${RACSIM_AEC_A} ${RACSIM_Z_A}
                                              Threads::Threads ${CMAKE_DL_LIBS} m)
  get_target_property(_yaml_inc yaml-cpp INTERFACE_INCLUDE_DIRECTORIES)
  if(_yaml_inc)
    target_include_directories(${_p}yaml_cpp SYSTEM INTERFACE ${_yaml_inc})
  endif()
  target_link_libraries(${_p}yaml_cpp INTERFACE ${RACSIM_YAML_CPP_A})
  target_link_libraries(${_p}tinyxml INTERFACE ${RACSIM_TINYXML_A})
else()
  target_link_libraries(${_p}hdf5 INTERFACE ${HDF5_HL_LIBRARIES} ${HDF5_C_LIBRARIES})
  target_link_libraries(${_p}yaml_cpp INTERFACE yaml-cpp)
  target_link_libraries(${_p}tinyxml INTERFACE tinyxml)
endif()
unset(_p)
unset(_kind)

# The executable: fully static (see above); the tests and benchmarks link the
# same archives but glibc and libstdc++ as usual.
function(racsim_static_executable target)
  if(RACSIM_STATIC)
    target_link_options(${target} PRIVATE -static)
  endif()
endfunction()
