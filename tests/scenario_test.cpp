// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// Scenario parsing, parameter validation and --set overrides: every error
// names the file, line and column, and the key.
#include <gtest/gtest.h>

#include "executive.hpp"
#include "params.hpp"
#include "yaml_reader.hpp"
#include "support.hpp"

namespace omniexec {
namespace {

const std::string kBase =
    "name: parse\n"                                       // line 1
    "duration: 0.01\n"                                    // 2
    "vehicle: vehicle.yaml\n"                             // 3
    "plant:\n"                                            // 4
    "  plugin: integrator\n"                              // 5
    "  remap: {u: rate_cmd}\n"                            // 6
    "signals:\n"                                          // 7
    "  seed_value: {type: scalar, init: {value: 2}}\n"    // 8
    "tasks:\n"                                            // 9
    "  a:\n"                                              // 10
    "    plugin: relay\n"                                 // 11
    "    remap: {in: seed_value, out: rate_cmd}\n"        // 12
    "    params:\n"                                       // 13
    "      gain: 2\n";                                    // 14

std::string dir() {
  static const std::string d = [] {
    auto p = test::temp_dir("scenario");
    test::write_file(p / "vehicle.yaml", "body:\n  mass: 3.5\n  bad: [1, 2]\n");
    return p.string();
  }();
  return d;
}

std::string file_with(const std::string& name, const std::string& text) {
  return test::write_file(std::filesystem::path(dir()) / (name + ".yaml"), text);
}

std::string error_of(const std::string& name, const std::string& text,
                     const std::vector<std::string>& sets = {}) {
  static PluginLoader loader;
  const std::string path = file_with(name, text);
  try {
    Executive exec(load_scenario(path, sets), loader);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Scenario, ValidScenarioTakesVehicleDefaults) {
  EXPECT_EQ(error_of("ok", kBase), "(no error)");
}

TEST(Scenario, EveryVehicleKeyIsReadAndTheFileIsNotChanged) {
  // Regression: walking the vehicle tree once must not corrupt it for the
  // next parameter (yaml-cpp assignment overwrites shared nodes).
  const auto vehicle = std::filesystem::path(dir()) / "vehicle_two.yaml";
  test::write_file(vehicle, "body:\n  mass: 3.5\n  offset: 7\n");
  static PluginLoader loader;
  auto lib = loader.load("relay");
  const ConfigNode root = load_config_file(vehicle.string(), "vehicle file");
  for (int round = 0; round < 2; ++round) {
    const ParamSet p = validate_params(lib->spec(), "relay", ConfigNode{}, &root);
    EXPECT_DOUBLE_EQ(p.get_double("mass"), 3.5);
    EXPECT_DOUBLE_EQ(p.get_double("offset"), 7.0);
    EXPECT_NE(p.where("offset").find("vehicle_two.yaml:3:11"), std::string::npos) << p.where("offset");
    EXPECT_EQ(p.where("gain"), "default");
  }
  EXPECT_EQ(read_double(root["body"]["mass"]), 3.5);
  EXPECT_EQ(read_double(root["body"]["offset"]), 7.0);
}

TEST(Scenario, TasksOutOfNameOrderKeepTheirOwnParameters) {
  // Regression: sorting the tasks by name must not exchange or lose their
  // params (yaml-cpp Node assignment overwrites shared nodes).
  const std::string path = file_with("order", kBase +
      "  zeta:\n    plugin: relay\n    remap: {in: seed_value, out: z_out, steps: zs}\n"
      "    params: {gain: 3, offset: 5}\n"
      "  beta:\n    plugin: relay\n    remap: {in: seed_value, out: b_out, steps: bs}\n"
      "    params: {gain: 4}\n");
  const Scenario s = load_scenario(path, {"tasks.zeta.params.offset=6"});
  ASSERT_EQ(s.tasks.size(), 3u);
  EXPECT_EQ(s.tasks[0].instance, "a");
  EXPECT_EQ(read_double(s.tasks[0].params["gain"]), 2);
  EXPECT_EQ(s.tasks[1].instance, "beta");
  EXPECT_EQ(read_double(s.tasks[1].params["gain"]), 4);
  EXPECT_FALSE(s.tasks[1].params["offset"].present());
  EXPECT_EQ(s.tasks[2].instance, "zeta");
  EXPECT_EQ(read_double(s.tasks[2].params["gain"]), 3);
  EXPECT_EQ(read_double(s.tasks[2].params["offset"]), 6);
}

TEST(Scenario, YamlSyntaxErrorNamesLine) {
  const std::string err = error_of("syntax", "name: x\nduration: [1,\n");
  EXPECT_NE(err.find("syntax.yaml:3:1: YAML syntax error"), std::string::npos) << err;
}

TEST(Scenario, UnknownTopLevelKey) {
  const std::string err = error_of("unknown", kBase + "durationn: 3\n");
  EXPECT_NE(err.find("unknown.yaml:15:1: durationn: unknown key (allowed: name, description,"),
            std::string::npos) << err;
}

TEST(Scenario, MissingAndBadValues) {
  EXPECT_NE(error_of("noname", "duration: 1\n").find("noname.yaml:1:1: name: missing"), std::string::npos);
  std::string text = kBase;
  text.replace(text.find("duration: 0.01"), 14, "duration: -1");
  std::string err = error_of("negdur", text);
  EXPECT_NE(err.find("negdur.yaml:2:11: duration: must be > 0, got -1"), std::string::npos) << err;
  text = kBase;
  text.replace(text.find("duration: 0.01"), 14, "duration: abc");
  err = error_of("strdur", text);
  EXPECT_NE(err.find("strdur.yaml:2:11: duration: expected a number, got 'abc'"), std::string::npos) << err;
  text = kBase;
  text.replace(text.find("duration: 0.01"), 14, "duration: 0.0105");
  err = error_of("fracdur", text);
  EXPECT_NE(err.find("is not a whole number of base periods"), std::string::npos) << err;
}

TEST(Scenario, UnknownParameterListsTheDeclaredOnes) {
  const std::string err = error_of("unkparam", kBase + "      gian: 3\n");
  EXPECT_NE(err.find("unkparam.yaml:15:7: tasks.a.params.gian: plugin relay has no parameter 'gian' "
                     "(it has: gain, offset, fail_configure, count, label, weights, mass, nan_at)"),
            std::string::npos) << err;
}

TEST(Scenario, IllTypedParameter) {
  std::string err = error_of("type1", kBase + "      count: 2.5\n");
  EXPECT_NE(err.find("type1.yaml:15:14: tasks.a.params.count: expected an integer, got '2.5'"),
            std::string::npos) << err;
  err = error_of("type2", kBase + "      fail_configure: maybe\n");
  EXPECT_NE(err.find("type2.yaml:15:23: tasks.a.params.fail_configure: expected true or false, got 'maybe'"),
            std::string::npos) << err;
  err = error_of("type3", kBase + "      weights: [1, 2]\n");
  EXPECT_NE(err.find("type3.yaml:15:16: tasks.a.params.weights: expected 3 numbers, got 2"),
            std::string::npos) << err;
  err = error_of("type4", kBase + "      label: [1]\n");
  EXPECT_NE(err.find("tasks.a.params.label: expected a string"), std::string::npos) << err;
}

TEST(Scenario, OutOfRangeParameter) {
  std::string err = error_of("range1", kBase + "      offset: 101\n");
  EXPECT_NE(err.find("range1.yaml:15:15: tasks.a.params.offset: 101 is outside [-100, 100] "
                     "(parameter 'offset' of plugin relay, unit 1)"),
            std::string::npos) << err;
  err = error_of("range2", kBase + "      weights: [1, 9, 3]\n");
  EXPECT_NE(err.find("range2.yaml:15:20: tasks.a.params.weights[1]: 9 is outside [0, 5]"),
            std::string::npos) << err;
}

TEST(Scenario, RequiredParameterAndVehicleFile) {
  std::string text = kBase;
  text.replace(text.find("vehicle: vehicle.yaml\n"), 22, "");
  std::string err = error_of("required", text);
  EXPECT_NE(err.find("tasks.a.params.mass: plugin relay requires parameter 'mass' (double, unit kg): "
                     "give it in the scenario or as 'body.mass' in the vehicle file"),
            std::string::npos) << err;
  text = kBase;
  text.replace(text.find("vehicle.yaml"), 12, "missing_vehicle.yaml");
  err = error_of("novehicle", text);
  EXPECT_NE(err.find("novehicle.yaml:3:10: vehicle: vehicle file '"), std::string::npos) << err;
  EXPECT_NE(err.find("missing_vehicle.yaml' does not exist"), std::string::npos) << err;
}

TEST(Scenario, BadValueInVehicleFileNamesTheVehicleFile) {
  test::write_file(std::filesystem::path(dir()) / "vehicle_bad.yaml", "body:\n  mass: -2\n");
  std::string text = kBase;
  text.replace(text.find("vehicle.yaml"), 12, "vehicle_bad.yaml");
  const std::string err = error_of("badvehicle", text);
  EXPECT_NE(err.find("vehicle_bad.yaml:2:9: body.mass: -2 is outside [0, 100]"), std::string::npos) << err;
}

TEST(Scenario, SetOverridesAnyValueAndIsNamedInErrors) {
  const std::string path = file_with("set", kBase);
  Scenario s = load_scenario(path, {"duration=0.02", "tasks.a.params.offset=7", "seed=9"});
  EXPECT_DOUBLE_EQ(s.duration, 0.02);
  EXPECT_EQ(s.seed, 9u);
  ASSERT_EQ(s.tasks.size(), 1u);
  EXPECT_EQ(read_double(s.tasks[0].params["offset"]), 7);
  std::string err = error_of("set2", kBase, {"tasks.a.params.offset=700"});
  EXPECT_NE(err.find("--set tasks.a.params.offset=700: tasks.a.params.offset: 700 is outside"),
            std::string::npos) << err;
  err = error_of("set3", kBase, {"no_equals_sign"});
  EXPECT_NE(err.find("--set no_equals_sign: expected key=value"), std::string::npos) << err;
  err = error_of("set4", kBase, {"duration.x=1"});
  EXPECT_NE(err.find("'duration' is not a map"), std::string::npos) << err;
}

TEST(Scenario, SetPlantPluginWorksWithShorthand) {
  std::string text = kBase;
  const std::string plant_block = "plant:\n  plugin: integrator\n  remap: {u: rate_cmd}\n";
  text.replace(text.find(plant_block), plant_block.size(), "plant: integrator\n");
  text.replace(text.find("out: rate_cmd"), 13, "out: u");
  const std::string path = file_with("shorthand", text);
  Scenario s = load_scenario(path, {"plant.params.x0=4"});
  EXPECT_EQ(s.plant.plugin, "integrator");
  EXPECT_EQ(read_double(s.plant.params["x0"]), 4);
  Scenario s2 = load_scenario(path, {"plant.plugin=source"});
  EXPECT_EQ(s2.plant.plugin, "source");
}

TEST(Scenario, TimelineErrors) {
  std::string err = error_of("tl1", kBase + "timeline:\n  - {at: -1, set: {seed_value.value: 1}}\n");
  EXPECT_NE(err.find("tl1.yaml:16:10: timeline[0].at: event time -1 s is negative"),
            std::string::npos) << err;
  // After the end: allowed (a --set duration may cut a run short), with a warning.
  const Scenario late = load_scenario(file_with("tl1b", kBase + "timeline:\n  - {at: 5, set: {seed_value.value: 1}}\n"));
  ASSERT_EQ(late.warnings.size(), 1u);
  EXPECT_NE(late.warnings[0].find("tl1b.yaml:16:10: timeline[0] at 5 s is after the end of the run (0.01 s): it will not fire"),
            std::string::npos) << late.warnings[0];
  err = error_of("tl2", kBase + "timeline:\n  - {at: 0, set: {rate_cmd.value: 1}}\n");
  EXPECT_NE(err.find("timeline[0].set.rate_cmd.value: 'rate_cmd' is not a scenario signal"),
            std::string::npos) << err;
  err = error_of("tl3", kBase + "timeline:\n  - {at: 0, set: {seed_value.valu: 1}}\n");
  EXPECT_NE(err.find("signal 'seed_value' (type scalar) has no field 'valu' (fields: value)"),
            std::string::npos) << err;
  err = error_of("tl4", kBase + "timeline:\n  - {at: 0, param: {task: zz, name: offset, value: 1}}\n");
  EXPECT_NE(err.find("timeline[0].param.task: no task named 'zz'"), std::string::npos) << err;
}

TEST(Scenario, ExpectationErrors) {
  std::string err = error_of("ex1", kBase + "expect:\n  - {metric: 'seed_value.value +', below: 1}\n");
  EXPECT_NE(err.find("ex1.yaml:16:14: expect[0].metric:"), std::string::npos) << err;
  err = error_of("ex2", kBase + "expect:\n  - {metric: 'nope.value', below: 1}\n");
  EXPECT_NE(err.find("unknown name 'nope.value'"), std::string::npos) << err;
  EXPECT_NE(err.find("(signals: rate_cmd, seed_value, steps, x, and t)"), std::string::npos) << err;
  err = error_of("ex3", kBase + "expect:\n  - {metric: 'x.value', stat: median, below: 1}\n");
  EXPECT_NE(err.find("unknown stat 'median'"), std::string::npos) << err;
  err = error_of("ex4", kBase + "expect:\n  - {metric: 'x.value'}\n");
  EXPECT_NE(err.find("give exactly one bound"), std::string::npos) << err;
  err = error_of("ex5", kBase + "expect:\n  - {metric: 'x.value', window: [0.5, 0.2], below: 1}\n");
  EXPECT_NE(err.find("expect[0].window: expected [t_start, t_end]"), std::string::npos) << err;
  const Scenario cut = load_scenario(file_with("ex6", kBase + "expect:\n  - {metric: 'x.value', window: [0, 9], below: 1}\n"));
  ASSERT_EQ(cut.warnings.size(), 1u);
  EXPECT_NE(cut.warnings[0].find("window [0, 9] s ends after the run (0.01 s): cut to the end"), std::string::npos);
  EXPECT_DOUBLE_EQ(cut.expectations[0].t1, 0.01);
  err = error_of("ex7", kBase + "expect:\n  - {metric: 'x.value', timing: tick, below: 1}\n");
  EXPECT_NE(err.find("give exactly one of 'metric'"), std::string::npos) << err;
  err = error_of("ex8", kBase + "expect:\n  - {timing: nosuch, below: 1}\n");
  EXPECT_NE(err.find("expect[0].timing: unknown timing 'nosuch'"), std::string::npos) << err;
  err = error_of("ex9", kBase + "expect:\n  - {timing: tick, stat: rms, below: 1}\n");
  EXPECT_NE(err.find("unknown stat 'rms' (use p50, p99, p99.9, max, mean or count)"), std::string::npos) << err;
}

TEST(Scenario, SettlingTimeNeedsABandAndMeasuresTheRun) {
  std::string err = error_of("st1", kBase + "metrics:\n  - {metric: 'x.value', stat: settling_time}\n");
  EXPECT_NE(err.find("st1.yaml:16:31: metrics[0].stat: stat settling_time needs 'band: x'"), std::string::npos) << err;
  err = error_of("st2", kBase + "metrics:\n  - {metric: 'x.value', stat: settling_time, band: -1}\n");
  EXPECT_NE(err.find("st2.yaml:16:52: metrics[0].band: band -1 must be finite and >= 0"), std::string::npos) << err;
  err = error_of("st3", kBase + "expect:\n  - {metric: 'x.value', stat: max, band: 1, below: 2}\n");
  EXPECT_NE(err.find("st3.yaml:16:42: expect[0].band: 'band' is only for stat settling_time (this one is 'max')"),
            std::string::npos) << err;
  err = error_of("st4", kBase + "metrics:\n  - {metric: 'x.value', stat: median}\n");
  EXPECT_NE(err.find("(use final, max, min, mean, rms, max_abs or settling_time)"), std::string::npos) << err;
  // A run: x' = 2 (the relay sends one + 1), x(0) = 0, for 1 s at 1 kHz.
  // |1 - x| <= 0.1 from x = 0.9 (t = 0.45 s) to x = 1.1 (t = 0.55 s), then
  // outside: not settled over [0, 1]; over [0, 0.5] it settles 0.45 s after
  // the start, over [0.2, 0.5] 0.25 s after its start.
  const std::string text =
      "name: settle\nduration: 1.0\nplant: {plugin: integrator, remap: {u: rate_cmd}}\n"
      "signals:\n  one: {type: scalar, init: {value: 1}}\n"
      "tasks:\n  a: {plugin: relay, params: {mass: 1}, remap: {in: one, out: rate_cmd}}\n"
      "record: {enabled: false}\n"
      "expect:\n  - {name: settles, metric: '1 - x.value', stat: settling_time, band: 0.1, window: [0, 0.5], below: 0.46}\n"
      "metrics:\n"
      "  - {name: whole, metric: '1 - x.value', stat: settling_time, band: 0.1}\n"
      "  - {name: late, metric: '1 - x.value', stat: settling_time, band: 0.1, window: [0.2, 0.5]}\n";
  PluginLoader loader;
  Executive exec(load_scenario(file_with("settle", text)), loader);
  exec.start("");
  exec.run();
  const RunSummary r = exec.finish();
  ASSERT_TRUE(r.error.empty()) << r.error;
  ASSERT_EQ(r.expectations.size(), 1u);
  ASSERT_EQ(r.metrics.size(), 2u);
  constexpr double kTick = 1.5e-3;  // the value is the time of a tick: within a tick of the closed form
  EXPECT_NEAR(r.expectations[0].measured, 0.45, kTick);
  EXPECT_TRUE(r.expectations[0].pass);
  EXPECT_TRUE(std::isnan(r.metrics[0].measured));
  EXPECT_NEAR(r.metrics[1].measured, 0.25, kTick);
  EXPECT_NEAR(r.metrics[1].measured + 0.2, r.expectations[0].measured, 1e-9);
}

TEST(Scenario, QuaternionFieldsTakeRollPitchYaw) {
  const std::string path = file_with("rpy", kBase +
      "initial_state: {p_WB: [1, 2, 3], q_WB: {rpy: [0, 0, 1.0]}}\n");
  Scenario s = load_scenario(path);
  EXPECT_DOUBLE_EQ(s.initial_state.p_WB[2], 3);
  EXPECT_NEAR(s.initial_state.q_WB[0], std::cos(0.5), 1e-15);
  EXPECT_NEAR(s.initial_state.q_WB[3], std::sin(0.5), 1e-15);
  const std::string err = error_of("rpybad", kBase + "initial_state: {q_WB: [1, 0, 0]}\n");
  EXPECT_NE(err.find("field 'q_WB' has 4 elements, got 3 (a quaternion also takes {rpy: [roll, pitch, yaw]})"),
            std::string::npos) << err;
}

TEST(Scenario, QuaternionGivenAsNumbersMustBeUnit) {
  const std::string err = error_of("qnorm", kBase + "initial_state: {q_WB: [1, 0, 0, 0.1]}\n");
  EXPECT_NE(err.find("qnorm.yaml:15:23: initial_state.q_WB: quaternion (w, x, y, z) must be unit, its norm is 1.004987562112089"),
            std::string::npos) << err;
  const Scenario s = load_scenario(file_with("qok", kBase + "initial_state: {q_WB: [0, 0, 0, 1]}\n"));
  EXPECT_DOUBLE_EQ(s.initial_state.q_WB[3], 1.0);
}

TEST(Scenario, SetExpandsTaskShorthandAndLocatesListOverrides) {
  std::string text = kBase + "  b: source\n";
  const std::string path = file_with("taskshort", text);
  const Scenario s = load_scenario(path, {"tasks.b.rate=500"});
  EXPECT_EQ(s.tasks[1].plugin, "source");
  EXPECT_DOUBLE_EQ(s.tasks[1].rate_hz, 500);
  // An error inside a list given by --set names the override.
  std::string err = error_of("listset", kBase, {"timeline=[{at: -2, set: {seed_value.value: 1}}]"});
  EXPECT_NE(err.find("--set timeline=[{at: -2, set: {seed_value.value: 1}}]: timeline[0].at: event time -2 s is negative"),
            std::string::npos) << err;
  // A map created by --set names the override too.
  err = error_of("newmap", kBase, {"tasks.extra.plugin=nosuchplugin"});
  EXPECT_NE(err.find("--set tasks.extra.plugin=nosuchplugin: tasks.extra.plugin: plugin 'nosuchplugin' not found"),
            std::string::npos) << err;
}

}  // namespace
}  // namespace omniexec
