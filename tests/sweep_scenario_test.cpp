// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// scenarios/sweeps/servo_lag_vs_k_yaw.yaml through `omniexec sweep`: 40 runs
// (about 5 s on 2 cores); the results docs/sweeps.md states: with 4x the
// nominal servo lag, yaw through the tilts (k_yaw = 1) diverges after a yaw
// step, k_yaw <= 0.75 stays calm; in the gusty wind that twists the body the
// other end is lost (k_yaw <= 0.5 saturates the rotors), k_yaw = 1 stays;
// at nominal lag every k_yaw is calm in both, and the wind does excite yaw.
#include <gtest/gtest.h>

#include "support.hpp"

namespace omniexec {
namespace {

TEST(SweepScenario, ServoLagVsKYaw) {
  const auto dir = test::temp_dir("sweep_servo_lag");
  auto r = test::run_cli({"sweep", test::source_path("scenarios/sweeps/servo_lag_vs_k_yaw.yaml"), "--out",
                          dir.string()}, "sweep_scenario");
  // Exit 1: the four lost runs are not ok (each ended at a stop condition).
  ASSERT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE((r.out + r.err).find("40 runs, 4 not ok"), std::string::npos) << r.out << r.err;
  const auto rows = test::lines(test::read_file(dir / "results.csv"));
  ASSERT_EQ(rows.size(), 41u);
  EXPECT_EQ(rows[0],
            "run,scenario,servo_lag,k_yaw,exit,ok,yaw_rate_rms,yaw_rate_max_late,final_yaw_error,max_tilt,"
            "max_yaw_deflection,error");
  auto rms = [&](const std::string& prefix) {
    for (const auto& row : rows) {
      if (row.find(prefix) == 4) {
        std::size_t pos = 0;
        for (int c = 0; c < 6; ++c) pos = row.find(',', pos) + 1;
        return std::stod(row.substr(pos, row.find(',', pos) - pos));
      }
    }
    ADD_FAILURE() << "no row " << prefix;
    return 0.0;
  };
  // A lost run ends at its scenario's stop condition: exit 1, not ok, the
  // condition in the error column.
  auto stopped = [&](const std::string& prefix, const std::string& condition) {
    for (const auto& row : rows) {
      if (row.find(prefix) != 4) continue;
      EXPECT_NE(row.find(prefix + "1,false,"), std::string::npos) << row;
      EXPECT_NE(row.find("stop condition '" + condition + "'"), std::string::npos) << row;
      return;
    }
    ADD_FAILURE() << "no row " << prefix;
  };
  stopped("yaw_step,4x,1,", "left_the_area");  // diverged (spinning) and flung away
  EXPECT_LT(rms("yaw_step,4x,0.75,"), 0.01);
  EXPECT_LT(rms("yaw_step,4x,0,"), 0.01);
  for (const char* k : {"0", "0.5", "1"}) EXPECT_LT(rms(std::string("yaw_step,nominal,") + k + ","), 0.01) << k;
  // The wind's twist and gust move the yaw (rad/s RMS about 0.02), calmly at nominal lag.
  for (const char* k : {"0", "0.5", "1"}) {
    EXPECT_GT(rms(std::string("hover_wind,nominal,") + k + ","), 0.01) << k;
    EXPECT_LT(rms(std::string("hover_wind,nominal,") + k + ","), 0.05) << k;
  }
  stopped("hover_wind,4x,0,", "left_the_area");  // lost: the rotors saturate after the gust
  stopped("hover_wind,4x,0.5,", "flipped");
  EXPECT_LT(rms("hover_wind,4x,1,"), 0.5);   // kept (a slowly decaying oscillation)
}

}  // namespace
}  // namespace omniexec
