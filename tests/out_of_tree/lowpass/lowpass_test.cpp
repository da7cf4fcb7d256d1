// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Tests of the lowpass plugin through the real loader: the library is found
// on OMNIEXEC_PLUGIN_PATH (CTest sets it to this build folder), its
// parameters are validated exactly as a scenario's would be.
#include <gtest/gtest.h>
#include <omniexec/plugin_harness.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

using omniexec::ConfigError;
using omniexec::Scalar;
using omniexec::HarnessOptions;
using omniexec::PluginHarness;

constexpr double kTol = 1e-12;

// The message of the ConfigError that building or configuring throws.
std::string error_of(const std::string& params_yaml) {
  try {
    PluginHarness h("lowpass", params_yaml);
    h.configure();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(LowPass, DeclaresPortsAndParameters) {
  PluginHarness h("lowpass");
  EXPECT_EQ(h.descriptor().category, std::string("filter"));
  ASSERT_EQ(h.spec().inputs().size(), 1u);
  EXPECT_EQ(h.spec().inputs()[0].name, "in");
  EXPECT_EQ(h.spec().inputs()[0].type, omniexec::SignalType::Scalar);
  ASSERT_EQ(h.spec().outputs().size(), 1u);
  EXPECT_EQ(h.spec().outputs()[0].name, "out");
  const omniexec::ParamSpec& tau = h.spec().params().at(0);
  EXPECT_EQ(tau.name, "time_constant");
  EXPECT_EQ(tau.unit, "s");
  EXPECT_EQ(tau.vehicle_key, "lowpass.time_constant");
  EXPECT_TRUE(tau.tunable);
}

TEST(LowPass, StepResponseIsTheExactExponential) {
  // tau = 20 ms at 1 kHz: after n steps of u = 1 from y = 0,
  // y = 1 - (1 - a)^n = 1 - exp(-n dt / tau) with dt = 1 ms.
  PluginHarness h("lowpass", "{time_constant: 0.02}");
  h.activate();
  h.input<Scalar>("in").value = 1.0;
  for (int n = 1; n <= 100; ++n) {
    h.step();
    EXPECT_NEAR(h.output<Scalar>("out").value, 1.0 - std::exp(-n * 1e-3 / 0.02), kTol) << n;
  }
}

TEST(LowPass, UsesItsOwnRate) {
  // At 250 Hz of a 1 kHz base rate the period is 4 ms: one step gives
  // 1 - exp(-4 ms / 20 ms), and time moves on by 4 ms.
  HarnessOptions options;
  options.rate_hz = 250;
  PluginHarness h("lowpass", "{time_constant: 0.02, initial: 0.5}", options);
  h.activate();
  EXPECT_DOUBLE_EQ(h.output<Scalar>("out").value, 0.5);
  h.input<Scalar>("in").value = 1.5;
  h.step();
  EXPECT_NEAR(h.output<Scalar>("out").value, 0.5 + 1.0 * (1.0 - std::exp(-0.2)), kTol);
  EXPECT_EQ(h.tick(), 4);
}

TEST(LowPass, HoldsItsOutputOnNonFiniteInput) {
  PluginHarness h("lowpass", "{time_constant: 0.02}");
  h.activate();
  h.input<Scalar>("in").value = 1.0;
  h.step();
  const double held = h.output<Scalar>("out").value;
  h.input<Scalar>("in").value = std::nan("");
  h.step();
  EXPECT_EQ(h.output<Scalar>("out").value, held);
}

TEST(LowPass, RefusesTimeConstantOutsideItsRange) {
  const std::string err = error_of("{time_constant: 0}");
  EXPECT_NE(err.find("params.time_constant: 0 is outside [0.001, 100]"), std::string::npos) << err;
  EXPECT_NE(error_of("{time_constnt: 1}").find("plugin lowpass has no parameter 'time_constnt'"),
            std::string::npos);
}

TEST(LowPass, TakesItsDefaultFromTheVehicleFile) {
  const std::filesystem::path vehicle =
      std::filesystem::path(::testing::TempDir()) / "lowpass_test_vehicle.yaml";
  std::ofstream(vehicle) << "lowpass:\n  time_constant: 0.5\n";
  HarnessOptions options;
  options.vehicle_file = vehicle.string();
  PluginHarness h("lowpass", "{}", options);
  h.activate();
  h.input<Scalar>("in").value = 1.0;
  h.step();
  EXPECT_NEAR(h.output<Scalar>("out").value, 1.0 - std::exp(-1e-3 / 0.5), kTol);
}

TEST(LowPass, TimeConstantIsTunableAtRunTime) {
  PluginHarness h("lowpass", "{time_constant: 0.02}");
  h.activate();
  ASSERT_TRUE(h.set_param("time_constant", 0.001));  // a = 1 - exp(-1)
  h.input<Scalar>("in").value = 1.0;
  h.step();
  EXPECT_NEAR(h.output<Scalar>("out").value, 1.0 - std::exp(-1.0), kTol);
  EXPECT_THROW(h.set_param("time_constant", 1000.0), ConfigError);  // outside [0.001, 100]
  EXPECT_THROW(h.set_param("initial", 1.0), ConfigError);           // not tunable
}

}  // namespace
