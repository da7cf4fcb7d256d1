// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Heap allocations on the simbody plant's real-time path, counted by a
// replacement global allocator (operator new and malloc, calloc, realloc) on
// the calling thread, as tests/alloc_test.cpp does for the executive.
//
// Simbody 3.7 allocates inside every step: its forward dynamics
// (SimbodyMatterSubsystemRep::calcTreeForwardDynamicsOperator) builds a
// temporary Vector in each realisation of the accelerations (2 blocks), and
// its Integrators build more temporaries per step (measured before the
// scratch arena: 55 blocks per step for SemiExplicitEulerIntegrator, 124 for
// RungeKutta3). None of it can be avoided through Simbody's API, so the
// model's advance_to() runs in an omniexec::ScratchScope: those blocks come
// from its preallocated arena. This test proves, over thousands of advances
// with a changing command, external wrench, contact and noise:
//  - zero heap allocations per advance and per begin_period(), for the
//    model alone and for the plugin (actuator models, contact law, noise,
//    outputs, the State's discrete variable, the tilt drive add nothing);
//  - Simbody's temporaries are really there and really served by the arena
//    (a constant count per advance, the same for the plugin as for the
//    bare model), with no overflow to the heap.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include "omniexec/scratch.hpp"
#include "omniexec/plugin_harness.hpp"
#include "simbody_vehicle.hpp"

#include "support/alloc_counter.hpp"  // the counting allocator (tests/support)

using omniexec::test::g_allocations;
using omniexec::test::g_scratch_allocations;
using omniexec::test::t_counting;

namespace omniexec {
namespace {

constexpr int kWarmup = 100;
constexpr int kAdvances = 5000;
constexpr double kDt = 1e-3;

// Allocations of each of kAdvances advances of the plugin, with a command
// that changes every tick (rotor speeds and tilts), an external wrench and
// the wall contact in play, and noise on.
struct Counts {
  long heap;
  long scratch;
  bool operator==(const Counts&) const = default;
};

std::vector<Counts> plugin_allocations(const std::string& integrator) {
  HarnessOptions o;
  o.vehicle_file = OMNIEXEC_SOURCE_DIR "/scenarios/vehicles/omniquad.yaml";
  o.initial_state.p_WB[2] = 1.0;
  o.initial_state.q_WB[0] = 1.0;
  o.has_initial_state = true;
  PluginHarness h("simbody",
                           "{integrator: " + integrator +
                               ", ground_enabled: false, contact_enabled: true, wall_point: [0.25, 0, 0], "
                               "noise_position: 0.001, noise_attitude: 0.001}",
                           o);
  h.configure();
  ActuatorCommand& c = h.input<ActuatorCommand>("actuator_cmd");
  Wrench& ext = h.input<Wrench>("external_wrench");
  const double omega_h = std::sqrt(2.1 * 9.81 / (4 * 2.585e-6));
  h.activate(0.0);
  std::vector<Counts> per_advance;
  for (int k = 0; k < kWarmup + kAdvances; ++k) {
    const double t = k * kDt;
    for (int i = 0; i < 4; ++i) {
      c.omega[i] = omega_h * (1.0 + 0.01 * std::sin(8.0 * t + i));
      c.alpha[i] = 0.3 * std::sin(4.4 * t + i);
    }
    ext.frame = k % 2;
    ext.f[1] = k > 2000 ? 5.0 : 0.0;
    const long before = g_allocations;
    const long scratch_before = g_scratch_allocations;
    t_counting = true;
    const bool ok = h.step();
    t_counting = false;
    EXPECT_TRUE(ok) << h.plant()->failure_reason();
    if (k >= kWarmup) {
      per_advance.push_back({g_allocations - before, g_scratch_allocations - scratch_before});
    }
  }
  return per_advance;
}

struct QuietDrive final : simbody_plant::Drive {
  void rotors(double, double* thrust, double* drag) const noexcept override {
    for (int i = 0; i < 4; ++i) {
      thrust[i] = 5.15;
      drag[i] = 0.0;
    }
  }
  void tilt(int i, double t, double& alpha, double& alpha_dot) const noexcept override {
    alpha = 0.3 * std::sin(4.4 * t + i);
    alpha_dot = 1.32 * std::cos(4.4 * t + i);
  }
  void base_loads(double, const simbody_plant::BodyKinematics&,
                  simbody_plant::BaseLoads& out) const noexcept override {
    std::memset(&out, 0, sizeof(out));
  }
};

// The bare model's allocations per advance_to(), and begin_period()'s.
void model_allocations(simbody_plant::IntegratorKind kind, std::vector<Counts>& advance,
                       std::vector<Counts>& begin, simbody_plant::ScratchUse& use) {
  QuietDrive drive;
  simbody_plant::SolverConfig solver;
  solver.integrator = kind;
  simbody_plant::VehicleModel model(simbody_plant::VehicleModelConfig{}, solver, drive);
  simbody_plant::BodyState x0{};
  x0.q_WB[0] = 1.0;
  x0.p_WB[2] = 1.0;
  model.reset(0.0, x0);
  const double cmd[4] = {0, 0, 0, 0};
  for (int k = 0; k < kWarmup + kAdvances; ++k) {
    const double t1 = (k + 1) * kDt;
    const Counts before{g_allocations, g_scratch_allocations};
    t_counting = true;
    model.begin_period(t1, cmd, cmd);
    t_counting = false;
    const Counts after_begin{g_allocations, g_scratch_allocations};
    t_counting = true;
    const bool ok = model.advance_to(t1);
    t_counting = false;
    EXPECT_TRUE(ok) << model.last_error();
    if (k >= kWarmup) {
      begin.push_back({after_begin.heap - before.heap, after_begin.scratch - before.scratch});
      advance.push_back({g_allocations - after_begin.heap,
                         g_scratch_allocations - after_begin.scratch});
    }
  }
  use = model.scratch_use();
}

TEST(AllocationCounter, SeesHeapAndScratchAllocations) {
  static int* volatile p = nullptr;
  const long heap0 = g_allocations, scratch0 = g_scratch_allocations;
  t_counting = true;
  p = new int(3);
  t_counting = false;
  delete p;
  EXPECT_EQ(g_allocations - heap0, 1);
  omniexec::ScratchArena arena(1024);
  {
    omniexec::ScratchScope scope(arena);
    t_counting = true;
    p = new int(4);
    t_counting = false;
    EXPECT_TRUE(omniexec::ScratchArena::owns_any(const_cast<int*>(p)));
    delete p;
  }
  EXPECT_EQ(g_allocations - heap0, 1);
  EXPECT_EQ(g_scratch_allocations - scratch0, 1);
}

// The default stepper: zero heap blocks per advance, Simbody's temporaries
// from the scratch arena.
TEST(SimbodyAllocations, NoHeapAllocationPerAdvanceSemiExplicitEuler) {
  std::vector<Counts> advance, begin;
  simbody_plant::ScratchUse use{};
  model_allocations(simbody_plant::IntegratorKind::kSemiExplicitEuler, advance, begin, use);
  const std::vector<Counts> plugin = plugin_allocations("semi_explicit_euler");
  ASSERT_EQ(plugin.size(), static_cast<std::size_t>(kAdvances));
  const long per_step = advance.front().scratch;
  for (int k = 0; k < kAdvances; ++k) {
    const auto i = static_cast<std::size_t>(k);
    ASSERT_EQ(begin[i], (Counts{0, 0})) << "begin_period allocated, advance " << k;
    ASSERT_EQ(advance[i], (Counts{0, per_step})) << "the model's advance, advance " << k;
    ASSERT_EQ(plugin[i], (Counts{0, per_step})) << "the plugin's advance, advance " << k;
  }
  std::printf("semi_explicit_euler: 0 heap blocks per advance; Simbody's %ld temporaries per "
              "advance served by the scratch arena (high water %ld of %ld bytes, %ld overflows)\n",
              per_step, use.high_water, use.capacity, use.overflows);
  EXPECT_EQ(use.overflows, 0);
#if !defined(__SANITIZE_ADDRESS__)
  EXPECT_GT(per_step, 0);  // Simbody 3.7's temporaries: see the file comment
#endif
}

// Simbody's own Integrators (the optional runge_kutta_* methods) allocate
// from the heap in every step; the plugin still adds nothing, and every
// advance allocates the same (no growth).
TEST(SimbodyAllocations, SimbodyIntegratorsAllocateOnlyInsideTheirStep) {
  std::vector<Counts> advance, begin;
  simbody_plant::ScratchUse use{};
  model_allocations(simbody_plant::IntegratorKind::kRungeKutta3, advance, begin, use);
  const std::vector<Counts> plugin = plugin_allocations("runge_kutta_3");
  const Counts per_step = advance.front();
  for (int k = 0; k < kAdvances; ++k) {
    const auto i = static_cast<std::size_t>(k);
    ASSERT_EQ(begin[i], (Counts{0, 0})) << "begin_period allocated, advance " << k;
    ASSERT_EQ(advance[i], per_step) << "Simbody's step, advance " << k;
    ASSERT_EQ(plugin[i], per_step) << "the plugin allocated besides Simbody's step, advance " << k;
  }
  EXPECT_EQ(per_step.scratch, 0);
  EXPECT_EQ(use.allocations, 0);
  std::printf("runge_kutta_3: %ld heap blocks per advance, all inside Simbody's Integrator\n",
              per_step.heap);
#if !defined(__SANITIZE_ADDRESS__)
  EXPECT_GT(per_step.heap, 0);
#endif
}
}  // namespace
}  // namespace omniexec
