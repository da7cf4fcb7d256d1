# Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
# Task "dryden" (disturbance): wind (mean, Dryden turbulence MIL-F-8785C, 1-cosine
# gusts) acting on the vehicle through a drag model, as an external wrench.
omniexec_add_plugin(dryden SOURCES dryden.cpp LIBS omniquad_model Eigen3::Eigen)
if(OMNIEXEC_BUILD_TESTS)
  omniexec_add_test(dryden_test SOURCES dryden_test.cpp LIBS omniexec_alloc_counter LABELS "unit;realtime")
  add_dependencies(dryden_test omniexec_plugin_dryden)
endif()
