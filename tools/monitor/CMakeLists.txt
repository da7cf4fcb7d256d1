# Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
# omniexec-monitor: list, echo, hz, record and latency for omniexec's DDS topics
# (native and ROS 2 mirrors). CLI11 is included in monitor.cpp only.
add_executable(omniexec-monitor monitor.cpp monitor_types.cpp)
target_link_libraries(omniexec-monitor PRIVATE omniexec_dds omniexec_dds_types omniexec_ros2_types
  CycloneDDS::ddsc CLI11::CLI11)
install(TARGETS omniexec-monitor RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
