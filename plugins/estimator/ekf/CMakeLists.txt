# Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
# Task "ekf" (estimator): error-state Kalman filter on SO(3), IMU with delayed motion capture.
omniexec_add_plugin(ekf SOURCES ekf.cpp LIBS Eigen3::Eigen)
if(OMNIEXEC_BUILD_TESTS)
  omniexec_add_test(ekf_test SOURCES ekf_test.cpp LIBS Eigen3::Eigen omniexec_alloc_counter LABELS "unit;realtime")
  add_dependencies(ekf_test omniexec_plugin_ekf omniexec_plugin_omni_sensors)
endif()
