# Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
# The libFuzzer harnesses (OMNIEXEC_FUZZ=ON, clang; docs/fuzzing.md). Every
# target of this build already has -fsanitize=fuzzer-no-link,address,undefined
# (top-level CMakeLists.txt); the harness programs link libFuzzer's main.
#
# ctest, label fuzz:
#   fuzz_seeds                 writes the seed corpora made from the shipped files (fuzz_seeds.cpp)
#   fuzz_<name>_regressions    every seed, hand-written seed and regression input once
#   fuzz_<name>                fuzzes for OMNIEXEC_FUZZ_SECONDS_<name> seconds (fixed -seed)
#   fuzz_<name>_pending        the regression inputs of bugs still being fixed elsewhere
#                              (regressions/<name>/PENDING; DISABLED)
# tools/fuzz configures, builds and runs this; tools/fuzz NAME SECONDS fuzzes longer.

set(OMNIEXEC_FUZZ_HARNESSES scenario expr vehicle serial_frame dds_sample)
# Seconds each harness fuzzes in the ctest run: the five together stay under
# five minutes on two cores (ctest -j2: about half of the sum in wall time).
set(OMNIEXEC_FUZZ_SECONDS_scenario 60 CACHE STRING "fuzz_scenario: seconds")
set(OMNIEXEC_FUZZ_SECONDS_expr 40 CACHE STRING "fuzz_expr: seconds")
set(OMNIEXEC_FUZZ_SECONDS_vehicle 40 CACHE STRING "fuzz_vehicle: seconds")
set(OMNIEXEC_FUZZ_SECONDS_serial_frame 30 CACHE STRING "fuzz_serial_frame: seconds")
set(OMNIEXEC_FUZZ_SECONDS_dds_sample 30 CACHE STRING "fuzz_dds_sample: seconds")

set(OMNIEXEC_FUZZ_WORK_DIR ${PROJECT_BINARY_DIR}/fuzz)
# The plugins the scenario and vehicle harnesses validate against: every plugin of this
# build but the drivers whose configure() does I/O (a serial device, a DDS
# domain). Copies, two levels below lib/ as the plugins' run path expects.
set(OMNIEXEC_FUZZ_PLUGIN_DIR ${PROJECT_BINARY_DIR}/lib/omniexec/fuzz-plugins)
set(OMNIEXEC_FUZZ_PLUGINS cvode msd simbody pid impedance pd_geometric momentum omni_static servo_lag finger
  rc_admittance)

function(omniexec_fuzz_harness name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  set(target fuzz_${name})
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${target} PRIVATE OMNIEXEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  list(APPEND OMNIEXEC_FUZZ_TARGETS ${target})
  set(OMNIEXEC_FUZZ_TARGETS ${OMNIEXEC_FUZZ_TARGETS} PARENT_SCOPE)
endfunction()

set(OMNIEXEC_FUZZ_TARGETS "")
# scenario and vehicle: through load_scenario() and the Executive, against
# the plugins of fuzz_plugins below.
omniexec_fuzz_harness(scenario SOURCES scenario_fuzz.cpp LIBS omniexec_internal)
omniexec_fuzz_harness(vehicle SOURCES vehicle_fuzz.cpp LIBS omniexec_internal)
foreach(t fuzz_scenario fuzz_vehicle)
  target_compile_definitions(${t} PRIVATE OMNIEXEC_FUZZ_PLUGIN_DIR="${OMNIEXEC_FUZZ_PLUGIN_DIR}")
endforeach()
if(TARGET omniexec_dds)  # and the dds: section's checks (dds_check)
  target_link_libraries(fuzz_scenario PRIVATE omniexec_dds CycloneDDS::ddsc)
  target_compile_definitions(fuzz_scenario PRIVATE OMNIEXEC_FUZZ_WITH_DDS=1)
endif()
omniexec_fuzz_harness(expr SOURCES expr_fuzz.cpp LIBS omniexec_internal)
set(serial_dir ${PROJECT_SOURCE_DIR}/plugins/driver/serial_joystick)
if(TARGET omniexec_plugin_serial_joystick)
  omniexec_fuzz_harness(serial_frame SOURCES serial_frame_fuzz.cpp ${serial_dir}/frame_parser.cpp)
  target_include_directories(fuzz_serial_frame PRIVATE ${serial_dir})
else()
  list(REMOVE_ITEM OMNIEXEC_FUZZ_HARNESSES serial_frame)
endif()
set(dds_dir ${PROJECT_SOURCE_DIR}/plugins/driver/dds_joystick)
if(TARGET omniexec_dds_types AND TARGET omniexec_plugin_dds_joystick)
  omniexec_fuzz_harness(dds_sample SOURCES dds_sample_fuzz.cpp LIBS omniexec_dds_types CycloneDDS::ddsc)
  target_include_directories(fuzz_dds_sample PRIVATE ${dds_dir})
else()
  message(WARNING "OMNIEXEC_FUZZ: no Cyclone DDS, so no dds_sample harness")
  list(REMOVE_ITEM OMNIEXEC_FUZZ_HARNESSES dds_sample)
endif()

# The seed generator (not a harness: a plain program, also instrumented).
add_executable(fuzz_seeds fuzz_seeds.cpp)
if(TARGET omniexec_plugin_serial_joystick)
  target_sources(fuzz_seeds PRIVATE ${serial_dir}/frame_parser.cpp)
  target_include_directories(fuzz_seeds PRIVATE ${serial_dir})
  target_compile_definitions(fuzz_seeds PRIVATE OMNIEXEC_FUZZ_SERIAL=1)
endif()
target_link_libraries(fuzz_seeds PRIVATE yaml-cpp)
if(TARGET omniexec_dds_types)
  target_link_libraries(fuzz_seeds PRIVATE omniexec_dds_types CycloneDDS::ddsc)
endif()

# The plugin folder of the scenario harness, refreshed at every build.
set(copy_commands COMMAND ${CMAKE_COMMAND} -E make_directory ${OMNIEXEC_FUZZ_PLUGIN_DIR})
set(fuzz_plugin_targets "")
foreach(p ${OMNIEXEC_FUZZ_PLUGINS})
  if(TARGET omniexec_plugin_${p})
    list(APPEND copy_commands COMMAND ${CMAKE_COMMAND} -E copy_if_different
      $<TARGET_FILE:omniexec_plugin_${p}> ${OMNIEXEC_FUZZ_PLUGIN_DIR}/)
    list(APPEND fuzz_plugin_targets omniexec_plugin_${p})
  endif()
endforeach()
# Only their configure() runs here: built at -O0, which halves this build's
# time (Eigen-heavy code under ASan), but for omni_static, whose configure()
# (pseudo-inverses of the allocation matrices) would be most of every
# vehicle-harness run at -O0.
foreach(t ${fuzz_plugin_targets} omniexec_simbody_vehicle)
  if(TARGET ${t} AND NOT t STREQUAL omniexec_plugin_omni_static)
    target_compile_options(${t} PRIVATE -O0)
  endif()
endforeach()
add_custom_target(fuzz_plugins ${copy_commands} DEPENDS ${fuzz_plugin_targets} VERBATIM
  COMMENT "Plugins for the scenario fuzz harness in ${OMNIEXEC_FUZZ_PLUGIN_DIR}")
add_dependencies(fuzz_scenario fuzz_plugins)
add_dependencies(fuzz_vehicle fuzz_plugins)

# Everything the fuzz tests need: `cmake --build B --target fuzz` (tools/fuzz).
add_custom_target(fuzz DEPENDS ${OMNIEXEC_FUZZ_TARGETS} fuzz_seeds fuzz_plugins)

set(runner ${CMAKE_CURRENT_SOURCE_DIR}/run)
add_test(NAME fuzz_seeds COMMAND fuzz_seeds ${PROJECT_SOURCE_DIR} ${OMNIEXEC_FUZZ_WORK_DIR}/seeds)
set_tests_properties(fuzz_seeds PROPERTIES LABELS fuzz FIXTURES_SETUP fuzz_seeds TIMEOUT 60)
foreach(name ${OMNIEXEC_FUZZ_HARNESSES})
  set(args ${name} $<TARGET_FILE:fuzz_${name}> ${PROJECT_SOURCE_DIR} ${OMNIEXEC_FUZZ_WORK_DIR})
  add_test(NAME fuzz_${name}_regressions COMMAND ${runner} regress ${args})
  add_test(NAME fuzz_${name} COMMAND ${runner} fuzz ${args} ${OMNIEXEC_FUZZ_SECONDS_${name}})
  # The runner's own time limit on top of the fuzzing time: loading and
  # running the corpus, the final pass.
  math(EXPR limit "${OMNIEXEC_FUZZ_SECONDS_${name}} + 120")
  set_tests_properties(fuzz_${name}_regressions fuzz_${name} PROPERTIES
    LABELS fuzz FIXTURES_REQUIRED fuzz_seeds TIMEOUT ${limit})
  # Regression inputs of bugs still being fixed elsewhere (listed in
  # regressions/<name>/PENDING): a test of their own, disabled until the
  # list is empty (then delete the file).
  set(pending ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}/PENDING)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})  # a new PENDING file: configure again
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()
  if(EXISTS ${pending})
    add_test(NAME fuzz_${name}_pending COMMAND ${runner} pending ${args})
    set_tests_properties(fuzz_${name}_pending PROPERTIES LABELS fuzz TIMEOUT 120 DISABLED TRUE)
  endif()
endforeach()
