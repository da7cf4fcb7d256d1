# Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
add_executable(omniexec omniexec/main.cpp omniexec/commands.cpp omniexec/timing_command.cpp omniexec/report.cpp omniexec/gnuplot.cpp)
target_link_libraries(omniexec PRIVATE omniexec_internal CLI11::CLI11)
target_compile_definitions(omniexec PRIVATE OMNIEXEC_VERSION_STRING="${PROJECT_VERSION}"
  OMNIEXEC_DEFAULT_TIMING_SCENARIO="scenarios/hover_step.yaml")
# omniexec servo-id (tools/servo_id).
add_subdirectory(servo_id)
target_sources(omniexec PRIVATE omniexec/servo_id_command.cpp)
target_link_libraries(omniexec PRIVATE servo_id)
# The DDS bridge (core/dds): the scenario's dds: section works when built.
if(TARGET omniexec_dds)
  target_link_libraries(omniexec PRIVATE omniexec_dds)
  target_compile_definitions(omniexec PRIVATE OMNIEXEC_WITH_DDS=1)
  add_subdirectory(monitor)
  add_subdirectory(joystick)
endif()
install(TARGETS omniexec RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# omniexec envelope (docs/envelope.md; links omniquad's model), the run report (docs/reports.md), omniexec sweep (docs/sweeps.md).
target_sources(omniexec PRIVATE omniexec/envelope_command.cpp omniexec/html_report.cpp omniexec/sweep_command.cpp)
target_link_libraries(omniexec PRIVATE omniquad_model)
