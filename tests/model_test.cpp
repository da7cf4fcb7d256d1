// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The control model (scenario `model:`): the tasks' vehicle-keyed defaults
// come from the model vehicle with its mismatch, the plant's from the
// scenario's `vehicle:`. Through the real binary and plugins: a mass error
// seen by the stack only moves the hover; wall_push's force estimate holds
// at 2 % k_f error and fails at 5 % and 20 % (the expectation can fail);
// drawn errors follow the seed; bad input names the key and the file.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <string>
#include <vector>

#include "support.hpp"

namespace omniexec {
namespace {

double metric(const YAML::Node& summary, const std::string& name) {
  for (const auto& m : summary["metrics"]) {
    if (m["name"].as<std::string>() == name) return m["measured"].as<double>();
  }
  ADD_FAILURE() << "no metric " << name;
  return NAN;
}

TEST(Model, AMismatchReachesTheTasksNotThePlant) {
  const std::vector<std::string> base = {"--set", "duration=3", "--set", "expect=[]", "--set", "timeline=[]", "--set",
                                         "metrics=[{name: z_err, metric: 'state.p_WB.z - reference.p_WB.z', stat: final}]"};
  const test::ScenarioRun ideal = test::run_scenario("scenarios/hover_step.yaml", "model_ideal", base);
  ASSERT_EQ(ideal.r.code, 0) << ideal.r.err;
  EXPECT_LT(std::abs(metric(ideal.summary, "z_err")), 1e-3);
  EXPECT_FALSE(ideal.summary["model"]);  // no model: no key
  std::vector<std::string> heavier = base;
  heavier.insert(heavier.end(), {"--set", "model={mismatch: {body.mass: 0.1}}"});
  const test::ScenarioRun m = test::run_scenario("scenarios/hover_step.yaml", "model_mass", heavier);
  ASSERT_EQ(m.r.code, 0) << m.r.err;
  // The stack believes the body 10 % heavier than the plant's: the hover moves.
  EXPECT_GT(std::abs(metric(m.summary, "z_err")), 0.05);
  const YAML::Node mm = m.summary["model"]["mismatch"][0];
  EXPECT_EQ(mm["key"].as<std::string>(), "body.mass");
  EXPECT_DOUBLE_EQ(mm["error"].as<double>(), 0.1);
  EXPECT_DOUBLE_EQ(mm["plant_value"].as<double>(), 1.3);
  EXPECT_DOUBLE_EQ(mm["model_value"].as<double>(), 1.3 * 1.1);
  // The same error given as a model file of its own: the same run.
  const auto dir = test::temp_dir("model_file");
  std::string text = test::read_file(test::source_path("scenarios/vehicles/omniquad.yaml"));
  const auto at = text.find("mass: 1.3 ");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 10, "mass: 1.4300000000000002 ");
  const std::string file = test::write_file(dir / "heavier.yaml", text);
  std::vector<std::string> own = base;
  own.insert(own.end(), {"--set", "model={vehicle: " + file + "}"});
  const test::ScenarioRun f = test::run_scenario("scenarios/hover_step.yaml", "model_own_file", own);
  ASSERT_EQ(f.r.code, 0) << f.r.err;
  EXPECT_DOUBLE_EQ(metric(f.summary, "z_err"), metric(m.summary, "z_err"));
  EXPECT_EQ(f.summary["model"]["vehicle_file"].as<std::string>(), file);
}

TEST(Model, WallPushsForceEstimateFailsWhenTheStacksKfIsWrong) {
  // The expectation force_estimated (below 10 %) guards k_f: 2 % passes,
  // 5 % and 20 % fail (docs/vehicle.md).
  for (const auto& [error, pass] : {std::pair<const char*, bool>{"0.02", true}, {"0.05", false}, {"0.2", false}}) {
    SCOPED_TRACE(error);
    const test::ScenarioRun x = test::run_scenario("scenarios/wall_push.yaml", std::string("model_kf_") + error,
                      {"--set", std::string("model={mismatch: {rotor.k_f: ") + error + "}}"});
    bool found = false;
    for (const auto& e : x.summary["expectations"]) {
      if (e["name"].as<std::string>() != "force_estimated") continue;
      found = true;
      EXPECT_EQ(e["pass"].as<bool>(), pass) << e["measured"].as<double>();
    }
    EXPECT_TRUE(found);
    if (!pass) EXPECT_EQ(x.r.code, 1);
  }
}

TEST(Model, ADrawnMismatchFollowsTheSeed) {
  const std::vector<std::string> drawn = {"--set", "duration=0.1", "--set", "expect=[]", "--set", "metrics=[]",
                                          "--set", "model={mismatch: {rotor.k_f: {sigma: 0.05}, body.mass: {sigma: 0.05}}}"};
  auto errors = [&](const std::string& tag, const std::string& seed) {
    std::vector<std::string> a = drawn;
    a.insert(a.end(), {"--set", "seed=" + seed});
    const test::ScenarioRun x = test::run_scenario("scenarios/hover_step.yaml", tag, a);
    EXPECT_EQ(x.r.code, 0) << x.r.err;
    return std::vector<double>{x.summary["model"]["mismatch"][0]["error"].as<double>(),
                               x.summary["model"]["mismatch"][1]["error"].as<double>()};
  };
  const auto a = errors("model_seed_a", "1");
  const auto b = errors("model_seed_b", "1");
  const auto c = errors("model_seed_c", "2");
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_NE(a[0], a[1]);  // a stream per key
  for (double e : a) EXPECT_LT(std::abs(e), 0.25);  // 5 sigma
}

TEST(Model, BadInputNamesTheKeyAndTheFile) {
  const std::string s = test::source_path("scenarios/hover_step.yaml");
  struct Case {
    std::string set, message;
  };
  const std::vector<Case> cases = {
      {"model={mismatch: {rotor.k_x: 0.1}}", "no number or list of numbers 'rotor.k_x' in the model's vehicle file"},
      {"model={mismatch: {rotor.k_f: -1}}", "a relative error must be in (-1, 10)"},
      {"model={mismatch: {rotor.k_f: {sigma: 0.9}}}", "sigma must be in (0, 0.5)"},
      {"model={mismatch: {rotor.k_f: {spread: 0.1}}}", "spread"},
      {"model={vehicle: no_such.yaml}", "no_such.yaml' does not exist"},
      {"model={mismatch: {servo.alpha_min: 1.5}}",
       "(parameter 'servo_alpha_min' of plugin omni_static, unit rad) (vehicle file chosen by"},
  };
  for (const auto& c : cases) {
    const auto r = test::run_cli({"check", s, "--set", c.set}, "model_bad");
    EXPECT_EQ(r.code, 2) << c.set;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.set << "\n" << r.err;
  }
  // The mismatch that made a value invalid is named with it.
  const auto r = test::run_cli({"check", s, "--set", "model={mismatch: {servo.alpha_min: 1.5}}"}, "model_bad");
  EXPECT_NE(r.err.find("with the mismatch 150 % of --set model="), std::string::npos) << r.err;
}

}  // namespace
}  // namespace omniexec
