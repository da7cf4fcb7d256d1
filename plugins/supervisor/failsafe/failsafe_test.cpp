// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The "failsafe" supervisor through the real loader: each trigger switches
// the mode at the step its duration names (counted in steps), with its
// event; recovery where the cause allows it (link, saturation) and none
// after a fault; hold, land and disarm outputs; the contact force limit
// holds the reference back along the estimated normal; step() allocates
// nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "omniexec/plugin.hpp"
#include "omniexec/plugin_harness.hpp"
#include "omniquad/vehicle.hpp"
#include "support/alloc_counter.hpp"

namespace omniexec {
namespace {

constexpr int kFree = 0, kContact = 1, kHold = 2, kLand = 3, kDisarm = 4;

HarnessOptions with_vehicle() {
  HarnessOptions o;
  o.vehicle_file = OMNIEXEC_SOURCE_DIR "/scenarios/vehicles/omniquad.yaml";
  return o;
}

// A hovering vehicle at (0, 0, 1) m with its reference there, a hover
// command, a live link, nothing estimated, nothing saturated.
struct Bench {
  explicit Bench(const std::string& params = "{}") : h("failsafe", params, with_vehicle()) {
    State& x = h.input<State>("state");
    x.p_WB[2] = 1.0;
    Reference& r = h.input<Reference>("reference");
    r.p_WB[2] = 1.0;
    Wrench& w = h.input<Wrench>("wrench_request");
    w.f[2] = 25.0;
    w.frame = kWrenchInBody;
    h.input<Sticks>("sticks").valid = 1.0;
    h.input<Wrench>("wrench_est").frame = kWrenchInBody;
    h.input<Wrench>("unallocated").frame = kWrenchInBody;
    h.activate();
  }
  int mode() const { return static_cast<int>(h.output<SupervisorStatus>("supervisor_status").mode); }
  // Step until the mode changes or `max` steps; the tick of the step that changed it (-1: none).
  std::int64_t until_change(int max) {
    const int m0 = mode();
    for (int i = 0; i < max; ++i) {
      const std::int64_t k = h.tick();
      h.step();
      if (mode() != m0) return k;
    }
    return -1;
  }
  PluginHarness h;
};

TEST(Failsafe, LinkLossHoldsAfterTheTimeoutThenLandsThenDisarmsOnTouchdown) {
  Bench b("{link_timeout: 0.05, hold_time: 2.0, touchdown_time: 0.5}");
  for (int i = 0; i < 100; ++i) b.h.step();
  EXPECT_EQ(b.mode(), kFree);
  b.h.input<Sticks>("sticks").valid = 0.0;  // from tick 100
  // Seen invalid on 50 consecutive steps: ticks 100..149.
  EXPECT_EQ(b.until_change(1000), 149);
  EXPECT_EQ(b.mode(), kHold);
  const Reference& out = b.h.output<Reference>("reference_cmd");
  EXPECT_DOUBLE_EQ(out.p_WB[2], 1.0);  // the pose at entry, zero velocity
  EXPECT_DOUBLE_EQ(out.v_WB_W[2], 0.0);
  // Still invalid after hold_time (2000 steps after the transition): land.
  EXPECT_EQ(b.until_change(5000), 149 + 2000);
  EXPECT_EQ(b.mode(), kLand);
  b.h.step();
  EXPECT_LT(out.p_WB[2], 1.0);
  EXPECT_NEAR(out.v_WB_W[2], -0.3, 1e-12);  // land_speed
  // The controller still flies (no fault): its command passes.
  EXPECT_DOUBLE_EQ(b.h.output<Wrench>("wrench_cmd").f[2], 25.0);
  // On the ground and still: disarm after touchdown_time.
  State& x = b.h.input<State>("state");
  x.p_WB[2] = 0.12;
  const std::int64_t on_ground = b.h.tick();
  EXPECT_EQ(b.until_change(5000), on_ground + 499);
  EXPECT_EQ(b.mode(), kDisarm);
  EXPECT_EQ(b.h.output<Scalar>("disarm").value, 1.0);
  EXPECT_EQ(b.h.output<Wrench>("wrench_cmd").f[2], 0.0);
  // Disarm is final: the link coming back changes nothing.
  b.h.input<Sticks>("sticks").valid = 1.0;
  EXPECT_EQ(b.until_change(3000), -1);

  const auto& ev = b.h.events();
  ASSERT_EQ(ev.size(), 3u);
  EXPECT_EQ(ev[0].tick, 149);
  EXPECT_STREQ(ev[0].event.kind, "mode");
  EXPECT_STREQ(ev[0].event.from, "free");
  EXPECT_STREQ(ev[0].event.to, "hold");
  EXPECT_STREQ(ev[0].event.reason, "link_lost");
  EXPECT_STREQ(ev[1].event.to, "land");
  EXPECT_STREQ(ev[1].event.reason, "hold_timeout");
  EXPECT_STREQ(ev[2].event.to, "disarm");
  EXPECT_STREQ(ev[2].event.reason, "touchdown");
  EXPECT_EQ(ev[2].event.code, kDisarm);
  EXPECT_EQ(b.h.output<SupervisorStatus>("supervisor_status").transitions, 3.0);
}

TEST(Failsafe, TheLinkBackWithinTheHoldRecoversAfterRecoverTime) {
  Bench b("{link_timeout: 0.05, recover_time: 0.5, hold_time: 3.0}");
  // No link yet (a joystick that has not come up): no failsafe.
  b.h.input<Sticks>("sticks").valid = 0.0;
  Bench fresh("{link_timeout: 0.05}");
  fresh.h.input<Sticks>("sticks").valid = 0.0;
  EXPECT_EQ(fresh.until_change(1000), -1);
  // Bench b had valid sticks on its first step (activate + one step below).
  b.h.input<Sticks>("sticks").valid = 1.0;
  b.h.step();
  b.h.input<Sticks>("sticks").valid = 0.0;
  EXPECT_EQ(b.until_change(1000), 50);
  EXPECT_EQ(b.mode(), kHold);
  for (int i = 0; i < 300; ++i) b.h.step();
  b.h.input<Sticks>("sticks").valid = 1.0;
  const std::int64_t back = b.h.tick();
  EXPECT_EQ(b.until_change(2000), back + 499);
  EXPECT_EQ(b.mode(), kFree);
  EXPECT_STREQ(b.h.events().back().event.reason, "recovered");
  // A short dropout (below link_timeout) is not a failsafe.
  b.h.input<Sticks>("sticks").valid = 0.0;
  for (int i = 0; i < 49; ++i) b.h.step();
  b.h.input<Sticks>("sticks").valid = 1.0;
  EXPECT_EQ(b.until_change(500), -1);
}

TEST(Failsafe, PersistentSaturationHoldsAndItsEndRecovers) {
  Bench b("{saturation_time: 0.3, recover_time: 1.0}");
  AllocationStatus& st = b.h.input<AllocationStatus>("allocation_status");
  // Saturated with one free step in between: the count starts again.
  st.saturated = 1.0;
  for (int i = 0; i < 299; ++i) b.h.step();
  st.saturated = 0.0;
  b.h.step();
  EXPECT_EQ(b.mode(), kFree);
  st.saturated = 1.0;
  const std::int64_t from = b.h.tick();
  EXPECT_EQ(b.until_change(1000), from + 299);
  EXPECT_EQ(b.mode(), kHold);
  EXPECT_STREQ(b.h.events().back().event.reason, "saturation");
  st.saturated = 0.0;
  const std::int64_t clear = b.h.tick();
  EXPECT_EQ(b.until_change(3000), clear + 999);
  EXPECT_EQ(b.mode(), kFree);
}

TEST(Failsafe, ALargeUnallocatedWrenchHolds) {
  Bench b("{saturation_time: 0.1, unallocated_force: 5.0, unallocated_torque: 0.5}");
  Wrench& u = b.h.input<Wrench>("unallocated");
  u.f[1] = 4.9;  // below: nothing
  EXPECT_EQ(b.until_change(500), -1);
  u.f[1] = 0.0;
  u.tau[2] = 0.6;  // a torque above its threshold
  const std::int64_t from = b.h.tick();
  EXPECT_EQ(b.until_change(500), from + 99);
  EXPECT_STREQ(b.h.events().back().event.reason, "unallocated");
}

TEST(Failsafe, AFaultHoldsWithTheLastGoodCommandBlendsToTheFallbackThenLandsAndNeverRecovers) {
  Bench b("{blend_time: 0.2, fault_hold_time: 1.0}");
  for (int i = 0; i < 10; ++i) b.h.step();
  // The executive restored the controller's last good output (25 N up) and
  // hands the fault over before the supervisor steps.
  b.h.fault("controller", "wrench_request", std::nan(""));
  const std::int64_t k = b.h.tick();
  b.h.step();
  EXPECT_EQ(b.mode(), kHold);
  EXPECT_EQ(b.h.events().back().tick, k);
  EXPECT_STREQ(b.h.events().back().event.reason, "fault");
  const Wrench& w = b.h.output<Wrench>("wrench_cmd");
  // Step 0 of the blend: still (almost all) the last good command.
  EXPECT_NEAR(w.f[2], 25.0, 1e-9);
  // The controller's request now means nothing: a wild value changes nothing.
  b.h.input<Wrench>("wrench_request").f[2] = 1000.0;
  for (int i = 0; i < 200; ++i) b.h.step();
  // Blended: the fallback's hover thrust m g at the hold pose.
  const double mg = omniquad::VehicleParams{}.total_mass() * 9.81;
  EXPECT_NEAR(w.f[2], mg, 1e-9);
  EXPECT_EQ(b.h.output<SupervisorStatus>("supervisor_status").faults, 1.0);
  EXPECT_EQ(b.until_change(2000), k + 1000);
  EXPECT_EQ(b.mode(), kLand);
  // The fallback flies the descent: less than m g while it accelerates down.
  b.h.step();
  EXPECT_LT(w.f[2], mg);
  // No recovery from a fault, whatever the link does.
  EXPECT_EQ(b.until_change(3000), -1);
}

TEST(Failsafe, ContactFromTheEstimateHoldsTheReferenceBackToTheForceLimit) {
  Bench b("{contact_force: 2.0, contact_time: 0.05, force_limit: 4.0, limit_rate: 0.05, release_force: 1.0, "
          "release_time: 0.3}");
  Reference& r = b.h.input<Reference>("reference");
  r.p_WB[0] = 1.5;  // the pilot pushes on, into a wall along +x
  Wrench& est = b.h.input<Wrench>("wrench_est");
  est.f[0] = -6.0;  // the wall pushes back with 6 N (B = W here: level)
  EXPECT_EQ(b.until_change(500), 49);
  EXPECT_EQ(b.mode(), kContact);
  EXPECT_STREQ(b.h.events().back().event.reason, "contact");
  // 6 N against a 4 N limit: the reference goes back along -x at
  // limit_rate * 2 N = 0.1 m/s.
  for (int i = 0; i < 1000; ++i) b.h.step();
  const Reference& out = b.h.output<Reference>("reference_cmd");
  const SupervisorStatus& st = b.h.output<SupervisorStatus>("supervisor_status");
  EXPECT_NEAR(st.push_offset, 0.1 * 1.001, 1e-9);  // 1001 steps in contact
  EXPECT_NEAR(out.p_WB[0], 1.5 - st.push_offset, 1e-12);
  EXPECT_DOUBLE_EQ(out.p_WB[1], 0.0);
  EXPECT_DOUBLE_EQ(st.contact_force, 6.0);
  // The haptic force: the estimate plus the wall of the held-back distance.
  EXPECT_NEAR(b.h.output<Wrench>("haptic_wrench").f[0], -6.0 - 50.0 * st.push_offset, 1e-9);
  // Below the limit it gives the distance back; released when free of the wall.
  est.f[0] = -0.5;
  EXPECT_NE(b.until_change(2000), -1);
  EXPECT_EQ(b.mode(), kFree);
  EXPECT_STREQ(b.h.events().back().event.reason, "released");
  EXPECT_EQ(st.push_offset, 0.0);
  EXPECT_DOUBLE_EQ(out.p_WB[0], 1.5);  // the pilot's reference again, with nothing held back
}

TEST(Failsafe, AnEstimateBeyondTheDivergenceLimitsHoldsWithTheFallbackThenLands) {
  Bench b("{diverge_force: 40.0, fault_hold_time: 0.5}");
  b.h.input<Wrench>("wrench_est").f[1] = 41.0;
  EXPECT_EQ(b.until_change(10), 0);
  EXPECT_EQ(b.mode(), kHold);
  EXPECT_STREQ(b.h.events().back().event.reason, "estimator_diverged");
  EXPECT_DOUBLE_EQ(b.h.events().back().event.value, 41.0);
  EXPECT_EQ(b.until_change(1000), 500);
  EXPECT_EQ(b.mode(), kLand);
  // A non-finite estimate is a diverged one too.
  Bench c;
  c.h.input<Wrench>("wrench_est").tau[0] = std::nan("");
  EXPECT_EQ(c.until_change(10), 0);
  EXPECT_STREQ(c.h.events().back().event.reason, "estimator_diverged");
}

TEST(Failsafe, StepAllocatesNothing) {
  Bench b;
  b.h.input<Sticks>("sticks").valid = 0.0;
  b.h.input<Wrench>("wrench_est").f[0] = -6.0;
  b.h.fault("controller", "wrench_request", std::nan(""));
  EXPECT_EQ(test::allocations_during([&] { for (int i = 0; i < 3000; ++i) b.h.step(); }), 0);
  EXPECT_GE(b.h.events().size(), 2u);
}

}  // namespace
}  // namespace omniexec
