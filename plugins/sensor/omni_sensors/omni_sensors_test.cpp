// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The "omni_sensors" task through the real loader: the IMU's white noise,
// bias random walk and turn-on bias have the declared statistics (sample
// variances inside chi-square bounds at 1e-4 two-sided); the accelerometer
// measures specific force; motion capture arrives at its rate, exactly its
// latency late, with its stamp and its noise; telemetry is quantised at its
// rate; the same seed gives the same numbers, another seed others; bad rates
// are refused; step() allocates nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "omniexec/plugin.hpp"
#include "omniexec/plugin_harness.hpp"
#include "support/alloc_counter.hpp"

namespace omniexec {
namespace {

constexpr double kDt = 0.001;
constexpr double kZ = 4.5;  // about 1e-4 two-sided for a normal statistic

HarnessOptions seeded(std::uint64_t seed) {
  HarnessOptions o;
  o.seed = seed;
  return o;
}

// Every noise off except what `extra` ("key: value, ...") sets.
std::string quiet(const std::string& extra) {
  std::map<std::string, std::string> p;
  for (const char* k : {"gyro_noise_density", "gyro_random_walk", "gyro_turn_on_bias_sigma", "accel_noise_density",
                        "accel_random_walk", "accel_turn_on_bias_sigma", "mocap_position_noise",
                        "mocap_attitude_noise", "omega_noise", "omega_quantum", "alpha_noise"}) {
    p[k] = "0";
  }
  std::stringstream in(extra);
  for (std::string item; std::getline(in, item, ',');) {
    const auto colon = item.find(':');
    auto trim = [](std::string t) {
      t.erase(0, t.find_first_not_of(' '));
      t.erase(t.find_last_not_of(' ') + 1);
      return t;
    };
    p[trim(item.substr(0, colon))] = trim(item.substr(colon + 1));
  }
  std::string out = "{";
  for (const auto& [k, v] : p) out += (out.size() > 1 ? ", " : "") + k + ": " + v;
  return out + "}";
}

// Sample variance of n values with known mean 0 is consistent with sigma^2:
// n s^2 / sigma^2 ~ chi^2(n), about N(n, 2n) for large n.
void expect_variance(const std::vector<double>& v, double sigma, const char* what) {
  double ss = 0;
  for (double x : v) ss += x * x;
  const double n = static_cast<double>(v.size());
  const double chi = ss / (sigma * sigma);
  EXPECT_NEAR(chi, n, kZ * std::sqrt(2 * n)) << what << ": s = " << std::sqrt(ss / n) << ", sigma = " << sigma;
}

TEST(OmniSensors, GyroAndAccelWhiteNoiseHaveTheirDensity) {
  PluginHarness h("omni_sensors", quiet("gyro_noise_density: 1.8665e-4, accel_noise_density: 1.86e-3"));
  h.input<State>("state_true").q_WB[0] = 1.0;
  h.activate();
  std::vector<double> g, a;
  for (int k = 0; k < 20000; ++k) {
    h.step();
    const Imu& m = h.output<Imu>("imu");
    for (int i = 0; i < 3; ++i) {
      g.push_back(m.gyro[i]);
      a.push_back(m.accel[i] - (i == 2 ? 9.81 : 0.0));
    }
  }
  expect_variance(g, 1.8665e-4 / std::sqrt(kDt), "gyro");
  expect_variance(a, 1.86e-3 / std::sqrt(kDt), "accel");
  EXPECT_EQ(h.output<Imu>("imu").seq, 20000.0);
  EXPECT_DOUBLE_EQ(h.output<Imu>("imu").stamp, 19.999);
}

TEST(OmniSensors, TheAccelerometerMeasuresSpecificForceInTheBody) {
  PluginHarness h("omni_sensors", quiet(""));
  State& x = h.input<State>("state_true");
  // Rolled by 90 deg about x: gravity's reaction (up in W) is along -y in B... (R^T e_z).
  const double c = std::sqrt(0.5);
  x.q_WB[0] = c;
  x.q_WB[1] = c;
  h.activate();
  h.step();
  const Imu& m = h.output<Imu>("imu");
  EXPECT_NEAR(m.accel[0], 0.0, 1e-12);
  EXPECT_NEAR(m.accel[1], 9.81, 1e-12);  // R_x(90)^T e_z = (0, 1, 0)
  EXPECT_NEAR(m.accel[2], 0.0, 1e-12);
  // Level and accelerating at 2 m/s^2 along x_W: the mean over the last period.
  x.q_WB[0] = 1.0;
  x.q_WB[1] = 0.0;
  for (int k = 0; k < 10; ++k) {
    x.v_WB_W[0] = 2.0 * k * kDt;
    h.step();
  }
  EXPECT_NEAR(m.accel[0], 2.0, 1e-9);
  EXPECT_NEAR(m.accel[2], 9.81, 1e-12);
}

TEST(OmniSensors, BiasesWalkAndStartAsDeclared) {
  // Over 300 seeds: the turn-on bias has its sigma, and after 1000 steps
  // of a pure random walk (tau huge) the bias moved by N_b sqrt(T).
  std::vector<double> on, walked;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    PluginHarness h("omni_sensors",
                    quiet("gyro_turn_on_bias_sigma: 0.0087, gyro_bias_correlation_time: 1e12, accel_random_walk: 1e-2, "
                          "accel_bias_correlation_time: 1e12"),
                    seeded(seed));
    h.input<State>("state_true").q_WB[0] = 1.0;
    h.activate();
    h.step();
    const Imu& m = h.output<Imu>("imu");
    const double start[3] = {m.accel[0], m.accel[1], m.accel[2] - 9.81};
    for (int i = 0; i < 3; ++i) on.push_back(m.gyro[i]);
    for (int k = 0; k < 1000; ++k) h.step();
    for (int i = 0; i < 3; ++i) walked.push_back(m.accel[i] - (i == 2 ? 9.81 : 0.0) - start[i]);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(m.gyro[i], on[on.size() - 3 + i], 1e-10);  // no walk on the gyro
  }
  expect_variance(on, 0.0087, "turn-on bias");
  expect_variance(walked, 1e-2 * std::sqrt(1000 * kDt), "bias random walk");
}

TEST(OmniSensors, MotionCaptureArrivesAtItsRateItsLatencyLate) {
  PluginHarness h("omni_sensors", quiet("mocap_rate: 100, mocap_latency: 0.005"));
  State& x = h.input<State>("state_true");
  x.q_WB[0] = 1.0;
  h.activate();
  const PoseMeasurement& m = h.output<PoseMeasurement>("mocap");
  double seq = 0;
  for (int k = 0; k < 100; ++k) {
    x.p_WB[0] = static_cast<double>(k) * kDt;  // p.x = t
    h.step();
    if (k < 5) {
      EXPECT_EQ(m.valid, 0.0) << k;
      continue;
    }
    // Measured at the last multiple of 10 ticks at least 5 ticks ago.
    const int measured = (k - 5) / 10 * 10;
    EXPECT_EQ(m.valid, 1.0);
    EXPECT_DOUBLE_EQ(m.stamp, measured * kDt) << k;
    EXPECT_DOUBLE_EQ(m.p_WB[0], measured * kDt) << k;
    if (k % 10 == 5) ++seq;
    EXPECT_EQ(m.seq, seq) << k;
  }
}

TEST(OmniSensors, MotionCaptureNoiseHasItsSigma) {
  PluginHarness h("omni_sensors", quiet("mocap_position_noise: 5e-4, mocap_attitude_noise: 2e-3, mocap_latency: 0"));
  h.input<State>("state_true").q_WB[0] = 1.0;
  h.activate();
  std::vector<double> p, r;
  for (int k = 0; k < 30000; ++k) {
    h.step();
    if (k % 10 != 0) continue;
    const PoseMeasurement& m = h.output<PoseMeasurement>("mocap");
    for (int i = 0; i < 3; ++i) p.push_back(m.p_WB[i]);
    // The rotation vector of q (small): 2 (x, y, z) for w > 0.
    for (int i = 1; i < 4; ++i) r.push_back(2.0 * m.q_WB[i] * (m.q_WB[0] < 0 ? -1.0 : 1.0));
    EXPECT_NEAR(m.q_WB[0] * m.q_WB[0] + m.q_WB[1] * m.q_WB[1] + m.q_WB[2] * m.q_WB[2] + m.q_WB[3] * m.q_WB[3], 1.0,
                1e-12);
  }
  expect_variance(p, 5e-4, "position");
  expect_variance(r, 2e-3, "attitude");
}

TEST(OmniSensors, TelemetryIsQuantisedAtItsRate) {
  PluginHarness h("omni_sensors", quiet("telemetry_rate: 200, omega_quantum: 1.5, servo_feedback: false"));
  h.input<State>("state_true").q_WB[0] = 1.0;
  ActuatorState& s = h.input<ActuatorState>("actuator_state");
  s.count = 4;
  h.activate();
  const ActuatorState& m = h.output<ActuatorState>("actuator_meas");
  for (int k = 0; k < 20; ++k) {
    for (int i = 0; i < 4; ++i) {
      s.omega[i] = 1000.7 + k;
      s.alpha[i] = 0.3;
    }
    h.step();
    const int sampled = k / 5 * 5;  // every 5 ticks at 200 Hz
    EXPECT_DOUBLE_EQ(m.omega[0], 1.5 * std::round((1000.7 + sampled) / 1.5)) << k;
    EXPECT_EQ(m.alpha[0], 0.0);  // no servo feedback
    EXPECT_EQ(m.count, 4.0);
  }
}

TEST(OmniSensors, TheSameSeedGivesTheSameNumbersAnotherSeedOthers) {
  auto run = [](std::uint64_t seed) {
    PluginHarness h("omni_sensors", "{}", seeded(seed));
    h.input<State>("state_true").q_WB[0] = 1.0;
    h.input<ActuatorState>("actuator_state").count = 4;
    h.activate();
    std::vector<double> out;
    for (int k = 0; k < 50; ++k) {
      h.step();
      const Imu& m = h.output<Imu>("imu");
      out.insert(out.end(), {m.gyro[0], m.accel[1], h.output<PoseMeasurement>("mocap").p_WB[2],
                             h.output<ActuatorState>("actuator_meas").omega[3]});
    }
    return out;
  };
  EXPECT_EQ(run(1), run(1));
  EXPECT_NE(run(1), run(2));
}

TEST(OmniSensors, RefusesRatesThatDoNotDivideTheBaseRate) {
  PluginHarness h("omni_sensors", "{mocap_rate: 300}");
  try {
    h.configure();
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("mocap_rate 300 Hz does not divide the base rate 1000 Hz"), std::string::npos)
        << e.what();
  }
}

TEST(OmniSensors, StepAllocatesNothing) {
  PluginHarness h("omni_sensors", "{}");
  h.input<State>("state_true").q_WB[0] = 1.0;
  h.input<ActuatorState>("actuator_state").count = 4;
  h.activate();
  EXPECT_EQ(test::allocations_during([&] { for (int k = 0; k < 2000; ++k) h.step(); }), 0);
}

}  // namespace
}  // namespace omniexec
