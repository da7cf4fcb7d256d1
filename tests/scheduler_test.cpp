// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The scheduler: dataflow order, ties by name, rates and holds, and every
// wiring refusal, with the real loader and the test plugins.
#include <gtest/gtest.h>

#include <cmath>

#include "executive.hpp"
#include "support.hpp"

namespace omniexec {
namespace {

// A scenario around the test plugins; `tasks` and `extra` are YAML text.
std::string scenario_text(const std::string& tasks, const std::string& extra = "",
                          const std::string& rate = "1000") {
  return "name: sched\nduration: 0.01\nrate: " + rate +
         "\nplant:\n  plugin: integrator\n  remap: {u: rate_cmd}\n"
         "signals:\n  seed_value: {type: scalar, init: {value: 10}}\n" +
         extra + "tasks:\n" + tasks;
}

std::string write_scenario(const std::string& name, const std::string& text) {
  return test::write_file(test::temp_dir("scheduler") / (name + ".yaml"), text);
}

std::unique_ptr<Executive> build(const std::string& name, const std::string& text) {
  static PluginLoader loader;
  return std::make_unique<Executive>(load_scenario(write_scenario(name, text)), loader);
}

std::string build_error(const std::string& name, const std::string& text) {
  try {
    build(name, text);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string with_mass(const std::string& params = "") {
  return "    params: {mass: 1" + params + "}\n";
}

TEST(Scheduler, DataflowOrderProducerBeforeConsumerTiesByName) {
  // c feeds b feeds a; d and e are independent. Expected: c, b, a (the
  // chain), then d, e: among ready tasks the smallest name runs first.
  const std::string tasks =
      "  a:\n    plugin: relay\n    remap: {in: b_out, out: a_out, steps: a_steps}\n" + with_mass() +
      "  b:\n    plugin: relay\n    remap: {in: rate_cmd, out: b_out, steps: b_steps}\n" + with_mass() +
      "  c:\n    plugin: relay\n    remap: {in: seed_value, out: rate_cmd, steps: c_steps}\n" + with_mass() +
      "  e:\n    plugin: source\n    remap: {out: e_out}\n"
      "  d:\n    plugin: source\n    remap: {out: d_out}\n";
  const std::string text = scenario_text(tasks);
  auto exec = build("order", text);
  EXPECT_EQ(exec->task_order(), (std::vector<std::string>{"c", "b", "a", "d", "e"}));
}

TEST(Scheduler, ConsumerSeesFreshOutputWithinTheTick) {
  const std::string tasks =
      "  first:\n    plugin: relay\n    remap: {in: seed_value, out: rate_cmd, steps: s1}\n" + with_mass() +
      "  second:\n    plugin: relay\n    remap: {in: rate_cmd, out: y, steps: s2}\n" + with_mass();
  auto exec = build("fresh", scenario_text(tasks));
  exec->start("");
  ASSERT_TRUE(exec->tick());
  // first: 10 + 1 = 11; second: 11 + 1 = 12, in the same tick.
  EXPECT_DOUBLE_EQ(exec->signal_data("rate_cmd")[0], 11.0);
  EXPECT_DOUBLE_EQ(exec->signal_data("y")[0], 12.0);
}

TEST(Scheduler, LowerRateRunsEveryNthTickAndHoldsItsOutput) {
  const std::string tasks =
      "  fast:\n    plugin: source\n    remap: {out: rate_cmd}\n"
      "  slow:\n    plugin: source\n    rate: 250\n    remap: {out: slow_out}\n";
  auto exec = build("rates", scenario_text(tasks));
  exec->start("");
  std::vector<double> slow_seen;
  for (int k = 0; k < 9; ++k) {
    exec->tick();
    slow_seen.push_back(exec->signal_data("slow_out")[0]);
    EXPECT_DOUBLE_EQ(exec->signal_data("rate_cmd")[0], k);
  }
  // 250 Hz of 1 kHz: steps at ticks 0, 4, 8; held in between.
  EXPECT_EQ(slow_seen, (std::vector<double>{0, 0, 0, 0, 4, 4, 4, 4, 8}));
}

TEST(Scheduler, RunsExactlyDurationTimesRatePlusOneTicks) {
  auto exec = build("count", scenario_text("  src:\n    plugin: source\n    remap: {out: rate_cmd}\n"));
  exec->start("");
  exec->run();
  const RunSummary r = exec->finish();
  EXPECT_EQ(r.ticks, 11);  // t = 0, 1 ms, ..., 10 ms
  EXPECT_DOUBLE_EQ(r.sim_time_s, 0.01);
  ASSERT_EQ(r.timing.size(), 3u);
  EXPECT_EQ(r.timing[0].name, "src");
  EXPECT_EQ(r.timing[0].histogram.count(), 11);
  EXPECT_EQ(r.timing[1].name, "plant");
  EXPECT_EQ(r.timing[1].histogram.count(), 10);  // no advance after the final tick
  // x' = u where u = tick index held for 1 ms: x = sum_{k<10} k * 1e-3 = 0.045.
  EXPECT_NEAR(exec->signal_data("x")[0], 0.045, 1e-12);
}

// A tick observer that is backlogged on every other poll: in simulated time
// run() asks before each tick and waits while it says so; a paced clock
// never asks (it does not wait for anyone).
struct SlowObserver final : TickObserver {
  int ticks = 0;
  mutable int polls = 0;
  void on_tick(const TickInfo&) noexcept override { ++ticks; }
  bool backlogged() const noexcept override { return ++polls % 2 == 1; }
};

TEST(Scheduler, SimulatedTimeWaitsForABackloggedObserverPacedTimeDoesNot) {
  const std::string tasks = "  src:\n    plugin: source\n    remap: {out: rate_cmd}\n";
  auto run_with = [&](const std::string& name, const std::string& extra) {
    auto exec = build(name, scenario_text(tasks, extra));
    SlowObserver obs;
    exec->set_tick_observer(&obs);
    exec->start("");
    exec->run();
    exec->set_tick_observer(nullptr);
    EXPECT_EQ(exec->finish().ticks, 11) << name;
    EXPECT_EQ(obs.ticks, 11) << name;
    return obs.polls;
  };
  EXPECT_EQ(run_with("observer_sim", ""), 22);  // each tick: backlogged (wait), then free
  EXPECT_EQ(run_with("observer_paced", "clock: scaled\nrealtime: {scale: 10, lock_memory: false}\n"), 0);
}

TEST(Scheduler, RefusesRateThatDoesNotDivideBaseRate) {
  const std::string err = build_error(
      "badrate", scenario_text("  slow:\n    plugin: source\n    rate: 300\n    remap: {out: rate_cmd}\n"));
  EXPECT_NE(err.find("badrate.yaml:"), std::string::npos) << err;
  EXPECT_NE(err.find("tasks.slow.rate"), std::string::npos) << err;
  EXPECT_NE(err.find("300 Hz does not divide the base rate 1000 Hz"), std::string::npos) << err;
}

// A rate whose divisor would not fit an int64 (base / 1e-300 = 1e303: the
// conversion was undefined behaviour, found by fuzz_scenario) or is below
// base / 2^53 is refused as any other rate that does not divide the base.
TEST(Scheduler, RefusesRateTooSmallForADivisor) {
  for (const char* rate : {"1e-300", "1e-13", "0", "-5"}) {
    const std::string err = build_error(
        "tinyrate", scenario_text(std::string("  slow:\n    plugin: source\n    rate: ") + rate +
                                  "\n    remap: {out: rate_cmd}\n"));
    EXPECT_NE(err.find("tasks.slow.rate"), std::string::npos) << rate << ": " << err;
  }
  EXPECT_EQ(rate_divisor(1000, 1e-300), 0);
  EXPECT_EQ(rate_divisor(1000, 1000.0 / 9007199254740992.0), 9007199254740992);  // 2^53 periods
  EXPECT_EQ(rate_divisor(1000, 1000.0 / 18014398509481984.0), 0);               // 2^54
  EXPECT_EQ(rate_divisor(1000, std::nan("")), 0);
  EXPECT_EQ(rate_divisor(1000, 2000), 0);
  EXPECT_EQ(rate_divisor(1000, 250), 4);
}

TEST(Scheduler, RefusesCycleNamingTasksAndSignals) {
  const std::string tasks =
      "  a:\n    plugin: relay\n    remap: {in: b_out, out: rate_cmd, steps: sa}\n" + with_mass() +
      "  b:\n    plugin: relay\n    remap: {in: rate_cmd, out: b_out, steps: sb}\n" + with_mass();
  const std::string err = build_error("cycle", scenario_text(tasks));
  EXPECT_NE(err.find("wiring cycle"), std::string::npos) << err;
  EXPECT_NE(err.find("a -> b (signal rate_cmd)"), std::string::npos) << err;
  EXPECT_NE(err.find("b -> a (signal b_out)"), std::string::npos) << err;
}

TEST(Scheduler, DelayedInputClosesALoopWithAOneTickDelay) {
  // The cycle of RefusesCycleNamingTasksAndSignals, closed by a unit delay on
  // a's input: a reads b's output of the previous tick.
  const std::string tasks =
      "  a:\n    plugin: relay\n    delayed: [in]\n    remap: {in: b_out, out: rate_cmd, steps: sa}\n" + with_mass() +
      "  b:\n    plugin: relay\n    remap: {in: rate_cmd, out: b_out, steps: sb}\n" + with_mass();
  auto exec = build("delayed", scenario_text(tasks));
  EXPECT_EQ(exec->task_order(), (std::vector<std::string>{"a", "b"}));
  exec->start("");
  std::vector<double> a_out, b_out;
  for (int k = 0; k < 4; ++k) {
    exec->tick();
    a_out.push_back(exec->signal_data("rate_cmd")[0]);
    b_out.push_back(exec->signal_data("b_out")[0]);
  }
  // tick 0: a reads 0 -> 1, b -> 2; tick 1: a reads 2 -> 3, b -> 4; ...
  EXPECT_EQ(a_out, (std::vector<double>{1, 3, 5, 7}));
  EXPECT_EQ(b_out, (std::vector<double>{2, 4, 6, 8}));
  const std::string err = build_error("delayed_bad", scenario_text(
      "  a:\n    plugin: relay\n    delayed: [nope]\n    remap: {in: seed_value, out: rate_cmd}\n" + with_mass()));
  EXPECT_NE(err.find("tasks.a.delayed[0]: plugin relay has no input port 'nope'"), std::string::npos) << err;
}

TEST(Scheduler, SwapExchangesThePluginAtItsTick) {
  // a: relay with gain 1 until 3 ms, then a second relay instance, gain 3.
  const std::string tasks =
      "  a:\n    plugin: relay\n    remap: {in: seed_value, out: rate_cmd, steps: sa}\n" + with_mass();
  auto exec = build("swap", scenario_text(tasks) +
      "timeline:\n  - {at: 0.003, swap: {task: a, plugin: relay, params: {mass: 1, gain: 3}}}\n");
  EXPECT_TRUE(exec->swap_refusals().empty());
  exec->start("");
  std::vector<double> out, steps;
  for (int k = 0; k < 6; ++k) {
    exec->tick();
    out.push_back(exec->signal_data("rate_cmd")[0]);
    steps.push_back(exec->signal_data("sa")[0]);
  }
  // gain 1: 10 + 1 = 11; from tick 3, gain 3: 31. The relay counts steps by
  // incrementing the signal it writes, so the count carries on across the
  // swap: both instances write the same signal storage.
  EXPECT_EQ(out, (std::vector<double>{11, 11, 11, 31, 31, 31}));
  EXPECT_EQ(steps, (std::vector<double>{1, 2, 3, 4, 5, 6}));
  const RunSummary r = exec->finish();
  ASSERT_EQ(r.swaps.size(), 1u);
  EXPECT_TRUE(r.swaps[0].done);
  EXPECT_EQ(r.timing[0].plugin, "relay>relay");
}

TEST(Scheduler, SwapToAPluginThatFailsToConfigureIsRefusedAndTheOldKeepsRunning) {
  const std::string tasks =
      "  a:\n    plugin: relay\n    remap: {in: seed_value, out: rate_cmd, steps: sa}\n" + with_mass();
  auto exec = build("swap_fail", scenario_text(tasks) +
      "timeline:\n  - {at: 0.003, swap: {task: a, plugin: relay, params: {mass: 1, fail_configure: true}}}\n");
  ASSERT_EQ(exec->swap_refusals().size(), 1u);
  EXPECT_NE(exec->swap_refusals()[0].find("timeline[0].swap: swap of task 'a' to relay refused, the task keeps "
                                          "its plugin: plugin relay refused its configuration: relay refuses"),
            std::string::npos) << exec->swap_refusals()[0];
  exec->start("");
  for (int k = 0; k < 6; ++k) exec->tick();
  EXPECT_DOUBLE_EQ(exec->signal_data("rate_cmd")[0], 11.0);
  EXPECT_DOUBLE_EQ(exec->signal_data("sa")[0], 6.0);  // the old plugin stepped every tick
  const RunSummary r = exec->finish();
  EXPECT_FALSE(r.swaps[0].done);
  // Outputs that differ are a scenario error, at load.
  const std::string err = build_error("swap_ports", scenario_text(tasks) +
      "timeline:\n  - {at: 0.003, swap: {task: a, plugin: source}}\n");
  EXPECT_NE(err.find("timeline[0].swap.plugin: plugin 'source' cannot replace task 'a' (plugin relay): its output ports differ"),
            std::string::npos) << err;
}

TEST(Scheduler, RefusesInputWithoutProducer) {
  const std::string err = build_error(
      "noprod", scenario_text("  a:\n    plugin: relay\n    remap: {in: nowhere, out: rate_cmd}\n" + with_mass()));
  EXPECT_NE(err.find("task a (plugin relay) input 'in' reads signal 'nowhere', which has no producer"),
            std::string::npos) << err;
  EXPECT_NE(err.find("tasks.a"), std::string::npos) << err;
}

TEST(Scheduler, RefusesTwoProducersOfOneSignal) {
  const std::string tasks =
      "  a:\n    plugin: source\n    remap: {out: rate_cmd}\n"
      "  b:\n    plugin: source\n    remap: {out: rate_cmd}\n";
  const std::string err = build_error("twoprod", scenario_text(tasks));
  EXPECT_NE(err.find("signal 'rate_cmd' has two producers: task a (port out) and task b (port out)"),
            std::string::npos) << err;
}

TEST(Scheduler, RefusesTypeMismatch) {
  // The relay's input is a scalar; feed it the reference (a Reference).
  const std::string err = build_error(
      "type", scenario_text("  a:\n    plugin: relay\n    remap: {in: ref, out: rate_cmd}\n" + with_mass(),
                            "  ref: {type: reference}\n"));
  EXPECT_NE(err.find("input 'in' expects type scalar but signal 'ref' from scenario is type reference"),
            std::string::npos) << err;
}

TEST(Scheduler, RefusesRemapOfUnknownPort) {
  const std::string err = build_error(
      "remap", scenario_text("  a:\n    plugin: source\n    remap: {out: rate_cmd, nope: x}\n"));
  EXPECT_NE(err.find("tasks.a.remap.nope: plugin source has no port 'nope'"), std::string::npos) << err;
}

TEST(Scheduler, RefusesTaskPluginAsPlantAndViceVersa) {
  std::string text = scenario_text("  a:\n    plugin: integrator\n");
  std::string err = build_error("kind", text);
  EXPECT_NE(err.find("plugin 'integrator' is a plant plugin; tasks need task plugins"), std::string::npos) << err;
  text = scenario_text("  a:\n    plugin: source\n    remap: {out: rate_cmd}\n");
  text.replace(text.find("plugin: integrator"), 18, "plugin: source");
  err = build_error("kind2", text);
  EXPECT_NE(err.find("the plant needs a plant plugin"), std::string::npos) << err;
}

TEST(Scheduler, OptionalInputMayStayUnconnectedAndReadsZero) {
  auto exec = build("optional", scenario_text(
      "  a:\n    plugin: relay\n    remap: {in: seed_value, out: rate_cmd}\n" + with_mass()));
  exec->start("");
  exec->tick();
  EXPECT_DOUBLE_EQ(exec->signal_data("rate_cmd")[0], 11.0);  // aux unconnected reads 0
}

TEST(Scheduler, TimelineSetPulseAndParamEvents) {
  const std::string extra = "timeline:\n"
                            "  - {at: 0.002, set: {seed_value.value: 20}}\n"
                            "  - {at: 0.004, for: 0.002, set: {seed_value.value: 30}}\n"
                            "  - {at: 0.005, param: {task: a, name: offset, value: 5}}\n";
  auto exec = build("timeline", scenario_text(
      "  a:\n    plugin: relay\n    remap: {in: seed_value, out: rate_cmd}\n" + with_mass(), "") + extra);
  exec->start("");
  std::vector<double> out;
  for (int k = 0; k < 8; ++k) {
    exec->tick();
    out.push_back(exec->signal_data("rate_cmd")[0]);
  }
  // in: 10 10 20 20 30 30 20 20 (pulse restores 20 at 6 ms); offset 1, then 5 from 5 ms.
  EXPECT_EQ(out, (std::vector<double>{11, 11, 21, 21, 31, 35, 25, 25}));
}

TEST(Scheduler, RefusesParamEventOnNonTunableOrOutOfRange) {
  auto task = "  a:\n    plugin: relay\n    remap: {in: seed_value, out: rate_cmd}\n" + with_mass();
  std::string err = build_error("param1", scenario_text(task) +
      "timeline:\n  - {at: 0.002, param: {task: a, name: gain, value: 2}}\n");
  EXPECT_NE(err.find("timeline[0].param: parameter 'gain' of plugin relay is not tunable"), std::string::npos) << err;
  err = build_error("param2", scenario_text(task) +
      "timeline:\n  - {at: 0.002, param: {task: a, name: offset, value: 1000}}\n");
  EXPECT_NE(err.find("1000 is outside [-100, 100]"), std::string::npos) << err;
}

TEST(Scheduler, ConfigureFailureNamesTaskAndLocation) {
  const std::string err = build_error("cfgfail", scenario_text(
      "  a:\n    plugin: relay\n    remap: {in: seed_value, out: rate_cmd}\n    params: {mass: 1, fail_configure: true}\n"));
  EXPECT_NE(err.find("cfgfail.yaml:"), std::string::npos) << err;
  EXPECT_NE(err.find("tasks.a: plugin relay refused its configuration: relay refuses"), std::string::npos) << err;
}

}  // namespace
}  // namespace omniexec
