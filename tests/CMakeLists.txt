find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per library unit, beside its mirror in lib/.
function(racsim_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE racsim_lib GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    RACSIM_BINARY="$<TARGET_FILE:racsim>"
    RACSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(${name} racsim)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

racsim_test(model_test model/rigid_arm_test.cpp model/regressor_test.cpp model/trajectory_test.cpp model/kinematics_test.cpp
            model/task_space_test.cpp
            model/flexible_arm_test.cpp model/serial_arm_test.cpp)
# An independent implementation of the serial arm's dynamics, for this test only.
find_package(orocos_kdl REQUIRED)
racsim_test(kdl_test model/serial_kdl_test.cpp model/kinematics_kdl_test.cpp)
target_include_directories(kdl_test SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(kdl_test PRIVATE ${orocos_kdl_LIBRARIES})

racsim_test(control_test control/tustin_test.cpp control/blocks_test.cpp control/force_blocks_test.cpp control/siso_test.cpp
            control/flex_loop_test.cpp control/coupled_loop_test.cpp)
racsim_test(sim_test sim/integrator_test.cpp sim/noise_test.cpp sim/scheduler_test.cpp sim/simulation_test.cpp
            sim/siso_simulation_test.cpp sim/flex_report_test.cpp sim/serial_simulation_test.cpp sim/ensemble_test.cpp
            sim/contact_test.cpp sim/force_control_test.cpp sim/contact_scenarios_test.cpp)
racsim_test(alloc_test sim/alloc_test.cpp)
racsim_test(io_test io/scenario_yaml_test.cpp io/hdf5_writer_test.cpp io/urdf_reader_test.cpp io/output_file_test.cpp
                   io/hdf5_reader_test.cpp)
racsim_test(cli_test app/cli_test.cpp)
racsim_test(sweep_test sweep/sweep_test.cpp sweep/ensemble_sweep_test.cpp sweep/sample_test.cpp)
racsim_test(design_test design/design_test.cpp design/contact_ablation_test.cpp)
racsim_test(analysis_test analysis/analysis_test.cpp analysis/force_loop_test.cpp)

# The thesis's claims on the thesis scenarios (ctest -L thesis).
add_executable(thesis_test thesis/thesis_claims_test.cpp)
target_link_libraries(thesis_test PRIVATE racsim_lib GTest::gtest GTest::gtest_main)
target_compile_definitions(thesis_test PRIVATE RACSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(thesis_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS thesis)

# The plotting script draws a PNG from a real run (needs Debian's python3-h5py, -matplotlib).
add_test(NAME plot_run_script
  COMMAND ${CMAKE_COMMAND} -E env MPLBACKEND=Agg
          sh -c "cd \"$1\" && \"$2\" run \"$3\" --set duration=1 -q -o plot_test.h5 && /usr/bin/python3 \"$4\" plot_test.h5 -o plot_test.png && test -s plot_test.png"
          sh ${CMAKE_CURRENT_BINARY_DIR} $<TARGET_FILE:racsim>
          ${CMAKE_SOURCE_DIR}/scenarios/thesis/ch3_slotine_single_zero.yaml ${CMAKE_SOURCE_DIR}/scripts/plot_run.py)
# The same on six joints (its own branch of the script: many joints, many parameters).
add_test(NAME plot_run_script_six_joints
  COMMAND ${CMAKE_COMMAND} -E env MPLBACKEND=Agg
          sh -c "cd \"$1\" && \"$2\" run \"$3\" --set duration=0.2 --set 'expect={}' -q -o plot_test6.h5 && /usr/bin/python3 \"$4\" plot_test6.h5 --deg -o plot_test6.png && test -s plot_test6.png"
          sh ${CMAKE_CURRENT_BINARY_DIR} $<TARGET_FILE:racsim>
          ${CMAKE_SOURCE_DIR}/scenarios/serial/puma560_slotine_li.yaml ${CMAKE_SOURCE_DIR}/scripts/plot_run.py)

# Every committed figure is current (issue 21): its scripts and data are those scripts/make_figures.sh
# drew it from (docs/figures/MANIFEST, scripts/figure_manifest.py). A script or data file changed
# without the figure fails, naming the figure and the command that regenerates it.
add_test(NAME figures_are_current COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/figure_manifest.py --check)

# The hostile-input corpus (tests/hostile, docs/reliability.md): every case exits as stated,
# says what it should, where, and writes nothing. Two shards run side by side.
foreach(shard 1 2)
  add_test(NAME hostile_corpus_${shard}of2
           COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/hostile/run_corpus.py --racsim $<TARGET_FILE:racsim>
                   --shard ${shard}/2 -j 1)
endforeach()
# The second corpus (issue 20: the URDF reader, forged HDF5 shards, the command line's values).
add_test(NAME hostile_corpus2
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/hostile/run_corpus.py --racsim $<TARGET_FILE:racsim>
                 --cases ${CMAKE_SOURCE_DIR}/tests/hostile/cases2.jsonl -j 1)
# The committed corpora are what their generators write (no hand edits that regeneration would lose).
foreach(corpus "" 2)
  add_test(NAME hostile_corpus${corpus}_is_current
    COMMAND sh -c "/usr/bin/python3 \"$1\"/make_corpus$3.py \"$2\"/cases$3.jsonl >/dev/null && cmp \"$1\"/cases$3.jsonl \"$2\"/cases$3.jsonl"
            sh ${CMAKE_SOURCE_DIR}/tests/hostile ${CMAKE_CURRENT_BINARY_DIR} "${corpus}")
endforeach()

# Fault injection on the outputs: disk full, a read-only folder, SIGKILL of run and sweep
# (tests/faults; a small tmpfs when the test may mount one, else an LD_PRELOAD library).
add_library(fault_inject SHARED faults/fault_inject.c)
target_link_libraries(fault_inject PRIVATE dl)
add_test(NAME fault_injection
  COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/faults/fault_injection.py --racsim $<TARGET_FILE:racsim>
          --preload $<TARGET_FILE:fault_inject> --scenario ${CMAKE_SOURCE_DIR}/scenarios/thesis/ch3_slotine_single_zero.yaml)
set_tests_properties(fault_injection PROPERTIES RUN_SERIAL TRUE TIMEOUT 300 SKIP_RETURN_CODE 77)

# Every shipped scenario passes `racsim check`, and `racsim run` meets its own
# expect: section (exit 0): the CI gate on the thesis reproductions. A scenario whose
# expect: has an `ensemble:` section is a noisy claim: it is run over the seeds that section
# states (`racsim run --seeds expect`, which fails when the scenario states none: a
# scenario that mentions `ensemble:` is never run on one seed alone), every member meeting
# the per-run statements and the ensemble its `ensemble:` statements.
file(GLOB_RECURSE RACSIM_SCENARIOS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/scenarios/*.yaml)
foreach(scenario ${RACSIM_SCENARIOS})
  get_filename_component(stem ${scenario} NAME_WE)
  add_test(NAME scenario_check_${stem} COMMAND racsim check ${scenario})
  file(READ ${scenario} text)
  set(seeds "")
  if(text MATCHES "ensemble:")
    set(seeds --seeds expect -j 2)
  endif()
  add_test(NAME scenario_run_${stem}
           COMMAND racsim run ${scenario} -q ${seeds} -o ${CMAKE_CURRENT_BINARY_DIR}/scenario_${stem}.h5)
  set_tests_properties(scenario_run_${stem} PROPERTIES LABELS thesis)
  if(seeds)
    set_tests_properties(scenario_run_${stem} PROPERTIES PROCESSORS 2)  # its own 2 workers
  endif()
endforeach()

# Sharding through GNU parallel, merged, equals the unsharded sweep.
add_test(NAME sweep_shards_gnu_parallel
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep/shards_parallel.sh $<TARGET_FILE:racsim>
                 ${CMAKE_SOURCE_DIR}/scenarios/thesis/ch3_slotine_dual_zero_P5.yaml)
# The sharding script itself: any grid syntax, relative paths, resumable after a kill.
add_test(NAME parallel_sweep_script
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep/parallel_sweep_script.sh $<TARGET_FILE:racsim>
                 ${CMAKE_SOURCE_DIR}/scenarios/thesis/ch3_slotine_dual_zero_P5.yaml ${CMAKE_SOURCE_DIR}/scripts/parallel_sweep.sh)
# A sweep on a real single-node Slurm (munged, slurmctld, slurmd started and stopped by the
# test): 0-based and non-contiguous arrays, merged by a dependent job.
add_test(NAME slurm_single_node
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster/slurm_single_node.sh $<TARGET_FILE:racsim>
                 ${CMAKE_SOURCE_DIR}/scenarios/thesis/ch3_slotine_dual_zero_P5.yaml ${CMAKE_SOURCE_DIR}/scripts/slurm_sweep.sh)
set_tests_properties(slurm_single_node PROPERTIES RUN_SERIAL TRUE TIMEOUT 300)
# The same at 100 array tasks (two runs each) and their merge: the largest array this 2-core
# machine runs in reasonable time (docs/scale.md).
add_test(NAME slurm_single_node_100_tasks
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster/slurm_single_node.sh $<TARGET_FILE:racsim>
                 ${CMAKE_SOURCE_DIR}/scenarios/thesis/ch3_slotine_dual_zero_P5.yaml ${CMAKE_SOURCE_DIR}/scripts/slurm_sweep.sh
                 0-99 "lin(15,25,40)")
set_tests_properties(slurm_single_node_100_tasks PROPERTIES RUN_SERIAL TRUE TIMEOUT 900)
# cmake --install, find_package(racsim) from another project, and the .deb from cpack.
add_test(NAME install_and_package
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/install_and_package.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(install_and_package PROPERTIES RUN_SERIAL TRUE TIMEOUT 600)
# The sharding script's multi-host form through a real sshd on 127.0.0.1 (started and stopped by the test).
add_test(NAME parallel_sweep_over_ssh
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster/parallel_ssh.sh $<TARGET_FILE:racsim>
                 ${CMAKE_SOURCE_DIR}/scenarios/thesis/ch3_slotine_dual_zero_P5.yaml ${CMAKE_SOURCE_DIR}/scripts/parallel_sweep.sh)
set_tests_properties(parallel_sweep_over_ssh PROPERTIES RUN_SERIAL TRUE TIMEOUT 300)

# Both kinds of output file (logging.compression none, the default, and deflate) open in the
# standard tools without plugins: h5dump reads a dataset of each, h5py (Debian's) every dataset.
add_test(NAME output_opens_in_h5dump_and_h5py
  COMMAND sh -c "cd \"$1\" && for c in none deflate; do \"$2\" run --set duration=1 --set logging.compression=$c -q -o open_$c.h5 && h5dump -d /plant/q open_$c.h5 >/dev/null && /usr/bin/python3 -c \"import h5py, sys; f = h5py.File(sys.argv[1], 'r'); f.visititems(lambda n, o: o[()] if isinstance(o, h5py.Dataset) else None); assert f['time'].shape == (501,)\" open_$c.h5 || exit 1; done"
          sh ${CMAKE_CURRENT_BINARY_DIR} $<TARGET_FILE:racsim>)

# How the executable is linked (lib/cmake/link_deps.cmake): HDF5's ROS3 driver must not bring
# libcurl (and its 30-odd libraries) back into the start-up; with RACSIM_STATIC the
# executable is static, so the loader has nothing to load.
# (A dynamic build, RACSIM_STATIC=OFF as the sanitizers' build, links Debian's libhdf5 and its curl.)
if(RACSIM_STATIC)
  add_test(NAME linkage_no_libcurl
           COMMAND sh -c "ldd \"$1\" 2>&1 | grep -E 'libcurl|libgnutls|libkrb5|libldap' && exit 1 || exit 0"
                   sh $<TARGET_FILE:racsim>)
  add_test(NAME linkage_static_executable
           COMMAND sh -c "LC_ALL=C ldd \"$1\" 2>&1 | grep -q 'not a dynamic executable'" sh $<TARGET_FILE:racsim>)
endif()

add_test(NAME tune_resume_after_kill
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/design/tune_resume_kill.sh $<TARGET_FILE:racsim>
                 ${CMAKE_SOURCE_DIR}/scenarios/design/pd_double_integrator.yaml)
set_tests_properties(tune_resume_after_kill PROPERTIES TIMEOUT 300)
add_test(NAME tune_ch6_beats_the_grid_gains
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/design/tune_ch6_small.sh $<TARGET_FILE:racsim>
                 ${CMAKE_SOURCE_DIR}/scenarios/thesis/ch6_case_b_tuned.yaml)
set_tests_properties(tune_ch6_beats_the_grid_gains PROPERTIES TIMEOUT 300)
# The Python side (issue 11): the netCDF-4 layout as xarray (h5netcdf), pandas and pint read it,
# and the package python/racsim, imported from the source tree. pytest and the readers come
# from scripts/bootstrap.sh; a missing module is a failure, not a skip.
# RACSIM_DESCRIBE: what git describe said when this build was configured (its racsim --version).
add_test(NAME python_readers_and_package
         COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python
                 --ignore=${CMAKE_CURRENT_SOURCE_DIR}/python/pip_install)
set_tests_properties(python_readers_and_package PROPERTIES TIMEOUT 300
  ENVIRONMENT "RACSIM=$<TARGET_FILE:racsim>;RACSIM_SOURCE=${CMAKE_SOURCE_DIR};PYTHONPATH=${CMAKE_SOURCE_DIR}/python;RACSIM_DESCRIBE=${RACSIM_GIT_DESCRIBE}")
# `pip install ./python` into a venv (--system-site-packages, offline) and the installed package
# imported and run (issue 21). It builds in python/ (build/, racsim.egg-info/: git-ignored).
add_test(NAME python_pip_install_in_venv
         COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/pip_install)
set_tests_properties(python_pip_install_in_venv PROPERTIES TIMEOUT 300
  ENVIRONMENT "RACSIM=$<TARGET_FILE:racsim>;RACSIM_SOURCE=${CMAKE_SOURCE_DIR}")
