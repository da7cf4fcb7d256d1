// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// servo-id (tools/servo_id): fits on logs the cvode plant wrote with known
// servo parameters, refusals of malformed logs (the message is asserted),
// and `omniexec-omniquad servo-id` end to end (output block, exit codes).
//
// The logs come from tests/servo_id_steps.yaml: tilt-angle steps fed to the
// plant as scenario actuator commands, no controller, the body held still;
// the servo parameters are set with --set plant.params.servo_*.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "executive.hpp"
#include "servo_id.hpp"
#include "support.hpp"

namespace omniexec {
namespace {

namespace fs = std::filesystem;
namespace sid = servo_id;

// The brief's requirement: each parameter within 10 % of the truth.
constexpr double kRequired = 0.10;
// Noise-free plant logs and the plant's own model (omniquad::ServoModel):
// the fit is exact up to the optimiser's tolerance (measured: rms angle
// residual ~1e-11 rad, parameters to ~1e-7 relative), so a tight bound.
constexpr double kExact = 1e-4;

struct Truth {
  double dead_time;      // s
  double rate_limit;     // rad/s
  double time_constant;  // s
};

// Run tests/servo_id_steps.yaml on the cvode plant with `truth`; returns
// the log path. `extra` are more --set overrides.
std::string plant_log(const std::string& tag, const Truth& truth,
                      std::vector<std::string> extra = {}) {
  const fs::path dir = test::temp_dir("servo_id_" + tag);
  std::vector<std::string> sets{
      "plant.params.servo_dead_time=" + std::to_string(truth.dead_time),
      "plant.params.servo_rate_limit=" + std::to_string(truth.rate_limit),
      "plant.params.servo_time_constant=" + std::to_string(truth.time_constant)};
  for (auto& s : extra) sets.push_back(std::move(s));
  PluginLoader loader;
  Executive exec(load_scenario(test::source_path("tests/servo_id_steps.yaml"), sets), loader);
  const std::string log = (dir / "log.csv").string();
  exec.start(log);
  exec.run();
  const RunSummary r = exec.finish();
  EXPECT_TRUE(r.ok) << r.error;
  return log;
}

sid::ServoFit fit_one(const std::string& log_path, int servo) {
  const sid::ServoLog log = sid::read_log(log_path, {}, servo);
  EXPECT_EQ(log.servos.size(), 1u);
  return sid::fit_servo(log, log.servos.at(0), {});
}

double rel(double got, double want) { return std::abs(got - want) / want; }

void expect_recovered(const sid::ServoFit& f, const Truth& t, double tol) {
  EXPECT_LT(rel(f.dead_time, t.dead_time), tol) << "dead_time " << f.dead_time;
  EXPECT_LT(rel(f.time_constant, t.time_constant), tol) << "time_constant " << f.time_constant;
  EXPECT_TRUE(f.rate_limit_identified);
  EXPECT_LT(rel(f.rate_limit, t.rate_limit), tol) << "rate_limit " << f.rate_limit;
}

std::string refusal(const std::string& path, const sid::LogColumns& columns = {}, int servo = 0) {
  try {
    const sid::ServoLog log = sid::read_log(path, columns, servo);
    for (const auto& trace : log.servos) sid::fit_servo(log, trace, {});
  } catch (const sid::LogError& e) {
    return e.what();
  }
  return "(accepted)";
}

// A small well-formed log in the executive's columns, rows given as text.
std::string small_log(const std::string& name, const std::vector<std::string>& rows) {
  std::string text = "t [s],actuator_cmd.alpha.0 [rad],actuator_state.alpha.0 [rad],other [1]\n";
  for (const auto& r : rows) text += r + "\n";
  return test::write_file(test::temp_dir("servo_id_bad") / name, text);
}

// n rows at 1 kHz: a step of 0.1 rad at row 10, the angle a first-order
// response without delay (a valid log, to be broken line by line).
std::vector<std::string> good_rows(int n = 100) {
  std::vector<std::string> rows;
  double alpha = 0.0;
  for (int k = 0; k < n; ++k) {
    const double u = k >= 10 ? 0.1 : 0.0;
    std::ostringstream o;
    o.precision(17);
    o << k * 1e-3 << "," << u << "," << alpha << ",7";
    rows.push_back(o.str());
    alpha = u + (alpha - u) * std::exp(-1e-3 / 0.02);
  }
  return rows;
}

// ------------------------------------------------------------ recovery

TEST(ServoId, RecoversTheVehicleFileDefaults) {
  // The vehicle file's servo: 5 ms dead time, 6.5 rad/s, 30 ms.
  const Truth truth{0.005, 6.5, 0.03};
  const std::string log = plant_log("defaults", truth);
  for (int servo = 0; servo < 4; ++servo) {
    SCOPED_TRACE("servo " + std::to_string(servo));
    const sid::ServoFit f = fit_one(log, servo);
    expect_recovered(f, truth, kRequired);
    expect_recovered(f, truth, kExact);
    EXPECT_LT(f.rms_error, 1e-8);  // rad
    EXPECT_GT(f.rate_limited_samples, 100);  // the 0.35 and 0.7 rad steps ride the limit
  }
}

TEST(ServoId, RecoversOtherParameterSets) {
  // A slow servo (fractional dead time: 12.5 periods), a fast one, and one
  // with a dead time that is not a whole number of periods either.
  const std::vector<Truth> truths{{0.0125, 3.0, 0.06}, {0.002, 12.0, 0.015}, {0.0074, 4.0, 0.022}};
  int n = 0;
  for (const Truth& truth : truths) {
    SCOPED_TRACE("truth d = " + std::to_string(truth.dead_time) + " R = " +
                 std::to_string(truth.rate_limit) + " tau = " + std::to_string(truth.time_constant));
    const sid::ServoFit f = fit_one(plant_log("set" + std::to_string(n++), truth), 1);
    expect_recovered(f, truth, kRequired);
    expect_recovered(f, truth, kExact);
  }
}

TEST(ServoId, RecoversFromANoisyLogWithinTenPercent) {
  // A bench-like log: the plant's angles plus a deterministic
  // pseudo-random measurement noise, uniform in +-2 mrad (rms 1.15 mrad,
  // about one count of a 12-bit encoder over 2 pi). The noise raises the
  // residual to its own rms; the estimate stays within the required 10 %.
  const Truth truth{0.005, 6.5, 0.03};
  const std::string clean = plant_log("noisy_src", truth);
  const sid::ServoLog src = sid::read_log(clean, {}, 0);
  std::string text = "t [s],cmd.0 [rad],angle.0 [rad]\n";
  std::uint64_t state = 12345;  // 64-bit LCG (Knuth MMIX constants), seeded
  for (std::size_t k = 0; k < src.time.size(); ++k) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    const double unit = static_cast<double>(state >> 11) / 9007199254740992.0;  // [0, 1)
    std::ostringstream o;
    o.precision(17);
    o << src.time[k] << "," << src.servos[0].command[k] << ","
      << src.servos[0].angle[k] + 0.004 * (unit - 0.5) << "\n";
    text += o.str();
  }
  const std::string noisy = test::write_file(test::temp_dir("servo_id_noisy") / "bench.csv", text);
  const sid::ServoLog log = sid::read_log(noisy, {"t [s]", "cmd", "angle"}, 0);
  const sid::ServoFit f = sid::fit_servo(log, log.servos.at(0), {});
  expect_recovered(f, truth, kRequired);
  // The residual is the noise: rms 0.004 / sqrt(12) = 1.15e-3 rad.
  EXPECT_NEAR(f.rms_error, 0.004 / std::sqrt(12.0), 2e-4);
}

TEST(ServoId, SmallStepsOnlyGiveTheRateLimitAsALowerBound) {
  // Only steps of at most R T = 6.5 mrad: the rate-limited setpoint reaches
  // each within its period, never rides the limit for a whole one, so R is
  // not identified; dead time and time constant still are.
  const Truth truth{0.005, 6.5, 0.03};
  const std::string log = plant_log(
      "small", truth,
      {"timeline=[{at: 0.2, set: {actuator_cmd.alpha: [0.006, 0, 0, 0, 0, 0, 0, 0]}}, "
       "{at: 0.6, set: {actuator_cmd.alpha: [0.0, 0, 0, 0, 0, 0, 0, 0]}}, "
       "{at: 1.0, set: {actuator_cmd.alpha: [-0.005, 0, 0, 0, 0, 0, 0, 0]}}, "
       "{at: 1.4, set: {actuator_cmd.alpha: [0.001, 0, 0, 0, 0, 0, 0, 0]}}]"});
  const sid::ServoFit f = fit_one(log, 0);
  EXPECT_FALSE(f.rate_limit_identified);
  EXPECT_LT(rel(f.dead_time, truth.dead_time), kRequired) << f.dead_time;
  EXPECT_LT(rel(f.time_constant, truth.time_constant), kRequired) << f.time_constant;
  // The lower bound is the fastest angle rate seen, far below the true
  // limit: about the 6 mrad step's peak rate, 0.006 / 0.03 = 0.2 rad/s.
  EXPECT_LT(f.rate_limit, truth.rate_limit);
  EXPECT_NEAR(f.rate_limit, f.max_angle_rate, 1e-12);
  // The printed block leaves rate_limit commented out: pasting it keeps the
  // vehicle file's value rather than installing the lower bound.
  const std::string text = sid::format_fits(sid::read_log(log, {}, 0), {f}, {});
  EXPECT_NE(text.find("# rate_limit: not identified by this log, LOWER BOUND"), std::string::npos)
      << text;
  const YAML::Node y = YAML::Load(text);
  EXPECT_FALSE(y["servo"]["rate_limit"]) << text;
  EXPECT_NEAR(y["servo"]["dead_time"].as<double>(), truth.dead_time, kRequired * truth.dead_time);
}

TEST(ServoId, TheFitIsDeterministic) {
  const std::string log = plant_log("determinism", {0.0074, 4.0, 0.022});
  const sid::ServoFit a = fit_one(log, 2);
  const sid::ServoFit b = fit_one(log, 2);
  EXPECT_EQ(a.dead_time, b.dead_time);
  EXPECT_EQ(a.time_constant, b.time_constant);
  EXPECT_EQ(a.rate_limit, b.rate_limit);
  EXPECT_EQ(a.evaluations, b.evaluations);
}

TEST(ServoId, SimulateIsTheSharedServoModel) {
  // simulate() runs omniquad::ServoModel; without rate limit and dead time
  // a step of 0.1 rad held from k = 0 gives alpha_k = 0.1 (1 - exp(-k T / tau)).
  constexpr double kTol = 1e-12;
  const std::vector<double> u(20, 0.1);
  const std::vector<double> a = sid::simulate(0.0, 0.02, INFINITY, 1e-3, u, 0.0);
  for (int k = 0; k < 20; ++k) EXPECT_NEAR(a[k], 0.1 * (1.0 - std::exp(-k * 1e-3 / 0.02)), kTol);
  // With dead time 3 T: nothing moves before k = 4 (the command of tick 0
  // acts from t = 3 T, so alpha(4 T) is the first change).
  const std::vector<double> b = sid::simulate(0.003, 0.02, INFINITY, 1e-3, u, 0.0);
  for (int k = 0; k <= 3; ++k) EXPECT_EQ(b[k], 0.0) << k;
  EXPECT_NEAR(b[4], 0.1 * (1.0 - std::exp(-1e-3 / 0.02)), kTol);
}

// ------------------------------------------------------------ refusals

TEST(ServoIdRefuses, AMissingFile) {
  const std::string path = (test::temp_dir("servo_id_missing") / "nope.csv").string();
  EXPECT_EQ(refusal(path), path + ": cannot open the log (no such file, or not readable)");
}

TEST(ServoIdRefuses, MissingColumnsNamingWhatItLookedForAndWhatItFound) {
  const std::string path = small_log("columns.csv", good_rows());
  const std::string msg = refusal(path, {}, 3);
  EXPECT_EQ(msg, path + ":1: no column 'actuator_cmd.alpha.3' (looked for "
                        "'actuator_cmd.alpha.3' or 'actuator_cmd.alpha.3 [rad]'); columns "
                        "found: 't [s]', 'actuator_cmd.alpha.0 [rad]', "
                        "'actuator_state.alpha.0 [rad]', 'other [1]'");
  EXPECT_NE(refusal(path, {"time", "actuator_cmd.alpha", "actuator_state.alpha"})
                .find(path + ":1: no time column 'time'; columns found: 't [s]'"),
            std::string::npos);
  EXPECT_NE(refusal(path, {"t [s]", "cmd", "actuator_state.alpha"})
                .find(path + ":1: no column 'cmd.0'"),
            std::string::npos);
}

TEST(ServoIdRefuses, AnEmptyOrNonNumericOrNanValueNamingTheLine) {
  auto rows = good_rows();
  rows[40] = "0.040,0.1,,7";  // file line 42 (header is line 1, row k is line k + 2)
  std::string path = small_log("empty.csv", rows);
  EXPECT_EQ(refusal(path), path + ":42: column 'actuator_state.alpha.0 [rad]' (field 3) is "
                                  "empty: a missing value");
  rows = good_rows();
  rows[7] = "0.007,abc,0,7";
  path = small_log("text.csv", rows);
  EXPECT_EQ(refusal(path), path + ":9: column 'actuator_cmd.alpha.0 [rad]' (field 2): 'abc' is "
                                  "not a number");
  rows = good_rows();
  rows[60] = "0.060,nan,0.05,7";
  path = small_log("nan.csv", rows);
  EXPECT_EQ(refusal(path), path + ":62: column 'actuator_cmd.alpha.0 [rad]' (field 2) is nan: "
                                  "a missing or non-finite value");
  rows = good_rows();
  rows[30] = "0.030,0.1";
  path = small_log("short.csv", rows);
  EXPECT_EQ(refusal(path), path + ":32: 2 fields, but the header (line 1) has 4: a missing "
                                  "value or a broken row");
  // A nan in a column servo-id does not read is fine (the monitor's columns
  // are nan until it has identified anything).
  rows = good_rows();
  rows[30] = "0.030,0.1,0.02,nan";
  EXPECT_EQ(refusal(small_log("other_nan.csv", rows)), "(accepted)");
}

TEST(ServoIdRefuses, NonMonotonicOrNonUniformTimeNamingTheLine) {
  auto rows = good_rows();
  rows[50] = "0.048,0.1,0.05,7";  // after 0.049 on line 51
  std::string path = small_log("backwards.csv", rows);
  EXPECT_EQ(refusal(path), path + ":52: time 0.048 s is not after the previous row's 0.049 s "
                                  "(line 51): the time column 't [s]' must increase");
  rows = good_rows();
  rows[50] = "0.049,0.1,0.05,7";  // equal to the previous row's time
  path = small_log("repeated.csv", rows);
  EXPECT_NE(refusal(path).find(path + ":52: time 0.049 s is not after"),
            std::string::npos);
  rows = good_rows();
  rows[50] = "0.0505,0.1,0.05,7";  // a 1.5 ms step in a 1 ms log
  path = small_log("jitter.csv", rows);
  EXPECT_EQ(refusal(path), path + ":52: time step 0.0015 s (from 0.049 s on line 51) differs "
                                  "from the log's median step 0.001 s by more than 10 %: servo-id "
                                  "needs a uniformly sampled log (resample it)");
}

TEST(ServoIdRefuses, TooFewSamplesOrNoMotionOrWrongUnits) {
  std::string path = small_log("few.csv", good_rows(49));
  EXPECT_EQ(refusal(path), path + ": 49 data rows; servo-id needs at least 50");
  std::vector<std::string> still;
  for (int k = 0; k < 100; ++k) still.push_back(std::to_string(k * 1e-3) + ",0.2,0.2,7");
  path = small_log("still.csv", still);
  EXPECT_EQ(refusal(path), path + ": column 'actuator_cmd.alpha.0 [rad]' never changes (0.2 rad "
                                  "on all 100 rows from line 2): no command motion, nothing to "
                                  "identify");
  auto rows = good_rows();
  std::string text = "t [ms],actuator_cmd.alpha.0 [deg],actuator_state.alpha.0 [rad],x\n";
  for (const auto& r : rows) text += r + "\n";
  path = test::write_file(test::temp_dir("servo_id_units") / "units.csv", text);
  EXPECT_EQ(refusal(path), path + ":1: column 't [ms]' is in ms; servo-id reads s (convert the log)");
}

// ------------------------------------------------------------ the CLI

TEST(ServoIdCli, PrintsAServoBlockReadyForTheVehicleFile) {
  const Truth truth{0.0125, 3.0, 0.06};
  const std::string log = plant_log("cli", truth);
  const test::CliResult r = test::run_omniquad({"servo-id", log, "--servo", "1"}, "servo_id");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  // The output is YAML (comments and the block): paste it as is.
  const YAML::Node y = YAML::Load(r.out);
  ASSERT_TRUE(y["servo"]) << r.out;
  EXPECT_LT(rel(y["servo"]["dead_time"].as<double>(), truth.dead_time), kRequired);
  EXPECT_LT(rel(y["servo"]["rate_limit"].as<double>(), truth.rate_limit), kRequired);
  EXPECT_LT(rel(y["servo"]["time_constant"].as<double>(), truth.time_constant), kRequired);
  EXPECT_NE(r.out.find("# servo 1: dead_time"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fit residual: rms"), std::string::npos) << r.out;

  // --servo all: servos 0..3 fitted, the unused slots 4..7 skipped, the
  // block is the median (all four servos are the same here).
  const test::CliResult all = test::run_omniquad({"servo-id", log, "--servo", "all"}, "servo_id");
  ASSERT_EQ(all.code, 0) << all.err;
  EXPECT_NE(all.out.find("# note: servo 7 skipped"), std::string::npos) << all.out;
  EXPECT_NE(all.out.find("# servo 3: dead_time"), std::string::npos) << all.out;
  EXPECT_NE(all.out.find("median over the 4 servos"), std::string::npos) << all.out;
  const YAML::Node ya = YAML::Load(all.out);
  EXPECT_LT(rel(ya["servo"]["dead_time"].as<double>(), truth.dead_time), kRequired);
}

TEST(ServoIdCli, BenchColumnsThroughTheOptions) {
  // A bench log's own column names, without units.
  auto rows = good_rows(400);
  std::string text = "time,cmd.0,pos.0\n";
  for (auto& r : rows) text += r.substr(0, r.rfind(',')) + "\n";
  const std::string path = test::write_file(test::temp_dir("servo_id_bench") / "b.csv", text);
  const test::CliResult r =
      test::run_omniquad({"servo-id", path, "--time-column", "time", "--command-prefix", "cmd",
                     "--angle-prefix", "pos", "--max-dead-time", "0.02"},
                    "servo_id");
  ASSERT_EQ(r.code, 0) << r.err;
  // good_rows(): no dead time, tau 20 ms, no rate limit in the data.
  const YAML::Node y = YAML::Load(r.out);
  EXPECT_NEAR(y["servo"]["dead_time"].as<double>(), 0.0, 1e-4);
  EXPECT_LT(rel(y["servo"]["time_constant"].as<double>(), 0.02), kRequired);
  EXPECT_NE(r.out.find("rate limit NOT identified"), std::string::npos) << r.out;
}

TEST(ServoIdCli, ExitCodeTwoWithTheReasonOnStderr) {
  const std::string missing = (test::temp_dir("servo_id_cli_bad") / "none.csv").string();
  test::CliResult r = test::run_omniquad({"servo-id", missing}, "servo_id");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(r.err, "omniexec-omniquad: servo-id: " + missing +
                       ": cannot open the log (no such file, or not readable)\n");

  auto rows = good_rows();
  rows[50] = "0.048,0.1,0.05,7";
  const std::string backwards = small_log("cli_backwards.csv", rows);
  r = test::run_omniquad({"servo-id", backwards}, "servo_id");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(backwards + ":52: time 0.048"), std::string::npos) << r.err;

  r = test::run_omniquad({"servo-id", backwards, "--servo", "first"}, "servo_id");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--servo 'first' is not a servo index"), std::string::npos) << r.err;

  r = test::run_omniquad({"servo-id"}, "servo_id");  // no log: CLI11 refuses
  EXPECT_EQ(r.code, 2);

  // --servo all on a log where nothing moves.
  std::vector<std::string> still;
  for (int k = 0; k < 100; ++k) still.push_back(std::to_string(k * 1e-3) + ",0,0,7");
  const std::string path = small_log("cli_still.csv", still);
  r = test::run_omniquad({"servo-id", path, "--servo", "all"}, "servo_id");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("never changes"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace omniexec
