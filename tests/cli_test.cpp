// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The omniexec command line, end to end through the real binary: help, exit
// codes, outputs, plugin listing, failures, signals and determinism.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <fcntl.h>

#include <chrono>
#include <thread>

#include "support.hpp"

namespace omniexec {
namespace {

namespace fs = std::filesystem;

std::string relay_scenario(const std::string& duration = "0.5", const std::string& extra = "") {
  return "name: cli\nduration: " + duration + "\nrate: 1000\nseed: 7\n"
         "plant: {plugin: integrator, remap: {u: rate_cmd}}\n"
         "signals:\n  v: {type: scalar, init: {value: 1}}\n"
         "tasks:\n"
         "  a: {plugin: relay, params: {mass: 1}, remap: {in: v, out: rate_cmd, steps: sa}}\n"
         "record: {rate: 100}\n"
         "timeline:\n  - {at: 0.2, set: {v.value: 3}}\n" + extra;
}

TEST(Cli, HelpOnEverything) {
  auto r = test::run_cli({"--help"});
  EXPECT_EQ(r.code, 0);
  for (const char* word : {"run", "check", "plugins"}) EXPECT_NE(r.out.find(word), std::string::npos);
  for (const char* cmd : {"run", "check", "plugins"}) {
    r = test::run_cli({cmd, "--help"});
    EXPECT_EQ(r.code, 0) << cmd;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << r.out;
  }
  r = test::run_cli({"run", "--help"});
  EXPECT_NE(r.out.find("--set"), std::string::npos);
  EXPECT_NE(r.out.find("--out"), std::string::npos);
}

// The generic command knows no vehicle: no OmniQuad symbol is linked into it
// (the vehicle's commands are in omniexec-omniquad), and it offers none.
TEST(Cli, LinksNoVehicleCode) {
  FILE* p = ::popen(("nm -C --defined-only " + test::shell_quote(test::omniexec_binary()) + " 2>/dev/null").c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string symbols;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p) != nullptr) symbols += buf;
  ::pclose(p);
  ASSERT_NE(symbols.find("omniexec::cli::run"), std::string::npos) << "nm read no symbols";
  EXPECT_EQ(symbols.find("omniquad::"), std::string::npos) << "omniexec links OmniQuad code";
  EXPECT_EQ(symbols.find("servo_id::"), std::string::npos);
  const auto r = test::run_cli({"--help"});
  EXPECT_EQ(r.out.find("envelope"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("servo-id"), std::string::npos) << r.out;
  const auto q = test::run_omniquad({"--help"});
  EXPECT_EQ(q.code, 0);
  EXPECT_NE(q.out.find("envelope"), std::string::npos) << q.out;
  EXPECT_NE(q.out.find("servo-id"), std::string::npos) << q.out;
}

TEST(Cli, BadCommandLineExitsTwo) {
  EXPECT_EQ(test::run_cli({}).code, 2);
  EXPECT_EQ(test::run_cli({"fly"}).code, 2);
  EXPECT_EQ(test::run_cli({"run"}).code, 2);
  EXPECT_EQ(test::run_cli({"run", "x.yaml", "--bogus"}).code, 2);
  auto r = test::run_cli({"run", "/nonexistent/s.yaml"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("cannot open scenario '/nonexistent/s.yaml'"), std::string::npos) << r.err;
}

TEST(Cli, RunWritesLogAndSummary) {
  const auto dir = test::temp_dir("cli_run");
  const std::string s = test::write_file(dir / "s.yaml", relay_scenario("0.5",
      "expect:\n  - {name: final_x, metric: x.value, stat: final, below: 10}\n"
      "metrics:\n  - {name: peak, metric: rate_cmd.value, stat: max}\n"));
  auto r = test::run_cli({"run", s, "--out", (dir / "out").string()});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("cli: OK"), std::string::npos) << r.out;
  const std::string log = test::read_file(dir / "out" / "log.csv");
  EXPECT_EQ(test::lines(log)[0],
            "t [s],rate_cmd.value [1],sa.value [1],v.value [1],x.value [1]");
  EXPECT_EQ(test::check_csv_complete(log), 51u);  // 0.5 s at 100 Hz, both ends
  EXPECT_EQ(test::lines(log)[1], "0,2,1,1,0");
  // x' = u with u the relay's command held over each tick: 2 for ticks
  // 0..199 and 4 from tick 200 (the event at 0.2 s), so x(0.5) = 0.2 * 2 +
  // 0.3 * 4 = 1.6, up to the rounding of 500 additions.
  const std::string last = test::lines(log).back();
  EXPECT_EQ(last.substr(0, last.rfind(',') + 1), "0.5,4,501,3,");
  EXPECT_NEAR(std::stod(last.substr(last.rfind(',') + 1)), 1.6, 1e-12);
  const YAML::Node j = YAML::LoadFile((dir / "out" / "summary.json").string());
  EXPECT_TRUE(j["ok"].as<bool>());
  EXPECT_EQ(j["scenario"].as<std::string>(), "cli");
  EXPECT_EQ(j["seed"].as<int>(), 7);
  EXPECT_DOUBLE_EQ(j["sim_time_s"].as<double>(), 0.5);
  EXPECT_GT(j["wall_time_s"].as<double>(), 0);
  EXPECT_GT(j["realtime_factor"].as<double>(), 0);
  EXPECT_EQ(j["ticks"].as<int>(), 501);
  EXPECT_EQ(j["deadline_misses"].as<int>(), 0);
  EXPECT_EQ(j["log"]["rows"].as<int>(), 51);
  EXPECT_EQ(j["timing"]["a"]["count"].as<int>(), 501);
  EXPECT_EQ(j["timing"]["plant"]["count"].as<int>(), 500);
  for (const char* k : {"mean_ns", "p50_ns", "p99_ns", "max_ns"}) {
    EXPECT_TRUE(j["timing"]["a"][k].IsDefined()) << k;
  }
  ASSERT_EQ(j["expectations"].size(), 1u);
  EXPECT_EQ(j["expectations"][0]["metric"].as<std::string>(), "x.value");
  EXPECT_EQ(j["expectations"][0]["bound"].as<std::string>(), "below");
  EXPECT_DOUBLE_EQ(j["expectations"][0]["limit"].as<double>(), 10);
  EXPECT_TRUE(j["expectations"][0]["pass"].as<bool>());
  EXPECT_EQ(j["metrics"][0]["name"].as<std::string>(), "peak");
  EXPECT_DOUBLE_EQ(j["metrics"][0]["measured"].as<double>(), 4);
}

TEST(Cli, RefusedParamEventsAreCountedAndReported) {
  const auto dir = test::temp_dir("cli_param_refused");
  const std::string s = test::write_file(dir / "s.yaml", relay_scenario("0.5",
      "  - {at: 0.3, param: {task: a, name: count, value: 4}}\n"));
  auto r = test::run_cli({"run", s, "--out", (dir / "out").string()});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: 1 timeline param events were refused by their plugin"), std::string::npos) << r.err;
  const YAML::Node j = YAML::LoadFile((dir / "out" / "summary.json").string());
  EXPECT_EQ(j["param_events_refused"].as<int>(), 1);
}

TEST(Cli, SetMayComeBeforeTheScenario) {
  const auto dir = test::temp_dir("cli_set_order");
  const std::string s = test::write_file(dir / "s.yaml", relay_scenario());
  auto r = test::run_cli({"run", "--set", "duration=0.2", s, "--out", (dir / "out").string(), "--quiet"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_DOUBLE_EQ(YAML::LoadFile((dir / "out" / "summary.json").string())["sim_time_s"].as<double>(), 0.2);
}

TEST(Cli, DerivedColumnsTablesAndPlots) {
  const auto dir = test::temp_dir("cli_report");
  const std::string s = test::write_file(dir / "s.yaml", relay_scenario("0.5",
      "derived:\n  twice_x: {expr: '2 * x.value', unit: m}\n  neg: '-rate_cmd.value'\n"
      "metrics:\n"
      "  - {name: m_a_p, metric: derived.twice_x, stat: final}\n"
      "  - {name: m_a_q, metric: x.value, stat: final}\n"
      "  - {name: m_b_p, metric: derived.neg, stat: min}\n"
      "  - {name: m_b_q, metric: rate_cmd.value, stat: max}\n"
      "tables:\n  - {name: grid, title: a grid, rows: [a, b], columns: [p, q], cell: 'm_{row}_{column}', format: '%.2f'}\n"
      "plots:\n  - {name: xplot, title: x, ylabel: m, series: [{column: x.value}, {column: derived.twice_x, style: dotted}]}\n"));
  auto r = test::run_cli({"run", s, "--out", (dir / "out").string()});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto rows = test::lines(test::read_file(dir / "out" / "log.csv"));
  EXPECT_EQ(rows[0], "t [s],rate_cmd.value [1],sa.value [1],v.value [1],x.value [1],derived.twice_x [m],derived.neg [-]");
  EXPECT_EQ(rows[1], "0,2,1,1,0,0,-2");
  // grid.csv: exact values; grid.md: the format.
  const auto csv = test::lines(test::read_file(dir / "out" / "grid.csv"));
  ASSERT_EQ(csv.size(), 3u);
  EXPECT_EQ(csv[0], "grid,p,q");
  EXPECT_EQ(csv[1].substr(0, 4), "a,3.");  // 2 * 1.6
  EXPECT_EQ(csv[2], "b,-4,4");
  const std::string md = test::read_file(dir / "out" / "grid.md");
  EXPECT_NE(md.find("| **a** | 3.20 | 1.60 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| **b** | -4.00 | 4.00 |"), std::string::npos) << md;
  // A real PNG file.
  const std::string png = test::read_file(dir / "out" / "plots" / "xplot.png");
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

TEST(Cli, ReportSectionsAreChecked) {
  const auto dir = test::temp_dir("cli_report_bad");
  std::string s = test::write_file(dir / "a.yaml", relay_scenario("0.5",
      "metrics:\n  - {name: m1, metric: x.value}\n"
      "tables:\n  - {name: t, rows: [a], columns: [b], cell: 'zz_{row}_{column}'}\n"));
  auto r = test::run_cli({"check", s});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("tables[0].cell: cell (a, b) names 'zz_a_b', which is no metric or expectation"), std::string::npos) << r.err;
  s = test::write_file(dir / "b.yaml", relay_scenario("0.5",
      "plots:\n  - {name: p, series: [{column: x.valu}]}\n"));
  r = test::run_cli({"check", s});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("plots[0].series[0].column: no log column 'x.valu'"), std::string::npos) << r.err;
  s = test::write_file(dir / "c.yaml", relay_scenario("0.5", "derived:\n  d: 'x.value +'\n"));
  r = test::run_cli({"check", s});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("derived.d: in 'x.value +' at column"), std::string::npos) << r.err;
}

TEST(Cli, FailedExpectationExitsOne) {
  const auto dir = test::temp_dir("cli_fail");
  const std::string s = test::write_file(dir / "s.yaml", relay_scenario("0.5",
      "expect:\n  - {name: too_strict, metric: x.value, stat: final, below: 1}\n"));
  auto r = test::run_cli({"run", s, "--out", (dir / "out").string()});
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("[FAIL] too_strict"), std::string::npos) << r.out;
  const YAML::Node j = YAML::LoadFile((dir / "out" / "summary.json").string());
  EXPECT_FALSE(j["ok"].as<bool>());
  EXPECT_FALSE(j["expectations"][0]["pass"].as<bool>());
  EXPECT_NEAR(j["expectations"][0]["measured"].as<double>(), 1.6, 1e-12);
}

TEST(Cli, BadScenarioExitsTwoNamingFileAndLine) {
  const auto dir = test::temp_dir("cli_bad");
  std::string text = relay_scenario();
  text.replace(text.find("params: {mass: 1}"), 17, "params: {mass: -1}");
  const std::string s = test::write_file(dir / "s.yaml", text);
  for (const char* cmd : {"run", "check"}) {
    auto r = test::run_cli({cmd, s, "--out", (dir / "out").string()});
    if (std::string(cmd) == "check") r = test::run_cli({cmd, s});
    EXPECT_EQ(r.code, 2) << cmd;
    EXPECT_NE(r.err.find(s + ":9:37: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("tasks.a.params.mass: -1 is outside [0, 100]"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "out" / "summary.json"));
}

TEST(Cli, CheckPrintsTheExecutionOrder) {
  const auto dir = test::temp_dir("cli_check");
  const std::string s = test::write_file(dir / "s.yaml", relay_scenario());
  auto r = test::run_cli({"check", s});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("tasks in execution order:\n  a: relay 0.1.0 at 1000 Hz"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("rate_cmd (scalar) from task a -> plant.u"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("valid"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "out"));
  // --set applies to check too.
  r = test::run_cli({"check", s, "--set", "tasks.a.rate=300"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--set tasks.a.rate=300: tasks.a.rate: task 'a' rate 300 Hz does not divide"),
            std::string::npos) << r.err;
}

TEST(Cli, PluginsListsDeclarationsAndFlagsBrokenLibraries) {
  auto r = test::run_cli({"plugins"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("relay  (test, task plugin, version 0.1.0)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("    offset : double [1] default 1 range [-100, 100] (vehicle: body.offset) (tunable)\n        added"),
            std::string::npos) << r.out;
  EXPECT_NE(r.out.find("    weights : double[3] [1] default [1, 2, 3] range [0, 5]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("    mass : double [kg] required range [0, 100] (vehicle: body.mass)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("    aux : scalar (optional) - added to the output"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("integrator  (plant, plant plugin, version 0.1.0)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("omniexec_plugin_bad_abi.so: plugin library"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("omniexec_plugin_no_entry.so: library"), std::string::npos) << r.out;
  r = test::run_cli({"plugins", "relay"});
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out.find("integrator"), std::string::npos);
  r = test::run_cli({"plugins", "nope"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no plugin named 'nope'"), std::string::npos);
}

TEST(Cli, PlantFailureKeepsTheLogAndExitsOne) {
  const auto dir = test::temp_dir("cli_plantfail");
  const std::string s = test::write_file(dir / "s.yaml", relay_scenario());
  auto r = test::run_cli({"run", s, "--out", (dir / "out").string(), "--set", "plant.params.fail_at=0.3"});
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("plant failed at t = 0.3 s: integrator told to fail"), std::string::npos) << r.err;
  // Rows at 0, 0.01, ..., 0.3: 31 complete rows.
  EXPECT_EQ(test::check_csv_complete(test::read_file(dir / "out" / "log.csv")), 31u);
  const YAML::Node j = YAML::LoadFile((dir / "out" / "summary.json").string());
  EXPECT_FALSE(j["ok"].as<bool>());
  EXPECT_EQ(j["error"].as<std::string>(), "plant failed at t = 0.3 s: integrator told to fail");
}

TEST(Cli, SigintMidRunLeavesCompleteLogAndSummary) {
  test::interrupt_run(SIGINT, relay_scenario("100000"), {});
}
TEST(Cli, SigtermMidRunLeavesCompleteLogAndSummary) {
  test::interrupt_run(SIGTERM, relay_scenario("100000"), {});
}

// Determinism: test::expect_deterministic (support.hpp) runs a scenario twice.
TEST(Determinism, SameScenarioAndSeedGiveByteIdenticalLogs) {
  const auto dir = test::temp_dir("determinism_relay");
  test::expect_deterministic(test::write_file(dir / "s.yaml", relay_scenario("2")));
}

TEST(Determinism, ExamplePidIsByteIdentical) {
  test::expect_deterministic(test::source_path("scenarios/example_pid.yaml"));
}

}  // namespace
}  // namespace omniexec
