# Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
# Task "failsafe" (supervisor): flight modes free / contact / hold / land /
# disarm of the OmniQuad, its triggers and the fallback controller.
omniexec_add_plugin(failsafe SOURCES failsafe.cpp LIBS omniquad_model Eigen3::Eigen)
if(OMNIEXEC_BUILD_TESTS)
  omniexec_add_test(failsafe_test SOURCES failsafe_test.cpp LIBS omniquad_model omniexec_alloc_counter
    LABELS "unit;realtime")
  add_dependencies(failsafe_test omniexec_plugin_failsafe)
endif()
