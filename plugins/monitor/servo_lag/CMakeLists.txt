# Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
# Task "servo_lag" (monitor): online dead time and time constant of each servo
# from commanded vs actual tilt angles.
omniexec_add_plugin(servo_lag SOURCES servo_lag.cpp LIBS omniquad_model)
if(OMNIEXEC_BUILD_TESTS)
  # omniquad_model: the shared ServoModel makes the synthetic truth;
  # omniexec_internal: the Executive runs hover_step with the monitor added.
  omniexec_add_test(servo_lag_test SOURCES servo_lag_test.cpp
    LIBS omniquad_model omniexec_internal omniexec_alloc_counter LABELS unit)
  # The test loads the plugin (and the vehicle stack) by name at run time.
  add_dependencies(servo_lag_test omniexec_plugin_servo_lag)
  foreach(p cvode momentum impedance omni_static)
    if(TARGET omniexec_plugin_${p})
      add_dependencies(servo_lag_test omniexec_plugin_${p})
    endif()
  endforeach()
endif()
