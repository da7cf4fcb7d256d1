// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Tests of the "servo_lag" monitor: through the real loader (PluginHarness)
// on synthetic servos whose truth is known, and on the real cvode plant
// through the Executive (hover_step with the monitor added, and the servo
// identification steps of tests/servo_id_steps.yaml with other parameters).
//
// The synthetic servos are the shared omniquad::ServoModel (the plants'
// own model) with the rate limit off: a delayed first-order response,
//   alpha' = (u(t - d) - alpha) / tau,
// driven by piecewise-constant commands held over each period, which is
// exactly the monitor's model (1) (servo_lag.cpp): it must recover d and
// tau to rounding.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <new>
#include <string>
#include <vector>

#include "executive.hpp"
#include "omniexec/plugin.hpp"
#include "omniexec/plugin_harness.hpp"
#include "omniquad/actuators.hpp"

// Heap allocations on the tick path are counted by the shared counting
// allocator (tests/support/alloc_counter; the plugin's std::vector and
// friends go through it).
#include "support/alloc_counter.hpp"
using omniexec::test::g_allocations;
using omniexec::test::t_counting;

namespace omniexec {
namespace {

using omniexec::HarnessOptions;
using omniexec::PluginHarness;

constexpr double kT = 1e-3;  // the harness's default period [s]
// The brief's requirement for the synthetic servos: within 10 %.
constexpr double kRequired = 0.10;
// Noise-free synthetic data from the monitor's own model: exact up to
// rounding in the normal equations (measured: ~1e-9 relative).
constexpr double kExact = 1e-6;
const std::string kVehicleFile = OMNIEXEC_SOURCE_DIR "/scenarios/vehicles/omniquad.yaml";

HarnessOptions options() {
  HarnessOptions o;
  o.vehicle_file = kVehicleFile;
  return o;
}

std::string config_error(const std::string& params_yaml) {
  try {
    PluginHarness h("servo_lag", params_yaml, options());
    h.configure();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "<no error>";
}

void expect_contains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << text << "' lacks '" << part << "'";
}

double rel(double got, double want) { return std::abs(got - want) / want; }

struct Truth {
  double dead_time;      // s
  double time_constant;  // s
  double rate_limit;     // rad/s (inf: none)
};

// Deterministic commands: steps every 150 ms through a fixed list of
// levels (rad), shifted by `phase` steps per servo, times `scale`.
double command(int servo, std::int64_t n, double scale = 1.0) {
  static constexpr std::array<double, 7> kLevels{0.05, -0.03, 0.08, 0.0, -0.06, 0.02, -0.01};
  const std::int64_t step = n / 150 + servo;
  return scale * kLevels[static_cast<std::size_t>(step % static_cast<std::int64_t>(kLevels.size()))];
}

// Drives the monitor with up to 4 synthetic servos (omniquad::ServoModel).
class SyntheticServos {
 public:
  SyntheticServos(PluginHarness& h, const std::vector<Truth>& truths, double scale = 1.0)
      : h_(h), scale_(scale), models_(truths.size()) {
    for (std::size_t i = 0; i < truths.size(); ++i) {
      omniquad::ServoParams p;
      p.dead_time = truths[i].dead_time;
      p.time_constant = truths[i].time_constant;
      p.rate_limit = truths[i].rate_limit;
      models_[i].configure(p, kT);
      models_[i].reset(0.0, command(static_cast<int>(i), 0, scale_));
    }
  }
  // One tick n: the inputs are u_n and alpha(t_n); then the servos move on
  // to t_{n+1} holding u_n (the executive's order: tasks, then the plant).
  void tick() {
    auto& cmd = h_.input<ActuatorCommand>("actuator_cmd");
    auto& state = h_.input<ActuatorState>("actuator_state");
    const double t = static_cast<double>(n_) * kT;
    cmd.count = static_cast<double>(models_.size());
    state.count = cmd.count;
    for (std::size_t i = 0; i < models_.size(); ++i) {
      cmd.alpha[i] = command(static_cast<int>(i), std::min(n_, frozen_at_), scale_);
      state.alpha[i] = models_[i].angle(t) + noise(i);
    }
    h_.step();
    for (std::size_t i = 0; i < models_.size(); ++i) {
      models_[i].begin_tick(t, cmd.alpha[i]);
      models_[i].advance(t + kT);
    }
    ++n_;
  }
  void run(double seconds) {
    const auto ticks = static_cast<std::int64_t>(std::llround(seconds / kT));
    for (std::int64_t k = 0; k < ticks; ++k) tick();
  }
  // Measurement noise on alpha: uniform in +-amplitude, a seeded 64-bit LCG.
  void set_noise(double amplitude) { noise_ = amplitude; }
  // Hold the commands at their present values from now on (no motion).
  void freeze() { frozen_at_ = n_; }

 private:
  double noise(std::size_t) {
    if (noise_ == 0.0) return 0.0;
    lcg_ = lcg_ * 6364136223846793005ull + 1442695040888963407ull;
    const double unit = static_cast<double>(lcg_ >> 11) / 9007199254740992.0;  // [0, 1)
    return noise_ * (2.0 * unit - 1.0);
  }
  PluginHarness& h_;
  double scale_;
  std::vector<omniquad::ServoModel> models_;
  std::int64_t n_ = 0;
  double noise_ = 0.0;
  std::int64_t frozen_at_ = std::numeric_limits<std::int64_t>::max();
  std::uint64_t lcg_ = 42;
};

TEST(ServoLagMonitor, DescriptorAndPorts) {
  PluginHarness h("servo_lag", "{}", options());
  EXPECT_STREQ(h.descriptor().name, "servo_lag");
  EXPECT_STREQ(h.descriptor().category, "monitor");
  EXPECT_EQ(h.descriptor().kind, PluginKind::Task);
  const auto& in = h.spec().inputs();
  const auto& out = h.spec().outputs();
  ASSERT_EQ(in.size(), 2u);
  EXPECT_EQ(in[0].name, "actuator_cmd");
  EXPECT_EQ(in[0].type, SignalType::ActuatorCommand);
  EXPECT_EQ(in[1].name, "actuator_state");
  EXPECT_EQ(in[1].type, SignalType::ActuatorState);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].name, "servo_lag");
  EXPECT_EQ(out[0].type, SignalType::ServoLag);
  EXPECT_EQ(out[1].name, "servo_lag_valid");
  EXPECT_EQ(out[1].type, SignalType::Scalar);
  for (const auto& p : h.spec().params()) {
    EXPECT_FALSE(p.unit.empty()) << p.name;
    EXPECT_FALSE(p.doc.empty()) << p.name;
  }
}

TEST(ServoLagMonitor, RefusesBadParameters) {
  std::string e = config_error("{update_period: 0.0015}");
  expect_contains(e, "update_period = 0.0015 s is not a whole number (>= 1) of the task's period 0.001 s");
  e = config_error("{window: 0.25, update_period: 0.1}");
  expect_contains(e, "window = 0.25 s is not a whole number (>= 1) of update_period = 0.1 s");
  e = config_error("{window: 0}");
  expect_contains(e, "params.window: 0 is outside (0, 600] (parameter 'window' of plugin servo_lag, unit s)");
  e = config_error("{max_residual: 0}");
  expect_contains(e, "params.max_residual: 0 is outside (0, 1]");
  e = config_error("{window: 600, update_period: 0.001, max_dead_time: 1}");
  expect_contains(e, "window = 600 s in blocks of update_period = 0.001 s with 1001 dead-time "
                     "candidates (max_dead_time = 1 s) for 8 servos needs");
  expect_contains(e, "MiB; at most 256 MiB");
  e = config_error("{servo_alpha_min: 1, servo_alpha_max: 0.5}");  // the shared vehicle check
  expect_contains(e, "servo_alpha_min = 1 rad must be < servo_alpha_max = 0.5 rad");
  EXPECT_EQ(config_error("{window: 1.0, update_period: 0.05, servos: 4}"), "<no error>");
}

TEST(ServoLagMonitor, NaNUntilTheCommandsMove) {
  PluginHarness h("servo_lag", "{servos: 4}", options());
  h.configure();
  h.activate();
  auto& cmd = h.input<ActuatorCommand>("actuator_cmd");
  auto& state = h.input<ActuatorState>("actuator_state");
  for (int k = 0; k < 3000; ++k) {  // 3 s of a servo at rest on a constant command
    for (int i = 0; i < 4; ++i) {
      cmd.alpha[i] = 0.1;
      state.alpha[i] = 0.1;
    }
    h.step();
  }
  const auto& lag = h.output<ServoLag>("servo_lag");
  EXPECT_EQ(lag.count, 4.0);
  for (int i = 0; i < kMaxActuators; ++i) {
    EXPECT_TRUE(std::isnan(lag.dead_time[i])) << i;
    EXPECT_TRUE(std::isnan(lag.time_constant[i])) << i;
  }
  EXPECT_EQ(h.output<Scalar>("servo_lag_valid").value, 0.0);
}

TEST(ServoLagMonitor, RecoversADelayedFirstOrderResponse) {
  // Four servos, four truths: whole and fractional dead times (7.4 ms is
  // 7 periods + 0.4 T), one shorter than a period, one long and slow. No
  // rate limit in the truth, none assumed by the monitor (1000 rad/s).
  const std::vector<Truth> truths{{0.005, 0.030, INFINITY},
                                  {0.0074, 0.022, INFINITY},
                                  {0.0003, 0.010, INFINITY},
                                  {0.020, 0.080, INFINITY}};
  PluginHarness h("servo_lag", "{servo_rate_limit: 1000}", options());
  h.configure();
  h.activate();
  SyntheticServos servos(h, truths);
  servos.run(1.0);
  // The first estimate needs motion in a completed block: by 1 s there are
  // 10 blocks of 0.1 s with 6 steps; all four are identified.
  const auto& lag = h.output<ServoLag>("servo_lag");
  const auto& valid = h.output<Scalar>("servo_lag_valid");
  EXPECT_EQ(valid.value, 15.0);
  servos.run(2.0);  // a full 2 s window
  EXPECT_EQ(lag.count, 4.0);
  EXPECT_EQ(valid.value, 15.0);
  for (std::size_t i = 0; i < truths.size(); ++i) {
    SCOPED_TRACE("servo " + std::to_string(i));
    EXPECT_LT(rel(lag.dead_time[i], truths[i].dead_time), kRequired);
    EXPECT_LT(rel(lag.time_constant[i], truths[i].time_constant), kRequired);
    EXPECT_LT(rel(lag.dead_time[i], truths[i].dead_time), kExact) << lag.dead_time[i];
    EXPECT_LT(rel(lag.time_constant[i], truths[i].time_constant), kExact) << lag.time_constant[i];
  }
  for (int i = 4; i < kMaxActuators; ++i) EXPECT_TRUE(std::isnan(lag.dead_time[i]));
}

TEST(ServoLagMonitor, RecoversThroughMeasurementNoise) {
  // +-0.5 mrad uniform noise on the measured angle (rms 0.29 mrad; the
  // steps are 10 .. 140 mrad). The estimate stays within the required
  // 10 % (the noise on the regressor alpha_{n-1} biases a = exp(-T/tau)
  // slightly towards 0, i.e. tau low; measured: about -1 %).
  const std::vector<Truth> truths{{0.005, 0.030, INFINITY}, {0.012, 0.050, INFINITY}};
  PluginHarness h("servo_lag", "{servo_rate_limit: 1000, servos: 2}", options());
  h.configure();
  h.activate();
  SyntheticServos servos(h, truths);
  servos.set_noise(5e-4);
  servos.run(4.0);
  const auto& lag = h.output<ServoLag>("servo_lag");
  EXPECT_EQ(h.output<Scalar>("servo_lag_valid").value, 3.0);
  std::printf("[ measured ] noise +-0.5 mrad: d = %.4g / %.4g ms (truth 5 / 12), tau = %.4g / %.4g ms "
              "(truth 30 / 50)\n", 1e3 * lag.dead_time[0], 1e3 * lag.dead_time[1],
              1e3 * lag.time_constant[0], 1e3 * lag.time_constant[1]);
  for (std::size_t i = 0; i < truths.size(); ++i) {
    SCOPED_TRACE("servo " + std::to_string(i));
    EXPECT_LT(rel(lag.dead_time[i], truths[i].dead_time), kRequired) << lag.dead_time[i];
    EXPECT_LT(rel(lag.time_constant[i], truths[i].time_constant), kRequired) << lag.time_constant[i];
  }
}

TEST(ServoLagMonitor, HoldsAndFlagsTheLastEstimateWhenMotionStops) {
  const std::vector<Truth> truths{{0.005, 0.030, INFINITY}};
  PluginHarness h("servo_lag", "{servo_rate_limit: 1000, servos: 1}", options());
  h.configure();
  h.activate();
  SyntheticServos servos(h, truths, 1.0);
  servos.run(2.0);
  const auto& lag = h.output<ServoLag>("servo_lag");
  const auto& valid = h.output<Scalar>("servo_lag_valid");
  EXPECT_EQ(valid.value, 1.0);
  const double d = lag.dead_time[0];
  const double tau = lag.time_constant[0];
  EXPECT_LT(rel(d, 0.005), kExact);
  // The command stops moving, the servo settles; once the window (2 s)
  // holds no more command motion, the estimate is held and the flag drops.
  servos.freeze();
  int ticks = 0;
  while (valid.value != 0.0 && ticks < 3000) {
    servos.tick();
    ++ticks;
  }
  EXPECT_EQ(valid.value, 0.0);
  EXPECT_GT(ticks, 1900);  // the last step stays in the window for about 2 s
  EXPECT_LE(ticks, 2100);
  const double d_held = lag.dead_time[0];
  const double tau_held = lag.time_constant[0];
  EXPECT_LT(rel(d_held, d), kExact);
  EXPECT_LT(rel(tau_held, tau), kExact);
  servos.run(1.0);
  EXPECT_EQ(valid.value, 0.0);
  EXPECT_EQ(lag.dead_time[0], d_held);
  EXPECT_EQ(lag.time_constant[0], tau_held);
}

TEST(ServoLagMonitor, NonFiniteInputsAreCountedNotTrusted) {
  // A NaN command is no command (the servo holds the last one, as the
  // plant's model does); a NaN angle leaves its samples out. Neither
  // reaches the estimate.
  const std::vector<Truth> truths{{0.005, 0.030, INFINITY}};
  PluginHarness h("servo_lag", "{servo_rate_limit: 1000, servos: 1}", options());
  h.configure();
  h.activate();
  SyntheticServos servos(h, truths);
  servos.run(1.0);
  auto& state = h.input<ActuatorState>("actuator_state");
  auto& cmd = h.input<ActuatorCommand>("actuator_cmd");
  state.alpha[0] = std::numeric_limits<double>::quiet_NaN();
  cmd.alpha[0] = std::numeric_limits<double>::infinity();
  h.step();
  const auto& lag = h.output<ServoLag>("servo_lag");
  EXPECT_TRUE(std::isfinite(lag.dead_time[0]));
  EXPECT_LT(rel(lag.dead_time[0], 0.005), kExact);
}

TEST(ServoLagMonitor, TheRateLimitDistortsLargeStepsUnlessExcluded) {
  // The truth has the vehicle's rate limit, 6.5 rad/s, and the commands are
  // large: 4 x the levels (up to 0.56 rad steps, ramps of up to 86 ms).
  // Told the limit (the vehicle file's servo_rate_limit, the default), the
  // monitor leaves the ramps out and recovers d and tau; without it
  // (servo_rate_limit 1000) the ramps read as extra lag.
  const std::vector<Truth> truths{{0.005, 0.030, 6.5}};
  auto run = [&](const std::string& params, double& d, double& tau, double& valid) {
    PluginHarness h("servo_lag", params, options());
    h.configure();
    h.activate();
    SyntheticServos servos(h, truths, 4.0);
    servos.run(3.0);
    d = h.output<ServoLag>("servo_lag").dead_time[0];
    tau = h.output<ServoLag>("servo_lag").time_constant[0];
    valid = h.output<Scalar>("servo_lag_valid").value;
  };
  double d = 0, tau = 0, valid = 0;
  run("{servos: 1}", d, tau, valid);
  EXPECT_EQ(valid, 1.0);
  EXPECT_LT(rel(d, 0.005), kRequired) << d;
  EXPECT_LT(rel(tau, 0.030), kRequired) << tau;
  double d_raw = 0, tau_raw = 0, valid_raw = 0;
  run("{servos: 1, servo_rate_limit: 1000}", d_raw, tau_raw, valid_raw);
  std::printf("[ measured ] rate limit 6.5 rad/s, large steps: excluded d = %.4g ms, tau = %.4g ms; "
              "not excluded d = %.4g ms, tau = %.4g ms (valid %g)\n",
              1e3 * d, 1e3 * tau, 1e3 * d_raw, 1e3 * tau_raw, valid_raw);
  // Not excluded, the ramps either fail the gates (held, NaN here) or
  // bias the estimate well beyond the excluded one's error.
  if (std::isfinite(d_raw) && std::isfinite(tau_raw)) {
    EXPECT_GT(std::abs(d_raw - 0.005) + std::abs(tau_raw - 0.030),
              3.0 * (std::abs(d - 0.005) + std::abs(tau - 0.030)))
        << "d_raw " << d_raw << " tau_raw " << tau_raw << " d " << d << " tau " << tau;
  }
}

TEST(ServoLagMonitor, DoesNotAllocateWhileStepping) {
  const std::vector<Truth> truths{{0.005, 0.030, 6.5}, {0.007, 0.02, 6.5}, {0.001, 0.01, 6.5},
                                  {0.02, 0.05, 6.5}};
  PluginHarness h("servo_lag", "{}", options());
  h.configure();
  h.activate();
  SyntheticServos servos(h, truths);
  servos.run(0.01);
  g_allocations = 0;
  t_counting = true;
  servos.run(5.0);  // window completions, evaluations, publications
  t_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
}

// ------------------------------------------------------------ the real plant

struct PlantRun {
  RunSummary summary;
  std::array<double, 4> dead_time{};
  std::array<double, 4> time_constant{};
  long allocations = 0;
};

// Run `scenario` with the monitor added as task servo_monitor, its final
// estimates read through scenario metrics (as summary.json reports them).
PlantRun run_with_monitor(const std::string& scenario, std::vector<std::string> sets) {
  sets.push_back("tasks.servo_monitor.plugin=servo_lag");
  // stat final over the last 0.5 s: the estimate is NaN until the first
  // identification, and a NaN anywhere in a metric's window makes it NaN.
  std::string metrics = "metrics=[";
  for (int i = 0; i < 4; ++i) {
    metrics += std::string(i ? ", " : "") + "{name: d" + std::to_string(i) +
               ", metric: 'servo_lag.dead_time[" + std::to_string(i) +
               "]', stat: final, window: [WINDOW]}, {name: tau" + std::to_string(i) +
               ", metric: 'servo_lag.time_constant[" + std::to_string(i) +
               "]', stat: final, window: [WINDOW]}";
  }
  metrics += "]";
  PluginLoader loader;
  Scenario probe = load_scenario(OMNIEXEC_SOURCE_DIR "/" + scenario, sets);
  const std::string window = std::to_string(probe.duration - 0.5) + ", " + std::to_string(probe.duration);
  for (std::size_t p; (p = metrics.find("WINDOW")) != std::string::npos;) metrics.replace(p, 6, window);
  sets.push_back(metrics);
  Executive exec(load_scenario(OMNIEXEC_SOURCE_DIR "/" + scenario, sets), loader);
  exec.start("");
  PlantRun r;
  for (int k = 0; k < 100; ++k) exec.tick();
  g_allocations = 0;
  t_counting = true;
  while (exec.tick()) {
  }
  t_counting = false;
  exec.run();  // returns at once: the run is complete
  r.allocations = g_allocations.load();
  r.summary = exec.finish();
  for (const auto& m : r.summary.metrics) {
    const int i = m.config.name.back() - '0';
    if (m.config.name[0] == 'd') r.dead_time[static_cast<std::size_t>(i)] = m.measured;
    if (m.config.name[0] == 't') r.time_constant[static_cast<std::size_t>(i)] = m.measured;
  }
  std::printf("[ measured ] %s: dead time [ms]", scenario.c_str());
  for (double d : r.dead_time) std::printf(" %.4g", 1e3 * d);
  std::printf(", time constant [ms]");
  for (double t : r.time_constant) std::printf(" %.4g", 1e3 * t);
  std::printf("\n");
  return r;
}

TEST(ServoLagMonitorOnThePlant, HoverStepMatchesTheVehicleFile) {
  // hover_step on the cvode plant, the vehicle file's servos: dead time
  // 5 ms, time constant 30 ms, rate limit 6.5 rad/s. The yaw/position step
  // at 3 s slews the tilts by up to 1.15 rad (ramps on the rate limit, left
  // out); the push on/off at 12 s and 14 s moves them smoothly at up to
  // 3 rad/s. The final estimate comes from the last window with an onset
  // (the push ends at 14 s).
  // Tolerances: time constant 2 %; dead time 10 %, because the rate limit
  // also acts on each period's small command jump du: the setpoint takes
  // |du| / R to follow it, about |du| / (2 R) of extra delay (up to 0.3 ms
  // for the 2..3 mrad jumps here). Measured: 5.08 .. 5.28 ms, 29.9 .. 30.0 ms.
  constexpr double kDeadTimeTol = 0.10;
  constexpr double kTimeConstantTol = 0.02;
  const PlantRun r = run_with_monitor("scenarios/hover_step.yaml", {});
  ASSERT_TRUE(r.summary.ok) << r.summary.error;
  EXPECT_EQ(r.allocations, 0) << "allocations on the tick path";
  for (std::size_t i = 0; i < 4; ++i) {
    SCOPED_TRACE("servo " + std::to_string(i));
    EXPECT_LT(rel(r.dead_time[i], 0.005), kDeadTimeTol) << r.dead_time[i];
    EXPECT_LT(rel(r.time_constant[i], 0.030), kTimeConstantTol) << r.time_constant[i];
  }
}

TEST(ServoLagMonitorOnThePlant, StepsWithOtherServoParameters) {
  // tests/servo_id_steps.yaml (tilt steps fed to the plant, no controller)
  // with a slow servo, d = 12.5 ms (fractional), tau = 60 ms, R = 3 rad/s;
  // the monitor told R through its servo_rate_limit.
  const PlantRun r = run_with_monitor(
      "tests/servo_id_steps.yaml",
      {"plant.params.servo_dead_time=0.0125", "plant.params.servo_time_constant=0.06",
       "plant.params.servo_rate_limit=3", "tasks.servo_monitor.params.servo_rate_limit=3"});
  ASSERT_TRUE(r.summary.ok) << r.summary.error;
  for (std::size_t i = 0; i < 4; ++i) {
    SCOPED_TRACE("servo " + std::to_string(i));
    EXPECT_LT(rel(r.dead_time[i], 0.0125), kRequired) << r.dead_time[i];
    EXPECT_LT(rel(r.time_constant[i], 0.06), kRequired) << r.time_constant[i];
  }
}

}  // namespace
}  // namespace omniexec
