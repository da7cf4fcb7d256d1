// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// Supervisors and events through the real binary.
//
// The executive: with a supervisor task (category "supervisor"; here the
// test plugin watchdog) another task's non-finite output is contained (its
// last good outputs put back, the log never holds the NaN) and handed to the
// supervisor at its tick; the run then fails its automatic expectation
// no_contained_faults unless the scenario says expect_faults: true; the
// supervisor's own non-finite output still ends the run; events go to
// events.csv and summary.json in order, and those beyond the store are
// counted as dropped.
//
// The failsafe supervisor's scenarios: link loss (hold, land, disarm) on
// both plants, a broken controller (hold with the last good command, land,
// disarm), contact (the push limited), the transitions on stderr in a paced
// run.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "support.hpp"

namespace omniexec {
namespace {

namespace fs = std::filesystem;

std::string watched_relay(const std::string& watchdog_params = "{}", const std::string& extra = "") {
  return "name: supervised\nduration: 0.5\nrate: 1000\nseed: 7\n"
         "plant: {plugin: integrator, remap: {u: rate_cmd}}\n"
         "signals:\n  v: {type: scalar, init: {value: 1}}\n"
         "tasks:\n"
         "  a: {plugin: relay, params: {mass: 1, nan_at: 0.2}, remap: {in: v, out: rate_cmd, steps: sa}}\n"
         "  w: {plugin: watchdog, remap: {in: rate_cmd}, params: " + watchdog_params + "}\n"
         "record: {rate: 1000}\n" + extra;
}

// Column `name` of every row of a log.
std::vector<std::string> column(const std::string& log, const std::string& name) {
  const auto rows = test::lines(log);
  std::vector<std::string> header;
  std::stringstream hs(rows.at(0));
  for (std::string c; std::getline(hs, c, ',');) header.push_back(c.substr(0, c.find(' ')));
  const auto at = std::find(header.begin(), header.end(), name) - header.begin();
  std::vector<std::string> out;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    std::stringstream rs(rows[i]);
    std::string c;
    for (long j = 0; j <= at; ++j) std::getline(rs, c, ',');
    out.push_back(c);
  }
  return out;
}

TEST(Supervisor, AnotherTasksNonFiniteOutputIsContainedAndHandedToIt) {
  const auto dir = test::temp_dir("supervisor_contained");
  const std::string s = test::write_file(dir / "s.yaml", watched_relay("{}", "expect_faults: true\n"));
  const auto r = test::run_cli({"run", s, "--out", (dir / "out").string(), "--no-plots"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const std::string log = test::read_file(dir / "out" / "log.csv");
  EXPECT_EQ(log.find("nan"), std::string::npos);  // the bus never held it
  const auto out = column(log, "rate_cmd.value");
  ASSERT_EQ(out.size(), 501u);
  EXPECT_EQ(out[199], "2");  // gain 1 * v 1 + offset 1
  EXPECT_EQ(out[200], "2");  // from 0.2 s: the last good value, put back
  EXPECT_EQ(out[500], "2");
  // The watchdog runs after the relay: told at the same tick, every tick.
  const auto faults = column(log, "faults.value");
  EXPECT_EQ(faults[199], "0");
  EXPECT_EQ(faults[200], "1");
  EXPECT_EQ(faults[500], "301");
  EXPECT_EQ(column(log, "last_fault_tick.value")[500], "500");
  // events.csv: the fault once (at its first tick), then each fault_seen.
  const auto ev = test::lines(test::read_file(dir / "out" / "events.csv"));
  ASSERT_EQ(ev.size(), 1u + 1u + 301u);
  EXPECT_EQ(ev[0], "tick,t,source,kind,from,to,reason,value,code");
  EXPECT_EQ(ev[1], "200,0.2,a,output,finite,non_finite,rate_cmd,nan,0");
  EXPECT_EQ(ev[2], "200,0.2,w,fault_seen,a,rate_cmd,,nan,0");
  EXPECT_EQ(ev[302], "500,0.5,w,fault_seen,a,rate_cmd,,nan,0");
  const YAML::Node j = YAML::LoadFile((dir / "out" / "summary.json").string());
  EXPECT_TRUE(j["ok"].as<bool>());
  EXPECT_EQ(j["supervisor"]["contained_faults"].as<int>(), 301);
  EXPECT_EQ(j["supervisor"]["first_contained_fault"].as<std::string>(),
            "task a (plugin relay) wrote rate_cmd.value = nan at t = 0.2 s");
  EXPECT_EQ(j["events"]["count"].as<int>(), 302);
  EXPECT_EQ(j["events"]["dropped"].as<int>(), 0);
  EXPECT_EQ(j["events"]["counts"]["a output finite -> non_finite"].as<int>(), 1);
  EXPECT_EQ(j["events"]["counts"]["w fault_seen a -> rate_cmd"].as<int>(), 301);
  EXPECT_EQ(j["events"]["first"].size(), 64u);
  EXPECT_EQ(j["events"]["first"][0]["tick"].as<int>(), 200);
  // Containing, telling the supervisor and recording events happen on the
  // tick: without an allocation.
  EXPECT_EQ(j["tick_allocations"]["heap"].as<int>(), 0);
}

TEST(Supervisor, AContainedFaultFailsARunThatDoesNotExpectOne) {
  const auto dir = test::temp_dir("supervisor_unexpected");
  const std::string s = test::write_file(dir / "s.yaml", watched_relay());
  const auto r = test::run_cli({"run", s, "--out", (dir / "out").string(), "--no-plots"});
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("supervised: FAILED"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[FAIL] no_contained_faults"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("first: task a (plugin relay) wrote rate_cmd.value = nan at t = 0.2 s"), std::string::npos)
      << r.out;
  const YAML::Node j = YAML::LoadFile((dir / "out" / "summary.json").string());
  EXPECT_FALSE(j["ok"].as<bool>());
  EXPECT_TRUE(j["error"].IsNull());  // the run itself completed
  EXPECT_EQ(j["ticks"].as<int>(), 501);
  bool listed = false;
  for (const auto& e : j["expectations"]) {
    if (e["name"].as<std::string>() == "no_contained_faults") {
      listed = true;
      EXPECT_FALSE(e["pass"].as<bool>());
      EXPECT_EQ(e["measured"].as<int>(), 301);
    }
  }
  EXPECT_TRUE(listed);
  // Without a supervisor the same fault ends the run at its tick (faults_test).
}

TEST(Supervisor, ItsOwnNonFiniteOutputStillEndsTheRun) {
  const auto dir = test::temp_dir("supervisor_own_nan");
  const std::string s = test::write_file(dir / "s.yaml", watched_relay("{nan_at: 0.1}", "expect_faults: true\n"));
  const auto r = test::run_cli({"run", s, "--out", (dir / "out").string(), "--no-plots"});
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("non-finite output at t = 0.1 s: task w (plugin watchdog) wrote faults.value = nan"),
            std::string::npos) << r.err;
  const YAML::Node j = YAML::LoadFile((dir / "out" / "summary.json").string());
  EXPECT_EQ(j["ticks"].as<int>(), 101);
}

TEST(Supervisor, EventsBeyondTheStoreAreCountedAsDropped) {
  const auto dir = test::temp_dir("supervisor_dropped");
  // 10 events per step for 501 steps: 5010 against a store of 4096.
  const std::string s = test::write_file(
      dir / "s.yaml", "name: chatty\nduration: 0.5\nrate: 1000\nplant: {plugin: integrator}\n"
                      "tasks:\n  w: {plugin: watchdog, params: {events_per_step: 10}}\n");
  const auto r = test::run_cli({"run", s, "--out", (dir / "out").string(), "--no-plots"});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("events: 4096, 914 dropped"), std::string::npos) << r.out;
  const auto ev = test::lines(test::read_file(dir / "out" / "events.csv"));
  EXPECT_EQ(ev.size(), 4097u);
  EXPECT_EQ(ev.back(), "409,0.409,w,tick,,,,409,0");
  const YAML::Node j = YAML::LoadFile((dir / "out" / "summary.json").string());
  EXPECT_EQ(j["events"]["count"].as<int>(), 4096);
  EXPECT_EQ(j["events"]["dropped"].as<int>(), 914);
}

// ---- the failsafe supervisor's scenarios

TEST(FailsafeScenarios, LinkLossHoldsThenLandsThenDisarms) {
  std::vector<std::string> plants{"cvode"};
#if defined(OMNIEXEC_HAVE_SIMBODY)
  plants.push_back("simbody");
#endif
  for (const auto& plant : plants) {
    SCOPED_TRACE(plant);
    const test::ScenarioRun x = test::run_scenario("scenarios/failsafe_link_loss.yaml", "failsafe_link_" + plant, {"--set", "plant.plugin=" + plant});
    ASSERT_EQ(x.r.code, 0) << x.r.out << x.r.err;
    ASSERT_EQ(x.events.size(), 4u);
    // The link is lost at 6 s: 50 invalid steps later (link_timeout) hold,
    // 2 s later (hold_time) land, then disarm on the ground.
    EXPECT_EQ(x.events[1], "6049,6.049,supervisor,mode,free,hold,link_lost,0.05,2");
    EXPECT_EQ(x.events[2], "8049,8.049,supervisor,mode,hold,land,hold_timeout,2,3");
    EXPECT_EQ(x.events[3].substr(x.events[3].find(",supervisor")), ",supervisor,mode,land,disarm,touchdown," +
              x.events[3].substr(x.events[3].find("touchdown,") + 10));
    EXPECT_EQ(x.summary["events"]["counts"]["supervisor mode free -> hold"].as<int>(), 1);
    EXPECT_EQ(x.summary["events"]["counts"]["supervisor mode land -> disarm"].as<int>(), 1);
  }
  // The expectation that it ends disarmed can fail: a hold that never times out.
  const test::ScenarioRun y = test::run_scenario("scenarios/failsafe_link_loss.yaml", "failsafe_link_nohold", {"--set",
                    "tasks.supervisor.params.hold_time=60"});
  EXPECT_EQ(y.r.code, 1);
  EXPECT_NE(y.r.out.find("[FAIL] landed_and_disarmed"), std::string::npos) << y.r.out;
}

TEST(FailsafeScenarios, ABrokenControllerIsContainedHeldThenLanded) {
  const test::ScenarioRun x = test::run_scenario("tests/scenarios/failsafe_nan.yaml", "failsafe_nan");
  ASSERT_EQ(x.r.code, 0) << x.r.out << x.r.err;
  EXPECT_EQ(test::read_file(x.out / "log.csv").find("nan"), std::string::npos);
  ASSERT_EQ(x.events.size(), 5u);
  EXPECT_EQ(x.events[1], "5000,5,broken,output,finite,non_finite,wrench_request,nan,0");
  EXPECT_EQ(x.events[2], "5000,5,supervisor,mode,free,hold,fault,nan,2");
  EXPECT_EQ(x.events[3], "6000,6,supervisor,mode,hold,land,hold_timeout,1,3");
  EXPECT_NE(x.events[4].find(",supervisor,mode,land,disarm,touchdown,"), std::string::npos) << x.events[4];
  EXPECT_EQ(x.summary["supervisor"]["contained_faults"].as<int>(), 7001);
  EXPECT_EQ(x.summary["tick_allocations"]["heap"].as<int>(), 0);
  // The same run not declaring the fault expected fails on it.
  const test::ScenarioRun y = test::run_scenario("tests/scenarios/failsafe_nan.yaml", "failsafe_nan_unexpected", {"--set", "expect_faults=false"});
  EXPECT_EQ(y.r.code, 1);
  EXPECT_NE(y.r.out.find("[FAIL] no_contained_faults"), std::string::npos) << y.r.out;
}

TEST(FailsafeScenarios, ContactLimitsThePushAndReleases) {
  const test::ScenarioRun x = test::run_scenario("scenarios/failsafe_contact.yaml", "failsafe_contact");
  ASSERT_EQ(x.r.code, 0) << x.r.out << x.r.err;
  ASSERT_EQ(x.events.size(), 3u);
  EXPECT_NE(x.events[1].find(",supervisor,mode,free,contact,contact,"), std::string::npos) << x.events[1];
  EXPECT_NE(x.events[2].find(",supervisor,mode,contact,free,released,"), std::string::npos) << x.events[2];
  // Without the limit the push is what the reference asks: 11 N.
  const test::ScenarioRun y = test::run_scenario("scenarios/failsafe_contact.yaml", "failsafe_contact_unlimited",
                    {"--set", "tasks.supervisor.params.force_limit=100"});
  EXPECT_EQ(y.r.code, 1);
  EXPECT_NE(y.r.out.find("[FAIL] push_limited"), std::string::npos) << y.r.out;
}

// hover_step with the servos 4x slower (on the plant and in the
// allocator's model) and omni_prio: alone it holds the attitude but drifts
// off (left_the_area); with the supervisor, persistent saturation holds the
// pose at 3.3 s, the hold times out into a landing and it disarms on the
// ground. The supervisor reads the allocator's outputs one tick late
// (allocator -> supervisor -> allocator needs one delay).
TEST(FailsafeScenarios, PersistentSaturationHoldsThenLandsWhereTheAllocatorAloneLosesTheVehicle) {
  const std::vector<std::string> slow = {
      "--set", "tasks.allocator.plugin=omni_prio", "--set", "tasks.allocator.params.k_yaw=0",
      "--set", "plant.params.servo_dead_time=0.02", "--set", "plant.params.servo_rate_limit=1.625",
      "--set", "plant.params.servo_time_constant=0.12", "--set", "tasks.allocator.params.servo_dead_time=0.02",
      "--set", "tasks.allocator.params.servo_rate_limit=1.625", "--set", "tasks.allocator.params.servo_time_constant=0.12",
      "--set", "expect=[]",
      "--set", "stop_if=[{name: flipped, when: 'abs(roll(state_true.q_WB)) > 1.2 || abs(pitch(state_true.q_WB)) > 1.2'}, "
               "{name: left_the_area, when: 'norm(state_true.p_WB) > 20'}, "
               "{name: hard_landing, when: 'ground_clearance.value < 0.01 && state_true.v_WB_W.z < -1.5'}]"};
  const test::ScenarioRun alone = test::run_scenario("scenarios/hover_step.yaml", "failsafe_saturation_alone", slow);
  EXPECT_EQ(alone.r.code, 1);
  EXPECT_EQ(alone.summary["stopped_by"]["name"].as<std::string>(), "left_the_area");
  std::vector<std::string> supervised = slow;
  for (const char* a : {"--set", "tasks.supervisor={plugin: failsafe, delayed: [allocation_status, unallocated]}",
                        "--set", "tasks.controller.remap={reference: reference_cmd, wrench_cmd: wrench_request}",
                        "--set", "tasks.controller.delayed=[reference]"}) {
    supervised.push_back(a);
  }
  const test::ScenarioRun x = test::run_scenario("scenarios/hover_step.yaml", "failsafe_saturation", supervised);
  ASSERT_EQ(x.r.code, 0) << x.r.out << x.r.err;
  ASSERT_EQ(x.events.size(), 4u);
  // Saturated on 300 consecutive steps (saturation_time 0.3 s) from the step at 3 s.
  EXPECT_EQ(x.events[1], "3301,3.301,supervisor,mode,free,hold,saturation,300,2");
  EXPECT_EQ(x.events[2], "6301,6.301,supervisor,mode,hold,land,hold_timeout,3,3");
  EXPECT_NE(x.events[3].find(",supervisor,mode,land,disarm,touchdown,"), std::string::npos) << x.events[3];
}

TEST(FailsafeScenarios, APacedRunPrintsTheTransitionsOnStderr) {
  // 12 s of flight at 8x real time.
  const test::ScenarioRun x = test::run_scenario("scenarios/failsafe_link_loss.yaml", "failsafe_paced",
                    {"--set", "clock=scaled", "--set", "realtime.scale=8",
                     "--set", "expect=[]"});
  ASSERT_EQ(x.r.code, 0) << x.r.out << x.r.err;
  const auto hold = x.r.err.find("omniexec: t = 6.049 s: supervisor mode free -> hold (link_lost, 0.05)");
  const auto land = x.r.err.find("omniexec: t = 8.049 s: supervisor mode hold -> land (hold_timeout, 2)");
  const auto disarm = x.r.err.find("supervisor mode land -> disarm (touchdown, ");
  EXPECT_NE(hold, std::string::npos) << x.r.err;
  EXPECT_NE(land, std::string::npos) << x.r.err;
  EXPECT_NE(disarm, std::string::npos) << x.r.err;
  EXPECT_LT(hold, land);
  EXPECT_LT(land, disarm);
  // The same events as in simulated time (the run is the same, only paced).
  EXPECT_EQ(x.events[1], "6049,6.049,supervisor,mode,free,hold,link_lost,0.05,2");
}

TEST(FailsafeScenarios, EventsAreDeterministic) {
  const test::ScenarioRun a = test::run_scenario("scenarios/failsafe_link_loss.yaml", "failsafe_det_a");
  const test::ScenarioRun b = test::run_scenario("scenarios/failsafe_link_loss.yaml", "failsafe_det_b");
  EXPECT_EQ(a.events, b.events);
  test::expect_deterministic(test::source_path("scenarios/failsafe_contact.yaml"), {"--no-plots"},
                             "failsafe_determinism");
}

}  // namespace
}  // namespace omniexec
