# Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
# Cross-cutting tests: the core's units, the loader with deliberately broken
# plugins, scenario runs, determinism, faults, allocations on the tick path.
omniexec_add_test(expr_test SOURCES expr_test.cpp LIBS omniexec_internal omniexec_alloc_counter LABELS unit)
add_subdirectory(plugins)
set(OMNIEXEC_TEST_ENV "OMNIEXEC_PLUGIN_PATH=${PROJECT_BINARY_DIR}/tests/plugins")
function(omniexec_core_test name)
  omniexec_add_test(${name} ${ARGN} LIBS omniexec_internal)
  add_dependencies(${name} omniexec_test_plugins omniexec)
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${OMNIEXEC_TEST_ENV}")
endfunction()
# A test that runs shipped plugins: added only when each of PLUGINS is built,
# so that a plugin folder can be deleted and everything else still builds
# and tests (plugin_removal_test); OPTIONAL_PLUGINS are used where built.
function(omniexec_plugin_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS;PLUGINS;OPTIONAL_PLUGINS" ${ARGN})
  foreach(p ${ARG_PLUGINS})
    if(NOT TARGET omniexec_plugin_${p})
      message(STATUS "omniexec: test ${name} left out: plugin ${p} is not built")
      return()
    endif()
  endforeach()
  set(timeout)
  if(ARG_TIMEOUT)
    set(timeout TIMEOUT ${ARG_TIMEOUT})
  endif()
  omniexec_core_test(${name} SOURCES ${ARG_SOURCES} LABELS "${ARG_LABELS}" ${timeout})
  if(ARG_LIBS)
    target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  endif()
  foreach(p ${ARG_PLUGINS} ${ARG_OPTIONAL_PLUGINS})
    if(TARGET omniexec_plugin_${p})
      add_dependencies(${name} omniexec_plugin_${p})
    endif()
  endforeach()
endfunction()
# Whether every plugin named is built.
function(omniexec_plugins_built out)
  set(${out} TRUE PARENT_SCOPE)
  foreach(p ${ARGN})
    if(NOT TARGET omniexec_plugin_${p})
      set(${out} FALSE PARENT_SCOPE)
    endif()
  endforeach()
endfunction()
set(OMNIEXEC_STACK cvode momentum impedance omni_static)
omniexec_core_test(scheduler_test SOURCES scheduler_test.cpp LABELS unit)
omniexec_core_test(loader_test SOURCES loader_test.cpp LABELS unit)
omniexec_core_test(scenario_test SOURCES scenario_test.cpp LABELS unit)
# stop_if: the run ends at the tick a condition holds (core and CLI).
omniexec_core_test(stop_test SOURCES stop_test.cpp LABELS "unit;cli")
omniexec_core_test(alloc_test SOURCES alloc_test.cpp LABELS "unit;realtime")
target_link_libraries(alloc_test PRIVATE omniexec_alloc_counter)
omniexec_core_test(cli_test SOURCES cli_test.cpp LABELS "unit;cli")
add_dependencies(cli_test omniexec-omniquad)
omniexec_core_test(core_units_test SOURCES core_units_test.cpp LABELS unit)
# Scratch arenas through libomniexec's own operator new (no counting allocator here).
omniexec_core_test(scratch_test SOURCES scratch_test.cpp LABELS "unit;realtime")
# servo-id: fits on cvode plant logs (tests/servo_id_steps.yaml), refusals, the CLI.
omniexec_core_test(servo_id_test SOURCES servo_id_test.cpp LABELS unit)
target_link_libraries(servo_id_test PRIVATE servo_id)
add_dependencies(servo_id_test omniexec-omniquad)
if(TARGET omniexec_plugin_cvode)
  add_dependencies(servo_id_test omniexec_plugin_cvode)
endif()
# wall_push on the Simbody plant too, where it is built.
omniexec_plugin_test(scenario_runs_test SOURCES scenario_runs_test.cpp LABELS "scenario"
  PLUGINS ${OMNIEXEC_STACK} OPTIONAL_PLUGINS simbody)
# hover_step on the cvode and the simbody plant in one process, compared tick by tick.
omniexec_plugin_test(cross_validation_test SOURCES cross_validation_test.cpp LABELS "scenario;slow"
  PLUGINS ${OMNIEXEC_STACK} simbody)
# The paper's single-axis experiment (haptic joystick, mode 2) through the CLI: the MAE table.
omniexec_plugin_test(haptic_scenario_test SOURCES haptic_scenario_test.cpp LABELS "scenario;slow"
  PLUGINS ${OMNIEXEC_STACK} finger rc_admittance)
omniexec_plugins_built(stack_built ${OMNIEXEC_STACK} servo_lag)
if(OMNIEXEC_BUILD_BENCHMARKS AND stack_built)
  find_package(benchmark REQUIRED)
  add_executable(scheduler_bench bench/scheduler_bench.cpp)
  target_link_libraries(scheduler_bench PRIVATE omniexec_internal benchmark::benchmark)
  target_compile_definitions(scheduler_bench PRIVATE OMNIEXEC_TEST_PLUGIN_DIR="${PROJECT_BINARY_DIR}/tests/plugins"
    OMNIEXEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(scheduler_bench omniexec_test_plugins omniexec_plugin_cvode omniexec_plugin_momentum
    omniexec_plugin_impedance omniexec_plugin_omni_static omniexec_plugin_servo_lag)
  if(TARGET omniexec_dds)
    # DdsBridge::on_tick per tick at 1 kHz, native topics and ROS 2 mirrors (numbers only).
    add_executable(dds_tick_bench bench/dds_tick_bench.cpp)
    target_link_libraries(dds_tick_bench PRIVATE omniexec_internal omniexec_dds)
    target_compile_definitions(dds_tick_bench PRIVATE OMNIEXEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_dependencies(dds_tick_bench omniexec_plugin_cvode omniexec_plugin_momentum omniexec_plugin_impedance
      omniexec_plugin_omni_static)
    # A bare Cyclone C-API writer of omniexec/state: the one-way latency floor (tools/dds-latency).
    add_executable(dds_bare_writer bench/dds_bare_writer.cpp)
    target_link_libraries(dds_bare_writer PRIVATE omniexec_dds omniexec_dds_types)
  endif()
endif()
omniexec_core_test(realtime_test SOURCES realtime_test.cpp LABELS "realtime")
add_subdirectory(out_of_tree)
# The Cyclone DDS bridge (core/dds): a C-API reader against the real binary on loopback.
if(TARGET omniexec_dds)
  omniexec_plugin_test(dds_test SOURCES dds_test.cpp LABELS "dds"
    LIBS omniexec_dds omniexec_dds_types CycloneDDS::ddsc omniexec_alloc_counter
    PLUGINS ${OMNIEXEC_STACK} finger rc_admittance servo_lag omni_prio failsafe)
  if(TARGET dds_test)
    add_dependencies(dds_test omniexec-monitor)
  endif()
  # The remote joystick: the executive and omniexec-joystick as two processes
  # (loopback; and two network namespaces where `ip netns add` is permitted).
  omniexec_plugin_test(remote_joystick_test SOURCES remote_joystick_test.cpp LABELS "dds;realtime" TIMEOUT 600
    LIBS omniexec_dds omniexec_dds_types CycloneDDS::ddsc omniexec_alloc_counter
    PLUGINS ${OMNIEXEC_STACK} dds_joystick finger serial_joystick rc_admittance failsafe)
  if(TARGET remote_joystick_test)
    add_dependencies(remote_joystick_test omniexec-joystick)
  endif()
  # Not at the same time as the bridge's tests: a real-time executive beside
  # dds_test's as-fast-as-possible best-effort run costs that one samples.
  # ROS 2 compatibility (dds.ros2): a reader with its own IDL copy of the ROS 2 types.
  idlc_generate(TARGET dds_ros2_reader_types FILES ${CMAKE_CURRENT_SOURCE_DIR}/dds_ros2_reader.idl)
  omniexec_plugin_test(dds_ros2_test SOURCES dds_ros2_test.cpp LABELS "dds"
    LIBS omniexec_dds omniexec_dds_types dds_ros2_reader_types CycloneDDS::ddsc omniexec_alloc_counter
    PLUGINS ${OMNIEXEC_STACK})
  # omniexec-monitor record/latency/errors/help against real runs.
  omniexec_plugin_test(dds_monitor_test SOURCES dds_monitor_test.cpp LABELS "dds" LIBS omniexec_dds
    PLUGINS ${OMNIEXEC_STACK})
  if(TARGET dds_monitor_test)
    add_dependencies(dds_monitor_test omniexec-monitor)
  endif()
  # One DDS test at a time: a real-time executive beside dds_test's
  # as-fast-as-possible best-effort run costs that one samples.
  foreach(t dds_test remote_joystick_test dds_ros2_test dds_monitor_test)
    if(TARGET ${t})
      set_tests_properties(${t} PROPERTIES RESOURCE_LOCK cyclone_dds_processes)
    endif()
  endforeach()
endif()
# Faults and hostile input through the real binary: full disks (tmpfs, where
# mounting is permitted), file size limits, plot text, names, durations,
# non-finite values, FIFOs, planted plugins.
omniexec_plugin_test(faults_test SOURCES faults_test.cpp LABELS "cli;faults"
  PLUGINS ${OMNIEXEC_STACK} finger rc_admittance pid msd servo_lag)
# The control model (scenario model: and mismatch:) against the plant's vehicle.
omniexec_plugin_test(model_test SOURCES model_test.cpp LABELS "scenario;cli" PLUGINS ${OMNIEXEC_STACK})
# The realistic stack: sensors and the ekf in place of the plant's truth (NEES over seeds, determinism).
omniexec_plugin_test(realism_test SOURCES realism_test.cpp LIBS Eigen3::Eigen LABELS "scenario;cli"
  PLUGINS ${OMNIEXEC_STACK} omni_sensors ekf)
# Supervisors: contained faults, events (watchdog test plugin), the failsafe scenarios.
omniexec_plugin_test(supervisor_test SOURCES supervisor_test.cpp LABELS "scenario;cli"
  PLUGINS ${OMNIEXEC_STACK} failsafe rc_admittance OPTIONAL_PLUGINS simbody)
if(TARGET omniexec_plugin_simbody AND TARGET supervisor_test)
  target_compile_definitions(supervisor_test PRIVATE OMNIEXEC_HAVE_SIMBODY=1)
endif()
# The shipped scenarios' outputs against tests/golden/shipped.sha256 (tools/golden).
omniexec_plugin_test(golden_test SOURCES golden_test.cpp LABELS "scenario;golden"
  PLUGINS ${OMNIEXEC_STACK} finger rc_admittance pid msd servo_lag OPTIONAL_PLUGINS simbody)
# core/dds/omniexec_signals.idl mirrors signals.hpp field for field (a check of the text: no DDS).
omniexec_add_test(idl_test SOURCES idl_test.cpp LIBS omniexec_core LABELS unit)
# omniexec envelope (tools/omniexec/envelope_command.cpp) through the CLI.
omniexec_plugin_test(envelope_test SOURCES envelope_test.cpp LABELS unit PLUGINS omni_static omni_prio)
if(TARGET envelope_test)
  add_dependencies(envelope_test omniexec-omniquad)
endif()
# omniexec run's report.html and plots (tools/omniexec/html_report.cpp) through the CLI.
omniexec_core_test(report_test SOURCES report_test.cpp LABELS "unit;cli")
# omniexec sweep (tools/omniexec/sweep_command.cpp) through the CLI.
omniexec_core_test(sweep_test SOURCES sweep_test.cpp LABELS "unit;cli")
omniexec_plugin_test(sweep_scenario_test SOURCES sweep_scenario_test.cpp LABELS "scenario" PLUGINS ${OMNIEXEC_STACK})
# scenarios/sweeps/plugin_swap.yaml: 16 runs, half of them on the Simbody plant (skipped where it is not built).
omniexec_plugin_test(sweep_plugin_swap_test SOURCES sweep_plugin_swap_test.cpp LABELS "scenario;slow"
  PLUGINS ${OMNIEXEC_STACK} pd_geometric OPTIONAL_PLUGINS simbody)
# A plugin folder can be deleted and everything else still builds and tests:
# the tree without any plugin configures (with tests, benchmarks and the
# fuzz build) and every build step has its files.
add_test(NAME plugin_removal_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plugin_removal_test.sh
  ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/plugin_removal)
set_tests_properties(plugin_removal_test PROPERTIES LABELS sdk TIMEOUT 300)
