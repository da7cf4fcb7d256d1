// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// scenarios/sweeps/plugin_swap.yaml through `omniexec sweep`: 16 runs (the
// Simbody ones about 1 s each). What docs/sweeps.md states of its table: the
// per-task compute times are columns of every row; impedance with M_v = M and
// pd_geometric give the same numbers; a virtual mass of 2 m slows the
// settling and, without the estimate, halves the static stiffness (twice the
// push deflection, half the wall force, so wall_push fails `pushing`: a row
// with its error); the CVODE and Simbody plants agree.
#include <gtest/gtest.h>

#include <map>

#include "support.hpp"

namespace omniexec {
namespace {

std::vector<std::string> split(const std::string& row) {
  std::vector<std::string> out(1);
  for (char c : row) {
    if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

TEST(SweepPluginSwap, TableSeparatesTheControllersAndHasTheTimings) {
  if (test::run_cli({"plugins", "simbody"}, "sweep_plugin_swap").code != 0) {
    GTEST_SKIP() << "plugin simbody not built";
  }
  const auto dir = test::temp_dir("sweep_plugin_swap");
  auto r = test::run_cli({"sweep", test::source_path("scenarios/sweeps/plugin_swap.yaml"), "--out", dir.string()},
                         "sweep_plugin_swap");
  ASSERT_EQ(r.code, 1) << r.out << r.err;  // the two wall_push runs without the estimate fail `pushing`
  const auto rows = test::lines(test::read_file(dir / "results.csv"));
  ASSERT_EQ(rows.size(), 17u);
  const auto header = split(rows[0]);
  std::map<std::string, std::map<std::string, std::string>> table;  // "scenario controller plant" -> column -> cell
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto cells = split(rows[i]);
    ASSERT_EQ(cells.size(), header.size()) << rows[i];
    std::map<std::string, std::string> row;
    for (std::size_t c = 0; c < header.size(); ++c) row[header[c]] = cells[c];
    table[row["scenario"] + " " + row["controller"] + " " + row["plant"]] = row;
  }
  ASSERT_EQ(table.size(), 16u);
  auto value = [&](const std::string& run, const std::string& column) {
    const auto& cell = table.at(run).at(column);
    EXPECT_FALSE(cell.empty()) << run << ": " << column;
    return cell.empty() ? std::nan("") : std::stod(cell);
  };
  // Per-task compute time (median): a column per task, filled in every row (wall-clock, so only > 0).
  for (const char* task : {"estimator", "controller", "allocator", "plant", "tick"}) {
    const std::string column = std::string("timing.") + task + ".p50_ns";
    ASSERT_NE(std::find(header.begin(), header.end(), column), header.end()) << column;
    for (const auto& [run, row] : table) EXPECT_GT(value(run, column), 0.0) << run;
  }
  for (const char* plant : {"cvode", "simbody"}) {
    const std::string p = plant;
    for (const char* scenario : {"hover_step", "wall_push"}) {
      const std::string s = std::string(scenario) + " ";
      // M_v = M: the impedance law is the PD law with the same gains; the two compute
      // the wrench in different orders, so the runs agree to rounding (1e-7 relative).
      for (const char* column : {"rms_position_error", "settling_time"}) {
        const double a = value(s + "impedance " + p, column), b = value(s + "pd_geometric " + p, column);
        EXPECT_NEAR(a, b, 1e-6 * std::abs(a)) << s << p << " " << column;
      }
      // M_v = 2 m: omega_n 3 -> 2.1 rad/s, zeta 1 -> 0.71: settles later (2.0 s -> 2.7 to 2.8 s).
      EXPECT_GT(value(s + "impedance_Mv2 " + p, "settling_time"), value(s + "impedance " + p, "settling_time") + 0.5);
      // In free flight the estimate is about zero (on Simbody it sees the arms' small
      // unmodelled inertial terms): the same settling to a few ticks.
      EXPECT_NEAR(value(s + "impedance_Mv2 " + p, "settling_time"),
                  value(s + "impedance_Mv2_no_est " + p, "settling_time"), 0.005);
    }
    // The push: the estimate keeps the static stiffness K; without it K M / M_v = K / 2.
    EXPECT_NEAR(value("hover_step impedance_Mv2 " + p, "push_deflection"),
                value("hover_step impedance " + p, "push_deflection"), 0.03);
    EXPECT_GT(value("hover_step impedance_Mv2_no_est " + p, "push_deflection"),
              1.9 * value("hover_step impedance " + p, "push_deflection"));
    EXPECT_NEAR(value("wall_push impedance " + p, "push_force_error"), 0.0, 0.1);         // N
    EXPECT_NEAR(value("wall_push impedance_Mv2 " + p, "push_force_error"), 0.0, 0.1);
    EXPECT_NEAR(value("wall_push impedance_Mv2_no_est " + p, "push_force_error"), -2.5, 0.1);  // 5 N / 2
    const auto& failed = table.at("wall_push impedance_Mv2_no_est " + p);
    EXPECT_EQ(failed.at("ok"), "false");
    EXPECT_EQ(failed.at("error"), "failed: pushing");
    EXPECT_TRUE(failed.at("force_settling_time").empty());  // never within 5 % of 5 N: not settled
  }
  // The two plants agree on the tracking.
  for (const auto& [run, row] : table) {
    if (row.at("plant") != "cvode") continue;
    const std::string other = row.at("scenario") + " " + row.at("controller") + " simbody";
    EXPECT_NEAR(value(run, "rms_position_error"), value(other, "rms_position_error"), 1e-3) << run;
    EXPECT_NEAR(value(run, "settling_time"), value(other, "settling_time"), 0.01) << run;
  }
}

}  // namespace
}  // namespace omniexec
