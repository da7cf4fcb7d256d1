// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The realistic stack through the real binary: hover_step with the sensors
// (omni_sensors) and the state estimator (ekf) in place of the plant's
// truth: its expectations pass; the estimate's errors against the truth are
// consistent with the filter's own standard deviations over 10 seeds
// (normalised estimation error squared inside chi-square bounds); the logs
// stay byte-identical for a seed; nothing allocates on the tick.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>

#include <cmath>
#include <string>
#include <vector>

#include "support.hpp"

namespace omniexec {
namespace {

const std::vector<std::string> kRealistic = {
    "--set", "plant.remap={state: state_meas}", "--set", "tasks.sensors={plugin: omni_sensors}",
    "--set", "tasks.ekf={plugin: ekf}", "--set", "tasks.estimator.remap={actuator_state: actuator_meas}"};

std::vector<std::string> with(std::vector<std::string> extra) {
  std::vector<std::string> a = kRealistic;
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

TEST(Realism, HoverStepOnSensorsAndTheEkfMeetsItsExpectations) {
  const test::ScenarioRun x = test::run_scenario("scenarios/hover_step.yaml", "realism_hover", kRealistic);
  ASSERT_EQ(x.r.code, 0) << x.r.out << x.r.err;
  EXPECT_EQ(x.summary["tick_allocations"]["heap"].as<int>(), 0);
  const test::TickLog log = test::read_tick_log(test::read_file(x.out / "log.csv"));
  double worst = 0;
  for (const auto& [tick, row] : log.rows) {
    if (tick < 1000) continue;
    const double e = std::hypot(log.at(tick, "state.p_WB.x") - log.at(tick, "state_true.p_WB.x"),
                                log.at(tick, "state.p_WB.y") - log.at(tick, "state_true.p_WB.y"),
                                log.at(tick, "state.p_WB.z") - log.at(tick, "state_true.p_WB.z"));
    worst = std::max(worst, e);
  }
  EXPECT_LT(worst, 0.005);  // m: 5 mm, ten times the motion capture's noise
  EXPECT_GT(worst, 1e-5);   // and not the truth passed through
}

TEST(Realism, TheEkfsErrorsAreConsistentWithItsCovarianceOverSeeds) {
  // NEES of position (3 dof) and attitude (3 dof) at 10 times, averaged over
  // N = 10 seeds: N * mean ~ chi^2(3 N) for a consistent filter; 99.9 %
  // bounds of chi^2(30) / 10 are [1.16, 6.36]. The standard deviations are
  // the diagonal of the filter's covariance (estimator_status).
  constexpr int kSeeds = 10;
  std::vector<double> nees_p(10, 0.0), nees_r(10, 0.0);
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const test::ScenarioRun x = test::run_scenario(
        "scenarios/hover_step.yaml", "realism_nees_" + std::to_string(seed),
        with({"--set", "seed=" + std::to_string(seed), "--set", "duration=6", "--set", "expect=[]", "--set",
              "metrics=[]", "--set", "timeline=[{at: 3.0, set: {reference.p_WB: [0.5, 0.2, 1.2]}}]"}));
    ASSERT_EQ(x.r.code, 0) << x.r.err;
    const test::TickLog log = test::read_tick_log(test::read_file(x.out / "log.csv"));
    for (int i = 0; i < 10; ++i) {
      const std::int64_t k = 1000 + 500 * i;
      for (int a = 0; a < 3; ++a) {
        const char* ax[3] = {"x", "y", "z"};
        const double e = log.at(k, std::string("state.p_WB.") + ax[a]) - log.at(k, std::string("state_true.p_WB.") + ax[a]);
        const double s = log.at(k, std::string("estimator_status.p_std.") + ax[a]);
        nees_p[static_cast<std::size_t>(i)] += e * e / (s * s) / kSeeds;
      }
      auto q = [&](const std::string& sig) {
        return Eigen::Quaterniond(log.at(k, sig + ".q_WB.w"), log.at(k, sig + ".q_WB.x"), log.at(k, sig + ".q_WB.y"),
                                  log.at(k, sig + ".q_WB.z"));
      };
      const Eigen::AngleAxisd d(q("state").conjugate() * q("state_true"));
      const Eigen::Vector3d e = d.angle() * d.axis();
      for (int a = 0; a < 3; ++a) {
        const char* ax[3] = {"x", "y", "z"};
        const double s = log.at(k, std::string("estimator_status.att_std.") + ax[a]);
        nees_r[static_cast<std::size_t>(i)] += e[a] * e[a] / (s * s) / kSeeds;
      }
    }
  }
  int inside_p = 0, inside_r = 0;
  std::string shown;
  for (int i = 0; i < 10; ++i) {
    inside_p += nees_p[static_cast<std::size_t>(i)] >= 1.16 && nees_p[static_cast<std::size_t>(i)] <= 6.36;
    inside_r += nees_r[static_cast<std::size_t>(i)] >= 1.16 && nees_r[static_cast<std::size_t>(i)] <= 6.36;
    shown += " " + std::to_string(nees_p[static_cast<std::size_t>(i)]) + "/" +
             std::to_string(nees_r[static_cast<std::size_t>(i)]);
  }
  std::printf("NEES position/attitude at t = 1, 1.5, ..., 5.5 s:%s\n", shown.c_str());
  EXPECT_GE(inside_p, 8) << shown;
  EXPECT_GE(inside_r, 8) << shown;
}

TEST(Realism, WithoutServoFeedbackTheObserverUsesTheCommandsThroughItsServoModel) {
  // wall_push's force estimate with the observer on telemetry and no servo
  // feedback: reading the (absent) measured tilts it fails; taking the
  // tilts from the allocator's commands through the model's servo model it
  // passes.
  auto force_estimated = [](const std::string& mode) -> double {
    const test::ScenarioRun x = test::run_scenario(
        "scenarios/wall_push.yaml", "realism_observer_" + mode,
        {"--set", "tasks.sensors={plugin: omni_sensors, params: {servo_feedback: false}}", "--set",
         "tasks.estimator={plugin: momentum, remap: {actuator_state: actuator_meas, actuator_cmd_prev: actuator_cmd}, "
         "delayed: [actuator_cmd_prev], params: {actuators: " + mode + "}}"});
    for (const auto& e : x.summary["expectations"]) {
      if (e["name"].as<std::string>() == "force_estimated") return e["measured"].as<double>();
    }
    return NAN;
  };
  EXPECT_GT(force_estimated("measured"), 0.5);
  EXPECT_LT(force_estimated("commanded_tilts"), 0.02);
}

TEST(Realism, TheRealisticStackIsDeterministic) {
  test::expect_deterministic(test::source_path("scenarios/hover_step.yaml"),
                             with({"--no-plots", "--set", "duration=5"}), "realism_determinism");
}

}  // namespace
}  // namespace omniexec
