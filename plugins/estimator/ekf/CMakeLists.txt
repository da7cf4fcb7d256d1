# Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
# Task "ekf" (estimator): error-state Kalman filter on SO(3), IMU with delayed motion capture.
omniexec_add_plugin(ekf SOURCES ekf.cpp LIBS Eigen3::Eigen)
# The test feeds the filter from the real omni_sensors plugin: left out when
# that plugin's folder is not in the tree (a plugin folder may be deleted).
if(OMNIEXEC_BUILD_TESTS AND EXISTS ${PROJECT_SOURCE_DIR}/plugins/sensor/omni_sensors/CMakeLists.txt)
  omniexec_add_test(ekf_test SOURCES ekf_test.cpp LIBS Eigen3::Eigen omniexec_alloc_counter LABELS "unit;realtime")
  add_dependencies(ekf_test omniexec_plugin_ekf omniexec_plugin_omni_sensors)
elseif(OMNIEXEC_BUILD_TESTS)
  message(STATUS "omniexec: test ekf_test left out: plugin omni_sensors is not in the tree")
endif()
if(OMNIEXEC_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  # The cost of one ekf step through the real loader: IMU only, and with a
  # pose fused 5 ms late (fusion plus 5 re-propagations). Numbers only.
  add_executable(ekf_bench ekf_bench.cpp)
  target_link_libraries(ekf_bench PRIVATE omniexec_core benchmark::benchmark)
  add_dependencies(ekf_bench omniexec_plugin_ekf)
endif()
