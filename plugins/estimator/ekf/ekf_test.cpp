// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The "ekf" estimator through the real loader, fed by the real omni_sensors
// task from a known truth: it converges from a 0.3 rad attitude error; a pose
// delivered 5 ms late and fused at its time gives the same state as the same
// pose fused on time (to rounding); its normalised innovation squared is
// consistent with 6 degrees of freedom; a pose older than its history is
// refused and counted; it runs at the base rate only; step() allocates
// nothing, fusion and re-propagation included.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <string>

#include "omniexec/plugin.hpp"
#include "omniexec/plugin_harness.hpp"
#include "support/alloc_counter.hpp"

namespace omniexec {
namespace {

// The sensors of a vehicle hovering still at (0.3, -0.2, 1.0) m, yawed by
// 0.4 rad, and an ekf fed by them, both stepped together.
struct Rig {
  Rig(const std::string& sensors, const std::string& ekf) : s("omni_sensors", sensors), e("ekf", ekf, start()) {
    State& x = s.input<State>("state_true");
    x.p_WB[0] = 0.3;
    x.p_WB[1] = -0.2;
    x.p_WB[2] = 1.0;
    x.q_WB[0] = std::cos(0.2);
    x.q_WB[3] = std::sin(0.2);
    s.input<ActuatorState>("actuator_state").count = 4;
    s.activate();
    e.activate();
  }
  static HarnessOptions start() {
    HarnessOptions o;
    o.initial_state.p_WB[0] = 0.3;
    o.initial_state.p_WB[1] = -0.2;
    o.initial_state.p_WB[2] = 1.0;
    o.initial_state.q_WB[0] = std::cos(0.2);
    o.initial_state.q_WB[3] = std::sin(0.2);
    o.has_initial_state = true;
    return o;
  }
  void step() {
    s.step();
    e.input<Imu>("imu") = s.output<Imu>("imu");
    e.input<PoseMeasurement>("mocap") = s.output<PoseMeasurement>("mocap");
    e.step();
  }
  const State& est() const { return e.output<State>("state"); }
  const EstimatorStatus& status() const { return e.output<EstimatorStatus>("estimator_status"); }
  double attitude_error() {
    const State& t = s.input<State>("state_true");
    const Eigen::Quaterniond a(t.q_WB[0], t.q_WB[1], t.q_WB[2], t.q_WB[3]);
    const Eigen::Quaterniond b(est().q_WB[0], est().q_WB[1], est().q_WB[2], est().q_WB[3]);
    return a.angularDistance(b);
  }
  double position_error() {
    const State& t = s.input<State>("state_true");
    return std::sqrt(std::pow(t.p_WB[0] - est().p_WB[0], 2) + std::pow(t.p_WB[1] - est().p_WB[1], 2) +
                     std::pow(t.p_WB[2] - est().p_WB[2], 2));
  }
  PluginHarness s;
  PluginHarness e;
};

TEST(Ekf, ConvergesFromAThreeTenthsRadianAttitudeError) {
  Rig r("{}", "{initial_attitude_error: [0.3, 0, 0], initial_std: [0.05, 0.1, 0.3, 0.01, 0.2]}");
  r.step();
  EXPECT_NEAR(r.attitude_error(), 0.3, 1e-3);
  for (int k = 0; k < 2000; ++k) r.step();
  EXPECT_LT(r.attitude_error(), 0.01);
  EXPECT_LT(r.position_error(), 0.01);
  EXPECT_GT(r.status().fused, 190.0);
  EXPECT_EQ(r.status().rejected, 0.0);
  // Its own account of its attitude uncertainty has shrunk to the same order.
  EXPECT_LT(r.status().att_std[0], 0.01);
}

TEST(Ekf, ALatePoseFusedAtItsTimeEqualsTheSamePoseFusedOnTime) {
  // The same seed: the same IMU samples and the same pose noise; only the
  // latency differs (5 ms against 0).
  Rig late("{mocap_latency: 0.005}", "{}");
  Rig on_time("{mocap_latency: 0}", "{}");
  double worst = 0;
  int compared = 0;
  for (int k = 0; k < 1000; ++k) {
    late.step();
    on_time.step();
    // Both have fused the same poses on ticks 5..9 of each 10.
    if (k % 10 < 5 || k < 10) continue;
    ++compared;
    for (int i = 0; i < 3; ++i) {
      worst = std::max(worst, std::abs(late.est().p_WB[i] - on_time.est().p_WB[i]));
      worst = std::max(worst, std::abs(late.est().v_WB_W[i] - on_time.est().v_WB_W[i]));
    }
    for (int i = 0; i < 4; ++i) worst = std::max(worst, std::abs(late.est().q_WB[i] - on_time.est().q_WB[i]));
  }
  EXPECT_GT(compared, 400);
  EXPECT_LT(worst, 1e-12);
  EXPECT_EQ(late.status().fused, on_time.status().fused);  // at tick 999 both have fused the poses of 0..990
  // Fusing on arrival instead (no history) would differ: the latency matters.
  Rig ignored("{mocap_latency: 0.005}", "{history: 0.001}");
  for (int k = 0; k < 200; ++k) ignored.step();
  EXPECT_EQ(ignored.status().fused, 0.0);
  EXPECT_GT(ignored.status().rejected, 15.0);  // older than its history: refused and counted
}

TEST(Ekf, ItsInnovationsAreConsistentWithItsCovariance) {
  // Over 20 s (2000 poses) the mean normalised innovation squared of a
  // consistent filter is 6 (6 dof), its standard error sqrt(12 / 2000).
  Rig r("{}", "{}");
  double sum = 0;
  double last = -1;
  int n = 0;
  for (int k = 0; k < 20000; ++k) {
    r.step();
    if (r.status().fused != last && k > 1000) {
      sum += r.status().nis;
      ++n;
    }
    last = r.status().fused;
  }
  ASSERT_GT(n, 1500);
  const double mean = sum / n;
  EXPECT_NEAR(mean, 6.0, 4.5 * std::sqrt(12.0 / n)) << "mean NIS over " << n << " poses";
  // Told a pose noise 10 times smaller than the real one it is not.
  Rig over("{}", "{pose_position_noise: 5e-5, pose_attitude_noise: 2e-4, gate: 1e9}");
  sum = 0;
  n = 0;
  last = -1;
  for (int k = 0; k < 5000; ++k) {
    over.step();
    if (over.status().fused != last && k > 1000) {
      sum += over.status().nis;
      ++n;
    }
    last = over.status().fused;
  }
  EXPECT_GT(sum / n, 20.0);
}

TEST(Ekf, RunsAtTheBaseRateOnly) {
  HarnessOptions o;
  o.rate_hz = 500;
  PluginHarness h("ekf", "{}", o);
  try {
    h.configure();
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("ekf runs at the base rate"), std::string::npos) << e.what();
  }
}

TEST(Ekf, StepAllocatesNothing) {
  Rig r("{}", "{}");
  for (int k = 0; k < 20; ++k) r.step();
  // Fusion of each new pose and the re-propagation included.
  EXPECT_EQ(test::allocations_during([&] { for (int k = 0; k < 2000; ++k) r.step(); }), 0);
  EXPECT_GT(r.status().fused, 150.0);
}

}  // namespace
}  // namespace omniexec
