# Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
# Task "omni_sensors" (sensor): IMU, motion capture and actuator telemetry
# of the OmniQuad from the plant's truth, seeded and deterministic.
omniexec_add_plugin(omni_sensors SOURCES omni_sensors.cpp LIBS omniquad_model Eigen3::Eigen)
if(OMNIEXEC_BUILD_TESTS)
  omniexec_add_test(omni_sensors_test SOURCES omni_sensors_test.cpp LIBS omniquad_model omniexec_alloc_counter
    LABELS "unit;realtime")
  add_dependencies(omni_sensors_test omniexec_plugin_omni_sensors)
endif()
