# Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
# Task "dds_joystick" (driver): the haptic joystick as a remote process
# (omniexec-joystick) over Cyclone DDS. Links what an out-of-tree DDS plugin
# links, the SDK's omniexec::dds_types (their descriptors private to this
# module) and the Cyclone C API; no internal header of core. It finds the
# shipped loopback.xml at run time (omniexec/paths.hpp). Built when Cyclone
# DDS is (core/dds).
if(NOT TARGET omniexec::dds_types)
  return()
endif()
omniexec_add_plugin(dds_joystick SOURCES dds_joystick.cpp
  LIBS omniexec::dds_types CycloneDDS::ddsc realtime_buffers Threads::Threads)
if(OMNIEXEC_BUILD_TESTS)
  # Through the real loader, against a Cyclone C-API writer and readers in
  # the test process, on loopback.
  omniexec_add_test(dds_joystick_test SOURCES dds_joystick_test.cpp
    LIBS omniexec_dds_types CycloneDDS::ddsc omniexec_alloc_counter LABELS "dds")
  target_compile_definitions(dds_joystick_test PRIVATE
    OMNIEXEC_DDS_LOOPBACK_XML="${PROJECT_SOURCE_DIR}/core/dds/loopback.xml")
  add_dependencies(dds_joystick_test omniexec_plugin_dds_joystick)
endif()
