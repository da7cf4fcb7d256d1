// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The shipped OmniQuad scenarios, end to end through the real omniexec
// binary with the real plugins: each must complete with exit code 0 and
// every expectation passing (the scenario files hold the physics criteria;
// this test holds them to it), wall_push also on the Simbody plant where it
// is built, and wall_push must be deterministic.
#include <gtest/gtest.h>

#include <cstdint>

#include <cmath>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "support.hpp"

namespace omniexec {
namespace {

struct ScenarioRun {
  YAML::Node summary;
  std::filesystem::path dir;  // log.csv, summary.json
};

// Run scenarios/<name>.yaml (plus `extra` arguments); expect exit 0, a
// summary with ok = true and every expectation passing.
ScenarioRun run_and_expect_pass(const std::string& name, const std::vector<std::string>& extra = {}) {
  const auto dir = test::temp_dir("scenario_runs_" + name + (extra.empty() ? "" : "_variant"));
  std::vector<std::string> args{"run", test::source_path("scenarios/" + name + ".yaml"), "--quiet",
                                "--out", dir.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  const test::CliResult r = test::run_cli(args, "scenario_runs");
  EXPECT_EQ(r.code, 0) << name << ":\n" << r.out << r.err;
  const YAML::Node summary = YAML::LoadFile((dir / "summary.json").string());
  EXPECT_TRUE(summary["ok"].as<bool>()) << name << ": " << r.out << r.err;
  const YAML::Node expectations = summary["expectations"];
  EXPECT_TRUE(expectations.IsSequence() && expectations.size() > 0u)
      << name << " has no expectations";
  for (const auto& e : expectations) {
    EXPECT_TRUE(e["pass"].as<bool>())
        << name << ": expectation " << e["name"].as<std::string>() << " failed, measured "
        << YAML::Dump(e["measured"]) << ", " << e["bound"].as<std::string>() << " "
        << e["limit"].as<double>();
  }
  // The real binary counted every operator new inside tick(): none may come
  // from the heap (libomniexec's operator new, omniexec/scratch.hpp).
  EXPECT_EQ(summary["tick_allocations"]["heap"].as<std::uint64_t>(), 0u) << name;
  return {summary, dir};
}

// The run report's plots: each named PNG (and the timing histograms) is a
// complete PNG of gnuplot's 1000 x 520 pixels, shown in report.html.
void expect_plots(const ScenarioRun& run, const std::vector<std::string>& names) {
  const std::string page = test::read_file(run.dir / "report.html");
  std::vector<std::string> all = names;
  all.push_back("timing");
  for (const auto& n : all) {
    const auto png = run.dir / "plots" / (n + ".png");
    ASSERT_TRUE(std::filesystem::exists(png)) << png;
    EXPECT_EQ(test::png_problem(test::read_file(png), 1000, 520), "") << png;
    EXPECT_NE(page.find("<img src=\"plots/" + n + ".png\""), std::string::npos) << n;
  }
}

// Position and attitude with references, rotor speeds and tilt angles, the
// estimated vs true external force, the timing histograms.
TEST(ScenarioRuns, HoverStepPasses) {
  expect_plots(run_and_expect_pass("hover_step"),
               {"position", "attitude", "rotor_speeds", "tilt_angles", "external_force"});
}

TEST(ScenarioRuns, HoverTiltedPasses) { run_and_expect_pass("hover_tilted"); }

// Standing on the ground, take-off, landing: on both plants (the ground of
// omniquad/contact.hpp), with the same numbers to a millimetre.
TEST(ScenarioRuns, TakeoffAndLandingOnBothPlants) {
  const ScenarioRun cvode = run_and_expect_pass("takeoff_land");
  expect_plots(cvode, {"height", "ground_force"});
  if (test::run_cli({"plugins", "simbody"}, "scenario_runs").code != 0) {
    GTEST_SKIP() << "the simbody plant is not built";
  }
  const ScenarioRun simbody = run_and_expect_pass("takeoff_land", {"--set", "plant.plugin=simbody"});
  for (std::size_t i = 0; i < cvode.summary["expectations"].size(); ++i) {
    EXPECT_NEAR(cvode.summary["expectations"][i]["measured"].as<double>(),
                simbody.summary["expectations"][i]["measured"].as<double>(), 1e-3)
        << cvode.summary["expectations"][i]["name"].as<std::string>();
  }
}

// The ground and a stop condition that can fail: without any task (the rotors
// at rest), dropped from 0.4 m the vehicle lands and stands (the ground
// carries its 20.6 N); dropped from 2 m it hits the ground at 6 m/s and the
// scenario's hard_landing condition ends the run there (exit 1).
TEST(ScenarioRuns, ADropFromTwoMetresIsAHardLandingStop) {
  const std::vector<std::string> no_tasks{"--set", "tasks={}", "--set", "signals.actuator_cmd={type: actuator_command}",
                                          "--set", "expect=[]", "--quiet"};
  auto drop = [&](const std::string& height, const std::string& tag) {
    const auto dir = test::temp_dir("scenario_runs_drop_" + tag);
    std::vector<std::string> args{"run", test::source_path("scenarios/takeoff_land.yaml"), "--out", dir.string(),
                                  "--set", "initial_state.p_WB=[0, 0, " + height + "]"};
    args.insert(args.end(), no_tasks.begin(), no_tasks.end());
    const test::CliResult r = test::run_cli(args, "scenario_runs");
    return std::make_pair(r, YAML::LoadFile((dir / "summary.json").string()));
  };
  const auto [low, low_summary] = drop("0.4", "low");
  EXPECT_EQ(low.code, 0) << low.out << low.err;
  EXPECT_NEAR(low_summary["metrics"][2]["measured"].as<double>(), 2.1 * 9.81, 1e-6);  // final_ground_force
  const auto [high, high_summary] = drop("2", "high");
  EXPECT_EQ(high.code, 1) << high.out << high.err;
  EXPECT_NE(high.err.find("stop condition 'hard_landing'"), std::string::npos) << high.err;
  EXPECT_EQ(high_summary["stopped_by"]["name"].as<std::string>(), "hard_landing");
  EXPECT_FALSE(high_summary["ok"].as<bool>());
  // Free fall from 2 m to the feet at 0.12 m: t = sqrt(2 * 1.88 / 9.81) = 0.619 s.
  EXPECT_NEAR(high_summary["stopped_by"]["t"].as<double>(), std::sqrt(2 * (2 - 0.12 - 0.01) / 9.81), 0.002);
}

TEST(ScenarioRuns, WallPushPasses) {
  const ScenarioRun run = run_and_expect_pass("wall_push");
  const YAML::Node& summary = run.summary;
  // The expectations the issue asks for are there (a scenario edit that
  // drops one must fail here, not pass silently).
  std::vector<std::string> names;
  for (const auto& e : summary["expectations"]) names.push_back(e["name"].as<std::string>());
  for (const char* want : {"contact_held", "force_estimated", "backed_off"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), want), names.end()) << want;
  }
  bool has_alpha_metric = false;
  for (const auto& m : summary["metrics"]) {
    has_alpha_metric = has_alpha_metric || m["name"].as<std::string>() == "mean_alpha_1";
  }
  EXPECT_TRUE(has_alpha_metric);
  // The log shows the tilt angles and the contact.
  const std::string log = test::read_file(run.dir / "log.csv");
  const std::string header = test::lines(log).at(0);
  for (const char* column :
       {"actuator_state.alpha.0 [rad]", "actuator_state.alpha.1 [rad]",
        "actuator_state.alpha.2 [rad]", "actuator_state.alpha.3 [rad]",
        "contact_normal_force.value", "contact_penetration.value", "contact.f.x [N]",
        "truth_wrench.f.x [N]", "wrench_est.f.x [N]"}) {
    EXPECT_NE(header.find(column), std::string::npos) << column << " missing from " << header;
  }
  expect_plots(run, {"position", "attitude", "rotor_speeds", "tilt_angles", "contact_force", "approach",
                     "penetration"});
}

// The same scenario on the Simbody plant, one line swapped (the contact law
// and its parameter names are shared). Skipped where that plant is not
// built (Simbody not installed).
TEST(ScenarioRuns, WallPushPassesOnSimbody) {
  if (test::run_cli({"plugins", "simbody"}, "scenario_runs").code != 0) {
    GTEST_SKIP() << "plugin simbody not built";
  }
  const ScenarioRun run = run_and_expect_pass("wall_push", {"--set", "plant.plugin=simbody"});
  // Simbody's temporaries (2 per realisation, one realisation per tick)
  // came from the plant's scratch arena instead of the heap.
  const auto ticks = run.summary["ticks"].as<std::uint64_t>();
#if !defined(__SANITIZE_ADDRESS__)  // ASan's operator new replaces libomniexec's counting one
  EXPECT_EQ(run.summary["tick_allocations"]["scratch"].as<std::uint64_t>(), 2 * (ticks - 1));
#else
  (void)ticks;
#endif
}

TEST(ScenarioRuns, WallPushIsDeterministic) {
  test::expect_deterministic(test::source_path("scenarios/wall_push.yaml"), {},
                             "scenario_runs_determinism");
}

TEST(ScenarioRuns, HoverStepIsDeterministicAlsoWithSensorNoise) {
  test::expect_deterministic(test::source_path("scenarios/hover_step.yaml"), {},
                             "scenario_runs_determinism_hover");
  // Seeded noise: the same seed gives the same bytes.
  test::expect_deterministic(test::source_path("scenarios/hover_step.yaml"),
                             {"--set", "plant.params.noise_position=0.001", "--set",
                              "plant.params.noise_angular_rate=0.01"},
                             "scenario_runs_determinism_noise");
}

TEST(ScenarioRuns, HoverStepOnSimbodyIsDeterministic) {
  test::expect_deterministic(test::source_path("scenarios/hover_step.yaml"),
                             {"--set", "plant.plugin=simbody"}, "scenario_runs_determinism_simbody");
}

TEST(ScenarioRuns, ControllerSwapMidStepDoesNotJumpTheCommand) {
  // impedance -> pd_geometric at t = 3.5 s, during the position/yaw step
  // transient, logged at 1 kHz. Bound (stated): the commanded wrench's change
  // over the swap tick stays below 0.1 N and 0.01 N m, and below 1.5 times
  // the largest per-tick change of the 20 ticks before it (+1e-3): the
  // swap adds no step of its own. (At default gains the two laws agree.)
  const auto dir = test::temp_dir("scenario_runs_swap");
  auto r = test::run_cli({"run", test::source_path("scenarios/hover_step.yaml"), "--out", dir.string(),
                          "--quiet", "--set", "record.rate=1000", "--set",
                          "timeline=[{at: 3.0, set: {reference.p_WB: [1.0, 0.5, 1.5], reference.q_WB: {rpy: [0, 0, 0.5]}}},"
                          " {at: 3.5, swap: {task: controller, plugin: pd_geometric}}]"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto rows = test::lines(test::read_file(dir / "log.csv"));
  auto split = [](const std::string& line) {
    std::vector<std::string> f;
    std::size_t a = 0;
    for (std::size_t b; (b = line.find(',', a)) != std::string::npos; a = b + 1) f.push_back(line.substr(a, b - a));
    f.push_back(line.substr(a));
    return f;
  };
  const auto header = split(rows[0]);
  std::vector<std::size_t> cols;
  for (std::size_t c = 0; c < header.size(); ++c) {
    if (header[c].rfind("wrench_cmd.f.", 0) == 0 || header[c].rfind("wrench_cmd.tau.", 0) == 0) cols.push_back(c);
  }
  ASSERT_EQ(cols.size(), 6u);
  std::size_t swap_row = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (std::abs(std::stod(split(rows[i])[0]) - 3.5) < 1e-9) swap_row = i;
  }
  ASSERT_GT(swap_row, 25u);
  auto jump = [&](std::size_t i, std::size_t c) {
    return std::abs(std::stod(split(rows[i])[c]) - std::stod(split(rows[i - 1])[c]));
  };
  for (std::size_t k = 0; k < 6; ++k) {
    double before = 0;
    for (std::size_t i = swap_row - 20; i < swap_row; ++i) before = std::max(before, jump(i, cols[k]));
    const double at = jump(swap_row, cols[k]);
    EXPECT_LT(at, k < 3 ? 0.1 : 0.01) << header[cols[k]];
    EXPECT_LT(at, 1.5 * before + 1e-3) << header[cols[k]];
  }
  const YAML::Node j = YAML::LoadFile((dir / "summary.json").string());
  EXPECT_TRUE(j["swaps"][0]["done"].as<bool>());
  EXPECT_EQ(j["timing"]["controller"]["plugin"].as<std::string>(), "impedance>pd_geometric");
}

}  // namespace
}  // namespace omniexec
