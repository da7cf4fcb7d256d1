// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The "omni_prio" allocator through the real loader: within the envelope
// it makes the wrench (checked with the forward model), beyond it the
// unallocated output is exactly the request minus the command's wrench and
// the moments are kept; the tilt window is taken around the actual tilts
// (actuator_state) with the declared horizon; each actuator's limit is
// reported; an unusable input holds the last good command; step()
// allocates nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "omniexec/plugin.hpp"
#include "omniexec/plugin_harness.hpp"
#include "omniquad/vehicle.hpp"
#include "support/alloc_counter.hpp"

namespace omniexec {
namespace {

using omniquad::kRotors;
using omniquad::Vec6;

const omniquad::VehicleParams kVehicle{};

HarnessOptions with_vehicle() {
  HarnessOptions o;
  o.vehicle_file = OMNIEXEC_SOURCE_DIR "/scenarios/vehicles/omniquad.yaml";
  return o;
}

Vec6 hover(double fx = 0.0) {
  Vec6 w = Vec6::Zero();
  w[0] = fx;
  w[2] = kVehicle.total_mass() * 9.81;
  return w;
}

// One step with request w; the servos then follow the command exactly
// (`follow`) or stay where they are.
const ActuatorCommand& step(PluginHarness& h, const Vec6& w, bool follow = true) {
  Wrench& in = h.input<Wrench>("wrench_cmd");
  for (int r = 0; r < 3; ++r) {
    in.f[r] = w[r];
    in.tau[r] = w[3 + r];
  }
  in.frame = kWrenchInBody;
  h.step();
  const ActuatorCommand& c = h.output<ActuatorCommand>("actuator_cmd");
  ActuatorState& s = h.input<ActuatorState>("actuator_state");
  s.count = kRotors;
  if (follow) {
    for (int i = 0; i < kRotors; ++i) {
      s.omega[i] = c.omega[i];
      s.alpha[i] = c.alpha[i];
    }
  }
  return c;
}

Vec6 wrench_of(const ActuatorCommand& c) { return omniquad::wrench_from_actuators(kVehicle, c.omega, c.alpha); }

TEST(OmniPrio, WithinTheEnvelopeItMakesTheWrench) {
  PluginHarness h("omni_prio", "{}", with_vehicle());
  h.configure();
  h.activate();
  Vec6 w = hover(3.0);
  w[5] = 0.3;
  for (int k = 0; k < 300; ++k) step(h, w);
  const ActuatorCommand& c = step(h, w);
  EXPECT_LT((wrench_of(c) - w).norm(), 1e-6);
  const Wrench& u = h.output<Wrench>("unallocated");
  EXPECT_EQ(u.frame, kWrenchInBody);
  for (int r = 0; r < 3; ++r) {
    EXPECT_NEAR(u.f[r], 0.0, 1e-6);
    EXPECT_NEAR(u.tau[r], 0.0, 1e-6);
  }
  const AllocationStatus& st = h.output<AllocationStatus>("allocation_status");
  EXPECT_EQ(st.saturated, 0.0);
  EXPECT_EQ(st.count, kRotors);
  for (int i = 0; i < kRotors; ++i) {
    EXPECT_EQ(st.rotor_limit[i], 0.0);
    EXPECT_EQ(st.tilt_limit[i], 0.0);
  }
}

TEST(OmniPrio, BeyondTheEnvelopeTheUnallocatedWrenchIsWhatIsMissing) {
  PluginHarness h("omni_prio", "{}", with_vehicle());
  h.configure();
  h.activate();
  const Vec6 w = hover(60.0);  // twice the lateral force it can make
  for (int k = 0; k < 500; ++k) step(h, w);
  const ActuatorCommand& c = step(h, w);
  const Wrench& u = h.output<Wrench>("unallocated");
  const Vec6 miss = w - wrench_of(c);  // the forward model of vehicle.hpp
  for (int r = 0; r < 3; ++r) {
    EXPECT_NEAR(u.f[r], miss[r], 1e-9);
    EXPECT_NEAR(u.tau[r], miss[3 + r], 1e-9);
  }
  EXPECT_GT(u.f[0], 20.0);                                           // N: the lateral force goes
  EXPECT_LT(std::hypot(u.tau[0], u.tau[1], u.tau[2]), 0.01);         // N m: the moments stay
  EXPECT_LT(std::abs(u.f[2]), 0.2);                                  // N: the vertical force next
  const AllocationStatus& st = h.output<AllocationStatus>("allocation_status");
  EXPECT_EQ(st.saturated, 1.0);
  EXPECT_GE(st.saturated_count, 500.0);
  EXPECT_EQ(c.saturated, 1.0);
  bool rotor_at_max = false;
  for (int i = 0; i < kRotors; ++i) rotor_at_max = rotor_at_max || st.rotor_limit[i] == 1.0;
  EXPECT_TRUE(rotor_at_max);
}

// The servos do not move (actuator_state stays at zero tilt): every command
// stays within rate x horizon of the actual tilt, and says it is at the end
// of its window. Default horizon: dead time + time constant + one period =
// 0.036 s (0.234 rad at 6.5 rad/s); tilt_horizon: 0 is one period.
TEST(OmniPrio, TheTiltWindowIsAroundTheActualTilts) {
  for (const auto& [params, window] : {std::pair<std::string, double>{"{}", 6.5 * 0.036},
                                       std::pair<std::string, double>{"{tilt_horizon: 0}", 6.5 * 0.001},
                                       std::pair<std::string, double>{"{tilt_horizon: 0.01}", 6.5 * 0.01}}) {
    PluginHarness h("omni_prio", params, with_vehicle());
    h.configure();
    h.activate();
    ActuatorState& s = h.input<ActuatorState>("actuator_state");
    s.count = kRotors;
    for (int k = 0; k < 20; ++k) {
      const ActuatorCommand& c = step(h, hover(20.0), false);
      for (int i = 0; i < kRotors; ++i) EXPECT_LE(std::abs(c.alpha[i]), window + 1e-12) << params;
    }
    const AllocationStatus& st = h.output<AllocationStatus>("allocation_status");
    int at_window = 0;
    for (int i = 0; i < kRotors; ++i) at_window += std::abs(st.tilt_limit[i]) == 2.0;
    EXPECT_EQ(at_window, kRotors) << params;
  }
}

TEST(OmniPrio, AnUnusableInputHoldsTheLastGoodCommand) {
  PluginHarness h("omni_prio", "{}", with_vehicle());
  h.configure();
  h.activate();
  const ActuatorCommand good = step(h, hover(1.0));
  Vec6 bad = hover();
  bad[1] = std::nan("");
  const ActuatorCommand& c = step(h, bad);
  for (int i = 0; i < kRotors; ++i) {
    EXPECT_EQ(c.omega[i], good.omega[i]);
    EXPECT_EQ(c.alpha[i], good.alpha[i]);
  }
  EXPECT_EQ(c.saturated, 1.0);
}

TEST(OmniPrio, StepAllocatesNothing) {
  PluginHarness h("omni_prio", "{}", with_vehicle());
  h.configure();
  h.activate();
  const long before = test::g_allocations.load();
  test::t_counting = true;
  for (int k = 0; k < 200; ++k) step(h, hover(k % 2 ? 60.0 : 1.0));
  test::t_counting = false;
  EXPECT_EQ(test::g_allocations.load() - before, 0);
}

TEST(OmniPrio, RefusesBadWeights) {
  PluginHarness h("omni_prio", "{weights: [1, 1, 1, 0, 1, 1]}", with_vehicle());
  try {
    h.configure();
    ADD_FAILURE() << "configured";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("priority weight 3 = 0 must be finite and > 0"), std::string::npos) << e.what();
  }
}

// disarm >= 0.5: rotors at omega_min, tilts at zero; nothing of the
// request is made, so all of it is unallocated.
TEST(OmniPrio, TheDisarmInputStopsTheRotors) {
  PluginHarness h("omni_prio", "{}", with_vehicle());
  h.configure();
  h.activate();
  const Vec6 w = hover(2.0);
  EXPECT_GT(step(h, w).omega[0], 1000.0);
  h.input<Scalar>("disarm").value = 1.0;
  const ActuatorCommand& c = step(h, w);
  for (int i = 0; i < kRotors; ++i) {
    EXPECT_EQ(c.omega[i], kVehicle.rotor.omega_min) << i;
    EXPECT_EQ(c.alpha[i], 0.0) << i;
  }
  const Wrench& u = h.output<Wrench>("unallocated");
  EXPECT_EQ(u.f[0], 2.0);
  EXPECT_EQ(u.f[2], w[2]);
  EXPECT_EQ(h.output<AllocationStatus>("allocation_status").saturated, 0.0);
  h.input<Scalar>("disarm").value = 0.0;
  EXPECT_GT(step(h, w).omega[0], 1000.0);
}

}  // namespace
}  // namespace omniexec
