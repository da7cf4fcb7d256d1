# Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
# omniexec-joystick: the haptic joystick (simulated operator or the real
# device) as its own process on Cyclone DDS. It loads the source plugin
# (finger or serial_joystick) through the SDK's harness at run time.
add_executable(omniexec-joystick joystick.cpp)
target_link_libraries(omniexec-joystick PRIVATE omniexec_dds omniexec_dds_types CycloneDDS::ddsc CLI11::CLI11)
install(TARGETS omniexec-joystick RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
