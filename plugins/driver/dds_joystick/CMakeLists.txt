# Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
# Task "dds_joystick" (driver): the haptic joystick as a remote process
# (omniexec-joystick) over Cyclone DDS. Links the IDL types (core/dds) and
# the Cyclone C API directly; no internal header of core.
omniexec_add_plugin(dds_joystick SOURCES dds_joystick.cpp
  LIBS omniexec_dds_types CycloneDDS::ddsc realtime_buffers Threads::Threads)
# Its copy of the type descriptors (idlc's C sources, compiled in) stays
# private: no default-visibility global defined twice in one process.
set_target_properties(omniexec_plugin_dds_joystick PROPERTIES C_VISIBILITY_PRESET hidden)
target_compile_definitions(omniexec_plugin_dds_joystick PRIVATE
  OMNIEXEC_DDS_LOOPBACK_XML="${PROJECT_SOURCE_DIR}/core/dds/loopback.xml"
  OMNIEXEC_DDS_INSTALLED_XML="${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/omniexec/dds/loopback.xml")
if(OMNIEXEC_BUILD_TESTS)
  # Through the real loader, against a Cyclone C-API writer and readers in
  # the test process, on loopback.
  omniexec_add_test(dds_joystick_test SOURCES dds_joystick_test.cpp
    LIBS omniexec_dds_types CycloneDDS::ddsc omniexec_alloc_counter LABELS "dds")
  target_compile_definitions(dds_joystick_test PRIVATE
    OMNIEXEC_DDS_LOOPBACK_XML="${PROJECT_SOURCE_DIR}/core/dds/loopback.xml")
  add_dependencies(dds_joystick_test omniexec_plugin_dds_joystick)
endif()
