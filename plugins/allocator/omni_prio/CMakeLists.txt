# Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
# Task "omni_prio" (allocator): saturation-aware prioritised allocation of
# the tilt-rotor quadrotor (omniquad::PrioritizedAllocation).
omniexec_add_plugin(omni_prio SOURCES omni_prio.cpp LIBS omniquad_model Eigen3::Eigen)
if(OMNIEXEC_BUILD_TESTS)
  omniexec_add_test(omni_prio_test SOURCES omni_prio_test.cpp LIBS omniquad_model omniexec_alloc_counter
    LABELS "unit;realtime")
  # The test loads the plugin by name at run time: build it first.
  add_dependencies(omni_prio_test omniexec_plugin_omni_prio)
endif()
