# The fuzz targets (scripts/fuzz.sh): clang, libFuzzer, ASan and UBSan.
#   scenario_fuzz  the scenario loader (any bytes as a scenario)
#   urdf_fuzz      the URDF reader (any bytes as a serial arm's URDF file)
#   shard_fuzz     the reader of sweep summaries and shards (forged HDF5 objects, merge)
foreach(target scenario_fuzz urdf_fuzz shard_fuzz)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE racsim_lib)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
