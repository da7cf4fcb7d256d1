# Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
# What the command-line tools share: exit codes, atomic output files, gnuplot
# without a shell (tools/common).
add_library(omniexec_tool_support STATIC common/output.cpp common/gnuplot.cpp)
target_include_directories(omniexec_tool_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)

# omniexec: the generic executive's command (run, check, plugins, timing, sweep); no vehicle code.
add_executable(omniexec omniexec/main.cpp omniexec/commands.cpp omniexec/timing_command.cpp omniexec/report.cpp
  omniexec/html_report.cpp omniexec/sweep_command.cpp)
target_link_libraries(omniexec PRIVATE omniexec_internal omniexec_tool_support CLI11::CLI11)
target_compile_definitions(omniexec PRIVATE OMNIEXEC_VERSION_STRING="${PROJECT_VERSION}"
  OMNIEXEC_DEFAULT_TIMING_SCENARIO="scenarios/hover_step.yaml")
# The DDS bridge (core/dds): the scenario's dds: section works when built.
if(TARGET omniexec_dds)
  target_link_libraries(omniexec PRIVATE omniexec_dds)
  target_compile_definitions(omniexec PRIVATE OMNIEXEC_WITH_DDS=1)
  add_subdirectory(monitor)
  add_subdirectory(joystick)
endif()
install(TARGETS omniexec RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# omniexec-omniquad: the OmniQuad vehicle's tools, envelope (docs/envelope.md)
# and servo-id (docs/servo_lag.md); built when the vehicle's model is.
if(TARGET omniquad_model)
  add_subdirectory(servo_id)
  add_executable(omniexec-omniquad omniquad/main.cpp omniquad/envelope_command.cpp omniquad/servo_id_command.cpp)
  target_link_libraries(omniexec-omniquad PRIVATE omniexec_internal omniexec_tool_support omniquad_model servo_id
    CLI11::CLI11)
  target_compile_definitions(omniexec-omniquad PRIVATE OMNIEXEC_VERSION_STRING="${PROJECT_VERSION}")
  install(TARGETS omniexec-omniquad RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
