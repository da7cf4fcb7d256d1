// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// Stop conditions (scenario `stop_if:`): the run ends at the first tick at
// which one holds, with its name, condition, subject value and time in the
// result, the console and summary.json (exit 1); `after` delays a
// condition; a condition that never holds changes nothing; refusals name
// the file and line. With the real loader and the test plugins.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "executive.hpp"
#include "support.hpp"

namespace omniexec {
namespace {

// x = integral of 1: x = k / 1000 at tick k (the plant has advanced k times).
std::string scenario_with(const std::string& stop_if) {
  return "name: stops\nduration: 1\nrate: 1000\n"
         "plant:\n  plugin: integrator\n  remap: {u: one}\n"
         "signals:\n  one: {type: scalar, init: {value: 1}}\n"
         "tasks:\n  count:\n    plugin: source\n    remap: {out: ticks}\n"
         "metrics:\n  - {name: final_x, metric: x.value, stat: final}\n" +
         stop_if;
}

std::string write(const std::string& name, const std::string& text) {
  return test::write_file(test::temp_dir("stop_test") / (name + ".yaml"), text);
}

RunSummary run(const std::string& name, const std::string& text) {
  static PluginLoader loader;
  Executive exec(load_scenario(write(name, text)), loader);
  exec.start("");
  exec.run();
  return exec.finish();
}

std::string load_error(const std::string& name, const std::string& text) {
  try {
    static PluginLoader loader;
    Executive exec(load_scenario(write(name, text)), loader);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(StopIf, EndsTheRunAtTheFirstTickItHolds) {
  const RunSummary r = run("first", scenario_with("stop_if:\n  - name: far\n    when: x.value > 0.0505\n"
                                                  "  - t > 0.9\n"));
  EXPECT_FALSE(r.ok);
  ASSERT_TRUE(r.stopped_by.has_value());
  EXPECT_EQ(r.stopped_by->name, "far");
  EXPECT_EQ(r.stopped_by->condition, "x.value > 0.0505");
  EXPECT_EQ(r.stopped_by->subject, "x.value");
  EXPECT_EQ(r.stopped_by->tick, 51);  // x = 0.051 > 0.0505, x = 0.050 is not
  EXPECT_DOUBLE_EQ(r.stopped_by->t, 0.051);
  EXPECT_NEAR(r.stopped_by->value, 0.051, 1e-12);
  EXPECT_EQ(r.ticks, 52);  // ticks 0..51, the plant not advanced after the stop
  EXPECT_NE(r.error.find("stop condition 'far' (x.value > 0.0505) held at t = 0.051 s: x.value = 0.051"),
            std::string::npos) << r.error;
  EXPECT_NE(r.error.find("first.yaml:"), std::string::npos) << r.error;
  ASSERT_EQ(r.metrics.size(), 1u);
  EXPECT_NEAR(r.metrics[0].measured, 0.051, 1e-12);  // the last tick run was sampled
}

TEST(StopIf, TheFirstConditionInOrderWinsAndAfterDelaysOne) {
  // Both hold from the start; the first listed ends the run at tick 0.
  RunSummary r = run("order", scenario_with("stop_if:\n  - t >= 0\n  - {name: b, when: t >= 0}\n"));
  ASSERT_TRUE(r.stopped_by.has_value());
  EXPECT_EQ(r.stopped_by->name, "stop_if_0");
  EXPECT_EQ(r.stopped_by->tick, 0);
  // after: not evaluated before 0.2 s.
  r = run("after", scenario_with("stop_if:\n  - {name: late, when: x.value >= 0, after: 0.2}\n"));
  ASSERT_TRUE(r.stopped_by.has_value());
  EXPECT_EQ(r.stopped_by->tick, 200);
  // A condition without a comparison: its value is not reported.
  r = run("nocmp", scenario_with("stop_if:\n  - {name: any, when: \"x.value - 0.01\", after: 0.5}\n"));
  ASSERT_TRUE(r.stopped_by.has_value());
  EXPECT_EQ(r.stopped_by->subject, "");
  EXPECT_TRUE(std::isnan(r.stopped_by->value));
}

TEST(StopIf, AConditionThatNeverHoldsChangesNothing) {
  const RunSummary with = run("never", scenario_with("stop_if:\n  - x.value > 2\n  - x.value < -1 || t > 5\n"));
  const RunSummary without = run("none", scenario_with(""));
  EXPECT_TRUE(with.ok) << with.error;
  EXPECT_FALSE(with.stopped_by.has_value());
  EXPECT_EQ(with.ticks, without.ticks);
  EXPECT_EQ(with.ticks, 1001);
  EXPECT_EQ(with.metrics[0].measured, without.metrics[0].measured);
}

TEST(StopIf, RefusalsNameTheFileAndTheEntry) {
  std::string e = load_error("bad_expr", scenario_with("stop_if:\n  - x.value > \n"));
  EXPECT_NE(e.find("bad_expr.yaml:16:5"), std::string::npos) << e;
  EXPECT_NE(e.find("at column"), std::string::npos) << e;
  e = load_error("unknown", scenario_with("stop_if:\n  - nosuch.value > 1\n"));
  EXPECT_NE(e.find("unknown name 'nosuch.value'"), std::string::npos) << e;
  e = load_error("vector", scenario_with("stop_if:\n  - {name: v, when: one}\n"));
  EXPECT_NE(e.find("stop_if[0].when"), std::string::npos) << e;
  e = load_error("nowhen", scenario_with("stop_if:\n  - {name: v}\n"));
  EXPECT_NE(e.find("missing 'when'"), std::string::npos) << e;
  e = load_error("twice", scenario_with("stop_if:\n  - {name: v, when: t > 1}\n  - {name: v, when: t > 2}\n"));
  EXPECT_NE(e.find("a second stop condition named 'v'"), std::string::npos) << e;
  e = load_error("after", scenario_with("stop_if:\n  - {when: t > 1, after: 2}\n"));
  EXPECT_NE(e.find("after = 2 s is outside the run [0, 1] s"), std::string::npos) << e;
  e = load_error("key", scenario_with("stop_if:\n  - {when: t > 1, above: 2}\n"));
  EXPECT_NE(e.find("above"), std::string::npos) << e;
  e = load_error("map", scenario_with("stop_if: {a: 1}\n"));
  EXPECT_NE(e.find("expected a list"), std::string::npos) << e;
}

// Through the CLI: exit 1, STOPPED on the console, the condition on stderr,
// stopped_by in summary.json, and the log holds every tick run.
TEST(StopIf, TheCliSaysStoppedAndSummaryJsonNamesTheCondition) {
  const auto dir = test::temp_dir("stop_cli");
  const std::string file =
      write("cli", scenario_with("record: {rate: 1000}\nstop_if:\n  - name: far\n    when: x.value > 0.0505\n"));
  const test::CliResult r = test::run_cli({"run", file, "--out", (dir / "out").string()});
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("stops: STOPPED"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("stop condition 'far' (x.value > 0.0505) held at t = 0.051 s"), std::string::npos) << r.err;
  const std::string summary = test::read_file(dir / "out" / "summary.json");
  EXPECT_NE(summary.find("\"ok\": false"), std::string::npos);
  EXPECT_NE(summary.find("\"stopped_by\": {"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"name\": \"far\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"tick\": 51"), std::string::npos) << summary;
  EXPECT_EQ(test::check_csv_complete(test::read_file(dir / "out" / "log.csv")), 52u);
}

}  // namespace
}  // namespace omniexec
