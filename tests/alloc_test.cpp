// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// Proof that the tick path does not allocate: this binary replaces the
// global operator new/delete and malloc/calloc/realloc with counting
// versions, counts only on the thread that ticks, and runs thousands of ticks
// of real scenarios (real plugins, real CVODE, the recorder running, timeline
// events, expectations) after start-up.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "executive.hpp"
#include "support.hpp"

#include "support/alloc_counter.hpp"

using omniexec::test::g_allocations;
using omniexec::test::g_scratch_allocations;
using omniexec::test::t_counting;

namespace omniexec {
namespace {

long count_allocations_over_ticks(Executive& exec, int warmup, int ticks) {
  for (int i = 0; i < warmup; ++i) exec.tick();
  g_allocations = 0;
  t_counting = true;
  int done = 0;
  for (; done < ticks; ++done) {
    if (!exec.tick()) break;
  }
  t_counting = false;
  EXPECT_EQ(done, ticks) << "the run ended early";
  return g_allocations.load();
}

TEST(AllocationCounter, SeesAllocations) {
  // The counter itself works: an allocation on the counting thread counts.
  // The pointers escape through volatile globals so the compiler cannot
  // elide the new/delete pair.
  static int* volatile p = nullptr;
  static void* volatile q = nullptr;
  t_counting = true;
  p = new int(3);
  q = std::malloc(16);
  t_counting = false;
  delete p;
  std::free(q);
#if !defined(__SANITIZE_ADDRESS__)
  EXPECT_EQ(g_allocations.load(), 2);
#else
  EXPECT_GE(g_allocations.load(), 1);
#endif
  g_allocations = 0;
}

TEST(TickPath, ExamplePidScenarioDoesNotAllocate) {
  PluginLoader loader;
  // Real plugins: the msd plant on CVODE and the PID controller, with
  // timeline set, pulse and param events inside the counted window.
  Executive exec(load_scenario(test::source_path("scenarios/example_pid.yaml")), loader);
  const auto dir = test::temp_dir("alloc_pid");
  exec.start((dir / "log.csv").string());
  const long n = count_allocations_over_ticks(exec, 100, 9000);
  EXPECT_EQ(n, 0) << "allocations on the tick path over 9000 ticks";
  exec.run();
  const RunSummary r = exec.finish();
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(r.log_rows_dropped, 0u);
}

TEST(TickPath, OmniQuadHoverStepDoesNotAllocate) {
  // The vehicle stack: momentum observer, impedance controller, omni_static
  // allocator and the CVODE plant with its actuator models, through the
  // position/yaw step (t = 3 s) and the push pulse (t = 12..14 s); its
  // metrics include a settling_time.
  PluginLoader loader;
  Executive exec(load_scenario(test::source_path("scenarios/hover_step.yaml")), loader);
  const auto dir = test::temp_dir("alloc_hover");
  exec.start((dir / "log.csv").string());
  EXPECT_EQ(count_allocations_over_ticks(exec, 100, 19800), 0);
  exec.run();
  const RunSummary r = exec.finish();
  EXPECT_TRUE(r.ok) << r.error;
}

TEST(TickPath, OmniQuadWallPushDoesNotAllocate) {
  // The vehicle stack with the wall contact in the CVODE plant's right-hand
  // side: the flight to the wall, the touch (t = 6.94 s), the push (8 to
  // 20 s) and the back-off.
  PluginLoader loader;
  Executive exec(load_scenario(test::source_path("scenarios/wall_push.yaml")), loader);
  const auto dir = test::temp_dir("alloc_wall_push");
  exec.start((dir / "log.csv").string());
  EXPECT_EQ(count_allocations_over_ticks(exec, 100, 25800), 0);
  exec.run();
  const RunSummary r = exec.finish();
  EXPECT_TRUE(r.ok) << r.error;
}

// The Simbody plant: Simbody builds a temporary Vector in every realisation;
// the plant serves it from its scratch arena (omniexec/scratch.hpp), so the
// tick takes nothing from the heap, while the arena really is used.
void simbody_scenario_does_not_allocate(const char* scenario, int ticks) {
  PluginLoader loader;
  Executive exec(load_scenario(test::source_path(scenario), {"plant.plugin=simbody"}), loader);
  const auto dir = test::temp_dir("alloc_simbody");
  exec.start((dir / "log.csv").string());
  const long scratch0 = g_scratch_allocations;
  EXPECT_EQ(count_allocations_over_ticks(exec, 100, ticks), 0) << scenario << " on simbody";
  EXPECT_GE(g_scratch_allocations - scratch0, ticks) << "Simbody's temporaries, from the arena";
  exec.run();
  const RunSummary r = exec.finish();
  EXPECT_TRUE(r.ok) << r.error;
}

TEST(TickPath, SimbodyHoverStepDoesNotAllocate) {
  simbody_scenario_does_not_allocate("scenarios/hover_step.yaml", 19800);
}

TEST(TickPath, SimbodyWallPushDoesNotAllocate) {
  simbody_scenario_does_not_allocate("scenarios/wall_push.yaml", 25800);
}

TEST(TickPath, HapticSingleAxisLoopDoesNotAllocate) {
  // The closed haptic loop: the finger operator (reading the feedback
  // through a delayed input), rc_admittance, the vehicle stack, derived
  // columns, 36 metrics.
  PluginLoader loader;
  Executive exec(load_scenario(test::source_path("scenarios/single_axis.yaml"), {"duration=40"}), loader);
  const auto dir = test::temp_dir("alloc_single_axis");
  exec.start((dir / "log.csv").string());
  EXPECT_EQ(count_allocations_over_ticks(exec, 100, 39000), 0);
  exec.run();
  EXPECT_TRUE(exec.finish().error.empty());
}

TEST(TickPath, TestPluginScenarioWithEventsAndExpectationsDoesNotAllocate) {
  const auto dir = test::temp_dir("alloc_relay");
  const std::string path = test::write_file(dir / "s.yaml",
      "name: alloc\nduration: 20\nrate: 1000\n"
      "plant: {plugin: integrator, remap: {u: rate_cmd}}\n"
      "signals:\n  v: {type: scalar, init: {value: 1}}\n  ref: {type: reference}\n"
      "tasks:\n"
      "  a: {plugin: relay, params: {mass: 1}, remap: {in: v, out: rate_cmd, steps: sa}}\n"
      "  b: {plugin: relay, rate: 250, params: {mass: 1}, remap: {in: rate_cmd, out: y, steps: sb}}\n"
      "timeline:\n"
      "  - {at: 1, set: {v.value: 2, ref.q_WB: {rpy: [0, 0, 0.5]}}}\n"
      "  - {at: 2, for: 1, set: {ref.p_WB: [1, 2, 3]}}\n"
      "  - {at: 4, param: {task: a, name: offset, value: 3}}\n"
      "  - {at: 6, swap: {task: a, plugin: relay, params: {mass: 1, gain: 2}}}\n"
      "expect:\n  - {metric: 'abs(y.value) + norm(ref.p_WB) + yaw(ref.q_WB)', stat: max, below: 1e9}\n"
      "metrics:\n  - {metric: 'sqrt(x.value * x.value)', stat: rms}\n"
      "  - {metric: 'x.value - 40', stat: settling_time, band: 5, window: [1, 20]}\n");
  PluginLoader loader;
  Executive exec(load_scenario(path), loader);
  exec.start((dir / "log.csv").string());
  EXPECT_EQ(count_allocations_over_ticks(exec, 10, 19000), 0);
  exec.run();
  EXPECT_TRUE(exec.finish().ok);
}

TEST(TickPath, RealtimeRunLoopDoesNotAllocate) {
  // The paced loop itself (clock_nanosleep releases, wake-up and deadline
  // accounting, the recorder in drop mode) over one second of example_pid
  // at 1 kHz, counted from the first release to the last tick.
  PluginLoader loader;
  Executive exec(load_scenario(test::source_path("scenarios/example_pid.yaml"),
                               {"clock=realtime", "duration=1", "realtime.priority=10"}),
                 loader);
  const auto dir = test::temp_dir("alloc_realtime");
  exec.start((dir / "log.csv").string());
  g_allocations = 0;
  t_counting = true;
  exec.run();
  t_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  const RunSummary r = exec.finish();
  EXPECT_TRUE(r.paced);
  EXPECT_EQ(r.ticks, 1001);
  EXPECT_TRUE(r.error.empty()) << r.error;
}

}  // namespace
}  // namespace omniexec
