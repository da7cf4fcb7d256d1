// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// Cost of the ekf's step through the real loader (PluginHarness): with an
// IMU sample only (propagation: the nominal state and the 15 x 15
// covariance), and on the steps a pose arrives 5 ticks after it was
// measured (fusion, then 5 propagations again). Run: <build>/bin/ekf_bench
#include <benchmark/benchmark.h>

#include "omniexec/plugin_harness.hpp"

namespace {

void feed(omniexec::PluginHarness& h, int k) {
  auto& imu = h.input<omniexec::Imu>("imu");
  imu.gyro[0] = 1e-3;
  imu.accel[2] = 9.81;
  imu.seq = k + 1;
  imu.stamp = k * 1e-3;
}

void BM_EkfPropagate(benchmark::State& state) {
  omniexec::PluginHarness h("ekf", "{}");
  h.activate();
  int k = 0;
  for (auto _ : state) {
    feed(h, k++);
    h.step();
  }
}
BENCHMARK(BM_EkfPropagate);

void BM_EkfFuseLatePose(benchmark::State& state) {
  omniexec::PluginHarness h("ekf", "{}");
  h.activate();
  int k = 0;
  for (; k < 10; ++k) {
    feed(h, k);
    h.step();
  }
  auto& pose = h.input<omniexec::PoseMeasurement>("mocap");
  pose.q_WB[0] = 1.0;
  pose.valid = 1.0;
  for (auto _ : state) {
    feed(h, k);
    pose.seq += 1;
    pose.stamp = (k - 5) * 1e-3;  // measured 5 ticks ago
    h.step();
    ++k;
  }
}
BENCHMARK(BM_EkfFuseLatePose);

}  // namespace

BENCHMARK_MAIN();
