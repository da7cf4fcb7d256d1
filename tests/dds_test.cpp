// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The DDS bridge (core/dds) on loopback: a reader written straight against
// the Cyclone C API in this process receives every topic that the real
// omniexec binary (a child process) publishes from scenarios/hover_step.yaml;
// the run events arrive reliably; publishing changes no byte of log.csv; and
// the bridge's tick side does not allocate (counting pattern of alloc_test).
#include <dds/dds.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <map>
#include <thread>
#include <time.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <new>
#include <vector>

#include "dds_bridge.hpp"
#include "executive.hpp"
#include "omniexec_signals.h"
#include "support.hpp"
#include "support/dds_event_reader.hpp"
#include "support/dds_isolation.hpp"
#include "support/dds_sockets.hpp"

#include "support/alloc_counter.hpp"

using omniexec::test::g_allocations;
using omniexec::test::t_counting;

namespace omniexec {
namespace {

constexpr int kDomain = 41;  // not 0: keep clear of anything else on this host
constexpr double kTol = 1e-9;

// Every process in this test (and the child omniexec) uses loopback.xml.
void use_loopback() { test::use_isolated_loopback(); }

template <class Sample>
struct Reader {
  dds_entity_t reader = 0;
  Reader(dds_entity_t participant, const dds_topic_descriptor_t* desc, const char* name, bool reliable) {
    const dds_entity_t topic = dds_create_topic(participant, desc, name, nullptr, nullptr);
    EXPECT_GT(topic, 0) << name;
    dds_qos_t* q = dds_create_qos();
    if (reliable) {
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
    } else {
      dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
    }
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
    reader = dds_create_reader(participant, topic, q, nullptr);
    dds_delete_qos(q);
    EXPECT_GT(reader, 0) << name;
  }
  std::vector<Sample> take_all() {
    std::vector<Sample> out;
    Sample buf[64];
    void* ptrs[64];
    dds_sample_info_t info[64];
    for (int i = 0; i < 64; ++i) ptrs[i] = &buf[i];
    while (true) {
      const dds_return_t n = dds_take(reader, ptrs, info, 64, 64);
      if (n <= 0) break;
      for (int i = 0; i < n; ++i) {
        if (info[i].valid_data) out.push_back(buf[i]);
      }
    }
    return out;
  }
};

bool unit_quaternion(const double* q) {
  return std::abs(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] - 1.0) < 1e-6;
}

// Header words: ticks at the topic's decimation, t_k = k / 1000.
template <class S>
void expect_header(const std::vector<S>& v, std::int64_t divisor, const char* what) {
  for (const auto& s : v) {
    EXPECT_EQ(s.tick % divisor, 0) << what;
    EXPECT_NEAR(s.t, static_cast<double>(s.tick) / 1000.0, kTol) << what;
  }
}

TEST(DdsBridge, ReaderReceivesEveryTopicFromAnotherProcess) {
  use_loopback();
  const dds_entity_t pp = dds_create_participant(kDomain, nullptr, nullptr);
  ASSERT_GT(pp, 0);
  Reader<omniexec_dds_State> state(pp, &omniexec_dds_State_desc, "omniexec/state", false);
  Reader<omniexec_dds_Reference> ref(pp, &omniexec_dds_Reference_desc, "omniexec/reference", false);
  Reader<omniexec_dds_Wrench> wrench(pp, &omniexec_dds_Wrench_desc, "omniexec/wrench_est", false);
  Reader<omniexec_dds_ActuatorCommand> cmd(pp, &omniexec_dds_ActuatorCommand_desc, "omniexec/actuator_command", false);
  Reader<omniexec_dds_ActuatorState> act(pp, &omniexec_dds_ActuatorState_desc, "omniexec/actuator_state", false);
  Reader<omniexec_dds_Timing> timing(pp, &omniexec_dds_Timing_desc, "omniexec/timing", false);
  Reader<omniexec_dds_RunEvent> events(pp, &omniexec_dds_RunEvent_desc, "omniexec/events", true);

  const auto out = test::temp_dir("dds_run");
  // state at 1 kHz, the others at their defaults' decimation chosen here.
  const auto r = test::run_cli({"run", test::source_path("scenarios/hover_step.yaml"), "--out", out.string(),
                                "--set", "dds.domain=" + std::to_string(kDomain), "--set",
                                "dds.wait_for_readers=1", "--set",
                                "dds.topics={state: {rate: 1000}, reference: {rate: 100}, "
                                "wrench_est: {rate: 100}, actuator_command: {signal: actuator_cmd, rate: 50}, "
                                "actuator_state: {rate: 50}, timing: {rate: 10}}"},
                               "dds");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(r.err.find("warning: dds"), std::string::npos) << r.err;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // let the last samples land

  const auto s = state.take_all();
  const auto rf = ref.take_all();
  const auto w = wrench.take_all();
  const auto c = cmd.take_all();
  const auto a = act.take_all();
  const auto tm = timing.take_all();
  const auto ev = events.take_all();
  std::printf("received: state %zu/20001, reference %zu/2001, wrench_est %zu/2001, actuator_command %zu/1001, "
              "actuator_state %zu/1001, timing %zu/201, events %zu/2\n",
              s.size(), rf.size(), w.size(), c.size(), a.size(), tm.size(), ev.size());
  // Best effort on loopback: every topic arrives; most samples do.
  for (std::size_t n : {s.size(), rf.size(), w.size(), c.size(), a.size(), tm.size()}) EXPECT_GT(n, 0u);
  EXPECT_GT(s.size(), 20001u / 2);
  EXPECT_LE(s.size(), 20001u);
  expect_header(s, 1, "state");
  expect_header(rf, 10, "reference");
  expect_header(w, 10, "wrench_est");
  expect_header(c, 20, "actuator_command");
  expect_header(a, 20, "actuator_state");
  expect_header(tm, 100, "timing");

  for (const auto& x : s) {
    EXPECT_TRUE(unit_quaternion(x.q_WB)) << "state tick " << x.tick;
    EXPECT_TRUE(std::isfinite(x.p_WB[0]) && std::isfinite(x.p_WB[1]) && std::isfinite(x.p_WB[2]));
    EXPECT_GT(x.p_WB[2], 0.5) << "state tick " << x.tick;  // flies between 1 and 1.5 m
  }
  // The final state sits at the step's target (1.0, 0.5, 1.5) m.
  const auto& last = s.back();
  if (last.tick == 20000) {
    EXPECT_NEAR(last.p_WB[0], 1.0, 0.01);
    EXPECT_NEAR(last.p_WB[1], 0.5, 0.01);
    EXPECT_NEAR(last.p_WB[2], 1.5, 0.01);
  }
  for (const auto& x : rf) {
    EXPECT_TRUE(unit_quaternion(x.q_WB));
    // Before t = 3 s the reference holds 1 m, after it the step's target.
    EXPECT_NEAR(x.p_WB[2], x.t < 3.0 ? 1.0 : 1.5, kTol) << "reference t " << x.t;
  }
  bool saw_push = false;
  for (const auto& x : w) {
    EXPECT_TRUE(x.frame == 0.0 || x.frame == 1.0);
    // The momentum observer sees the 5 N push during [12, 14) s.
    if (x.t > 13.0 && x.t < 14.0) saw_push = saw_push || std::hypot(x.f[0], x.f[1], x.f[2]) > 4.0;
  }
  EXPECT_TRUE(saw_push || w.size() < 1000) << "no 5 N push in wrench_est during [13, 14] s";
  for (const auto& x : c) {
    EXPECT_EQ(x.count, 4.0);
    for (int i = 0; i < 4; ++i) EXPECT_GT(x.omega[i], 0.0);
  }
  for (const auto& x : a) {
    EXPECT_EQ(x.count, 4.0);
    for (int i = 0; i < 4; ++i) EXPECT_GT(x.omega[i], 0.0);
  }
  for (const auto& x : tm) {
    if (x.tick > 0) {
      EXPECT_GT(x.tick_compute, 0.0);
    }
    EXPECT_LT(x.tick_compute, 1.0);
    EXPECT_EQ(x.wakeup_latency, 0.0);  // simulated time
    EXPECT_EQ(x.deadline_misses, 0.0);
  }

  // Events: reliable, transient-local: exactly start then stop (completed).
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].kind, omniexec_dds_kEventStart);
  EXPECT_EQ(ev[0].tick, 0);
  EXPECT_EQ(ev[1].kind, omniexec_dds_kEventStop);
  EXPECT_EQ(ev[1].tick, 20001);
  EXPECT_NEAR(ev[1].t, 20.0, kTol);
  EXPECT_EQ(ev[1].status, 0);
  EXPECT_LE(ev[0].wall_ns, ev[1].wall_ns);
  dds_delete(pp);
}

TEST(DdsBridge, PublishesSticksHapticFeedbackAndServoLag) {
  // The haptic loop of single_axis (simulated operator, rc_admittance) with
  // the servo_lag monitor added: sticks and haptic_feedback carry seq and a
  // source stamp, servo_lag the monitor's estimate.
  use_loopback();
  const int dom = kDomain + 4;
  const dds_entity_t pp = dds_create_participant(dom, nullptr, nullptr);
  ASSERT_GT(pp, 0);
  Reader<omniexec_dds_Sticks> sticks(pp, &omniexec_dds_Sticks_desc, "omniexec/sticks", false);
  Reader<omniexec_dds_HapticFeedback> fb(pp, &omniexec_dds_HapticFeedback_desc, "omniexec/haptic_feedback", false);
  Reader<omniexec_dds_ServoLag> lag(pp, &omniexec_dds_ServoLag_desc, "omniexec/servo_lag", false);
  Reader<omniexec_dds_RunEvent> events(pp, &omniexec_dds_RunEvent_desc, "omniexec/events", true);  // matched too
  timespec before{};
  clock_gettime(CLOCK_REALTIME, &before);
  const auto out = test::temp_dir("dds_haptic");
  const auto r = test::run_cli({"run", test::source_path("scenarios/single_axis.yaml"), "--out", out.string(), "-q",
                                "--no-plots", "--set", "duration=3", "--set", "expect=[]", "--set", "tables=[]", "--set",
                                "tasks.servo_monitor={plugin: servo_lag}", "--set",
                                "dds.domain=" + std::to_string(dom), "--set", "dds.wait_for_readers=1", "--set",
                                "dds.topics={sticks: {rate: 100}, haptic_feedback: {rate: 100}, "
                                "servo_lag: {rate: 50}}"},
                               "dds");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(r.err.find("warning: dds"), std::string::npos) << r.err;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto s = sticks.take_all();
  const auto f = fb.take_all();
  const auto l = lag.take_all();
  std::printf("received: sticks %zu/301, haptic_feedback %zu/301, servo_lag %zu/151\n", s.size(), f.size(), l.size());
  ASSERT_GT(s.size(), 301u / 2);
  ASSERT_GT(f.size(), 301u / 2);
  ASSERT_GT(l.size(), 151u / 2);
  expect_header(s, 10, "sticks");
  expect_header(f, 10, "haptic_feedback");
  expect_header(l, 20, "servo_lag");
  const long long t0 = static_cast<long long>(before.tv_sec) * 1'000'000'000 + before.tv_nsec;
  // seq: 1, 2, ... per writer (best effort may lose some: strictly increasing,
  // and seq - 1 = the sample's index = tick / 10 when none before it is lost).
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(s[i].valid, 1.0);
    EXPECT_LE(s[i].seq, static_cast<unsigned long long>(s[i].tick / 10 + 1));
    if (i > 0) {
      EXPECT_GT(s[i].seq, s[i - 1].seq);
      EXPECT_GE(s[i].stamp_ns, s[i - 1].stamp_ns);
    }
    EXPECT_GE(s[i].stamp_ns, t0);
    for (double v : s[i].left) EXPECT_TRUE(std::isfinite(v));
  }
  EXPECT_EQ(s.front().seq, static_cast<unsigned long long>(s.front().tick / 10 + 1));
  // The operator pushes the right stick (ry) forward from t = 0: it moves.
  EXPECT_GT(s.back().right[1], 0.05);
  for (std::size_t i = 1; i < f.size(); ++i) EXPECT_GT(f[i].seq, f[i - 1].seq);
  for (const auto& x : f) {
    for (double v : x.tau) EXPECT_LE(std::abs(v), 0.441 + 1e-12);
  }
  for (const auto& x : l) EXPECT_TRUE(x.count == 0.0 || x.count == 4.0) << x.count;
  dds_delete(pp);
}

// The saturation-aware allocator's unallocated wrench and per-actuator
// limits as topics: hover_step with omni_prio and k_yaw = 0.5 (the step at
// 3 s saturates it), both at the log's rate: every sample received equals
// the log's row of its tick, and the saturation shows.
TEST(DdsBridge, PublishesTheSupervisorsTransitionsAsRunEventsAndItsStatus) {
  // failsafe_link_loss: three mode changes, each a kEventTask on
  // omniexec/events (reliable) with its strings, between the start and
  // the stop events; supervisor_status as a topic, equal to the log.
  use_loopback();
  const int dom = kDomain + 14;
  const dds_entity_t pp = dds_create_participant(dom, nullptr, nullptr);
  ASSERT_GT(pp, 0);
  Reader<omniexec_dds_SupervisorStatus> st(pp, &omniexec_dds_SupervisorStatus_desc, "omniexec/supervisor_status",
                                           false);
  test::DdsEventReader events(dom);
  const auto out = test::temp_dir("dds_supervisor");
  const auto r = test::run_cli({"run", test::source_path("scenarios/failsafe_link_loss.yaml"), "--out", out.string(),
                                "-q", "--no-plots", "--set", "dds.domain=" + std::to_string(dom), "--set",
                                "dds.wait_for_readers=1", "--set",
                                "dds.topics={supervisor_status: {signal: supervisor_status, rate: 100}}"},
                               "dds");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  std::vector<omniexec_dds_RunEvent> ev;
  for (int i = 0; i < 100 && (ev.empty() || ev.back().kind != omniexec_dds_kEventStop); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    events.take(ev);
  }
  ASSERT_EQ(ev.size(), 5u);
  EXPECT_EQ(ev[0].kind, omniexec_dds_kEventStart);
  const char* what[] = {"mode free -> hold", "mode hold -> land", "mode land -> disarm"};
  const char* why[] = {"link_lost", "hold_timeout", "touchdown"};
  for (int i = 0; i < 3; ++i) {
    const auto& e = ev[static_cast<std::size_t>(1 + i)];
    EXPECT_EQ(e.kind, omniexec_dds_kEventTask);
    EXPECT_STREQ(e.source, "supervisor");
    EXPECT_STREQ(e.what, what[i]);
    EXPECT_STREQ(e.reason, why[i]);
    EXPECT_EQ(e.status, 2 + i);  // the new mode: hold, land, disarm
  }
  EXPECT_EQ(ev[1].tick, 6049);
  EXPECT_DOUBLE_EQ(ev[1].value, 0.05);
  EXPECT_EQ(ev[4].kind, omniexec_dds_kEventStop);
  const auto s = st.take_all();
  std::printf("received: supervisor_status %zu/1601\n", s.size());
  ASSERT_GT(s.size(), 1601u / 2);
  expect_header(s, 10, "supervisor_status");
  const test::TickLog log = test::read_tick_log(test::read_file(out / "log.csv"));
  for (const auto& x : s) {
    ASSERT_TRUE(log.rows.count(x.tick)) << x.tick;
    EXPECT_EQ(x.mode, log.at(x.tick, "supervisor_status.mode")) << x.tick;
    EXPECT_EQ(x.transitions, log.at(x.tick, "supervisor_status.transitions")) << x.tick;
  }
  dds_delete(pp);
}

TEST(DdsBridge, PublishesTheUnallocatedWrenchAndTheAllocationStatus) {
  use_loopback();
  const int dom = kDomain + 10;
  const dds_entity_t pp = dds_create_participant(dom, nullptr, nullptr);
  ASSERT_GT(pp, 0);
  Reader<omniexec_dds_Wrench> un(pp, &omniexec_dds_Wrench_desc, "omniexec/unallocated", false);
  Reader<omniexec_dds_AllocationStatus> st(pp, &omniexec_dds_AllocationStatus_desc, "omniexec/allocation_status",
                                           false);
  const auto out = test::temp_dir("dds_allocation");
  const auto r = test::run_cli({"run", test::source_path("scenarios/hover_step.yaml"), "--out", out.string(), "-q",
                                "--no-plots", "--set", "duration=5", "--set", "expect=[]", "--set",
                                "tasks.allocator.plugin=omni_prio", "--set", "tasks.allocator.params.k_yaw=0.5",
                                "--set", "dds.domain=" + std::to_string(dom), "--set", "dds.wait_for_readers=1",
                                "--set",
                                "dds.topics={unallocated: {signal: unallocated, rate: 100}, "
                                "allocation_status: {signal: allocation_status, rate: 100}}"},
                               "dds");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto u = un.take_all();
  const auto a = st.take_all();
  std::printf("received: unallocated %zu/501, allocation_status %zu/501\n", u.size(), a.size());
  ASSERT_GT(u.size(), 501u / 2);
  ASSERT_GT(a.size(), 501u / 2);
  expect_header(u, 10, "unallocated");
  expect_header(a, 10, "allocation_status");
  const test::TickLog log = test::read_tick_log(test::read_file(out / "log.csv"));
  bool saturated = false;
  for (const auto& x : a) {
    EXPECT_EQ(x.count, 4.0);
    EXPECT_TRUE(x.saturated == 0.0 || x.saturated == 1.0);
    saturated = saturated || x.saturated == 1.0;
    for (int i = 0; i < 4; ++i) {
      EXPECT_TRUE(std::abs(x.rotor_limit[i]) <= 1.0 && std::abs(x.tilt_limit[i]) <= 2.0);
    }
    ASSERT_TRUE(log.rows.count(x.tick)) << x.tick;
    EXPECT_EQ(x.saturated, log.at(x.tick, "allocation_status.saturated")) << x.tick;
  }
  EXPECT_TRUE(saturated);
  for (const auto& x : u) {
    EXPECT_EQ(x.frame, 1.0);
    ASSERT_TRUE(log.rows.count(x.tick)) << x.tick;
    EXPECT_DOUBLE_EQ(x.f[0], log.at(x.tick, "unallocated.f.x")) << x.tick;
    EXPECT_DOUBLE_EQ(x.tau[2], log.at(x.tick, "unallocated.tau.z")) << x.tick;
  }
  dds_delete(pp);
}

TEST(DdsBridge, PublishingDoesNotChangeTheLog) {
  use_loopback();
  const auto off = test::temp_dir("dds_log_off");
  const auto on = test::temp_dir("dds_log_on");
  const std::string scen = test::source_path("scenarios/hover_step.yaml");
  const auto a = test::run_cli({"run", scen, "--out", off.string(), "-q"}, "dds");
  const auto b = test::run_cli({"run", scen, "--out", on.string(), "-q", "--set", "dds.enabled=true", "--set",
                                "dds.domain=" + std::to_string(kDomain + 1), "--set",
                                "dds.topics={state: {rate: 1000}, timing: {rate: 1000}}"},
                               "dds");
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  const std::string la = test::read_file(off / "log.csv");
  const std::string lb = test::read_file(on / "log.csv");
  ASSERT_GT(la.size(), 1000u);
  EXPECT_TRUE(la == lb) << "log.csv differs with dds enabled";
}

TEST(DdsBridge, TickSideDoesNotAllocate) {
  use_loopback();
  PluginLoader loader;
  Scenario sc = load_scenario(test::source_path("scenarios/hover_step.yaml"),
                              {"dds.enabled=true", "dds.domain=" + std::to_string(kDomain + 2),
                               "dds.topics={state: {rate: 1000}, reference: {rate: 1000}, wrench_est: {rate: 1000}, "
                               "actuator_command: {signal: actuator_cmd, rate: 1000}, "
                               "actuator_state: {rate: 1000}, timing: {rate: 1000}}"});
  Executive exec(sc, loader);
  const auto dir = test::temp_dir("dds_alloc");
  exec.start((dir / "log.csv").string());
  DdsBridge bridge(exec, sc.dds, sc.file);
  exec.set_tick_observer(&bridge);
  bridge.publish_event(DdsBridge::EventKind::kStart, 0, 0.0, 0);
  for (int i = 0; i < 100; ++i) exec.tick();
  g_allocations = 0;
  t_counting = true;
  int done = 0;
  for (; done < 3000; ++done) {
    if (!exec.tick()) break;
  }
  t_counting = false;
  EXPECT_EQ(done, 3000);
  EXPECT_EQ(g_allocations.load(), 0) << "allocations on the tick path with the DDS bridge over 3000 ticks";
  exec.run();
  exec.set_tick_observer(nullptr);
  const RunSummary r = exec.finish();
  bridge.close();
  EXPECT_TRUE(r.error.empty()) << r.error;
  // In simulated time run() waits for the writer thread (backlogged()), so
  // nothing is dropped: every tick queued, every sample written.
  for (const auto& st : bridge.stats()) {
    EXPECT_EQ(st.write_errors, 0u) << st.topic;
    EXPECT_EQ(st.dropped, 0u) << st.topic;
    EXPECT_EQ(st.pushed, st.topic == "omniexec/events" ? 1u : 20001u) << st.topic;
    EXPECT_EQ(st.written, st.pushed) << st.topic;
  }
  // One row per tick (every topic at the base rate), each timed tick -> dds_write.
  EXPECT_EQ(bridge.queue_delay().rows, 20001);
}

// The DDS source timestamp of a sample is when its tick sampled the bus
// (TickInfo::sampled_ns, on CLOCK_MONOTONIC), converted to CLOCK_REALTIME,
// not when the writer thread got round to dds_write: ticks stamped 2 s in
// the past arrive stamped 2 s in the past, 1 ms apart as their ticks. One
// ring carries all topics: a topic at a tenth of the rate gets exactly its
// ticks.
TEST(DdsBridge, SourceTimestampIsTheTicksSampleTime) {
  use_loopback();
  PluginLoader loader;
  Scenario sc = load_scenario(test::source_path("scenarios/hover_step.yaml"),
                              {"dds.enabled=true", "dds.domain=" + std::to_string(kDomain + 4),
                               "dds.topics={state: {rate: 1000}, timing: {rate: 100}}"});
  Executive exec(sc, loader);
  exec.start("");
  const dds_entity_t pp = dds_create_participant(kDomain + 4, nullptr, nullptr);
  ASSERT_GT(pp, 0);
  Reader<omniexec_dds_State> state(pp, &omniexec_dds_State_desc, "omniexec/state", false);
  Reader<omniexec_dds_Timing> timing(pp, &omniexec_dds_Timing_desc, "omniexec/timing", false);
  Reader<omniexec_dds_RunEvent> events(pp, &omniexec_dds_RunEvent_desc, "omniexec/events", true);
  DdsBridge bridge(exec, sc.dds, sc.file);
  ASSERT_TRUE(bridge.wait_for_readers(1, 10.0));
  timespec mono{}, real{};
  clock_gettime(CLOCK_MONOTONIC, &mono);
  clock_gettime(CLOCK_REALTIME, &real);
  const std::int64_t mono0 = mono.tv_sec * 1'000'000'000LL + mono.tv_nsec;
  const std::int64_t real0 = real.tv_sec * 1'000'000'000LL + real.tv_nsec;
  const std::int64_t past = 2'000'000'000;  // the ticks' samples: 2 s ago
  constexpr int kTicks = 200;
  for (int k = 0; k < kTicks; ++k) {
    TickInfo info;
    info.tick = k;
    info.t = k * 1e-3;
    info.sampled_ns = mono0 - past + k * 1'000'000LL;
    bridge.on_tick(info);
    if (k % 20 == 19) std::this_thread::sleep_for(std::chrono::milliseconds(2));  // keep-all reader, no loss on loopback
  }
  bridge.close();
  std::map<std::int64_t, dds_time_t> stamps;  // tick -> source timestamp (state)
  std::vector<std::int64_t> timing_ticks;
  for (int i = 0; i < 300 && (stamps.size() < kTicks || timing_ticks.size() < kTicks / 10); ++i) {
    void* p = nullptr;
    dds_sample_info_t si;
    while (dds_take(state.reader, &p, &si, 1, 1) > 0) {
      if (si.valid_data) stamps[static_cast<const omniexec_dds_State*>(p)->tick] = si.source_timestamp;
      dds_return_loan(state.reader, &p, 1);
    }
    for (const auto& s : timing.take_all()) timing_ticks.push_back(s.tick);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(stamps.size(), static_cast<std::size_t>(kTicks));
  for (const auto& [k, ts] : stamps) {
    const std::int64_t expected = real0 - past + k * 1'000'000LL;
    EXPECT_LT(std::llabs(ts - expected), 5'000'000LL) << "tick " << k << ": stamped " << (ts - real0) * 1e-9
                                                      << " s from now, expected " << (expected - real0) * 1e-9;
  }
  for (auto it = std::next(stamps.begin()); it != stamps.end(); ++it) {
    EXPECT_NEAR(static_cast<double>(it->second - std::prev(it)->second), 1e6, 1e4) << "tick " << it->first;
  }
  ASSERT_EQ(timing_ticks.size(), static_cast<std::size_t>(kTicks / 10));
  for (std::size_t i = 0; i < timing_ticks.size(); ++i) EXPECT_EQ(timing_ticks[i], static_cast<std::int64_t>(10 * i));
  std::uint64_t state_pushed = 0;
  for (const auto& st : bridge.stats()) {
    if (st.topic == "omniexec/state") state_pushed = st.pushed;
  }
  EXPECT_EQ(state_pushed, static_cast<std::uint64_t>(kTicks));
  EXPECT_EQ(bridge.queue_delay().rows, kTicks);
  dds_delete(pp);
}

// Cyclone takes one configuration per domain and process: a dds.config that
// differs from the one a dds_joystick task already brought up on the same
// domain would be ignored without a word, so the bridge refuses it, naming
// both; the same file, or another domain, is accepted.
TEST(DdsBridge, RefusesAConfigTheDomainCannotTake) {
  use_loopback();
  const auto dir = test::temp_dir("dds_config_clash");
  const std::string a = (dir / "a.xml").string(), b = (dir / "b.xml").string();
  std::filesystem::copy_file(test::source_path("core/dds/loopback.xml"), a,
                             std::filesystem::copy_options::overwrite_existing);
  std::filesystem::copy_file(test::source_path("core/dds/loopback.xml"), b,
                             std::filesystem::copy_options::overwrite_existing);
  const std::string scen = test::source_path("scenarios/remote_joystick.yaml");
  const std::string dom = std::to_string(kDomain + 5);
  PluginLoader loader;
  {
    Scenario sc = load_scenario(scen, {"tasks.joystick.params.domain=" + dom, "tasks.joystick.params.config=" + a,
                                       "dds.domain=" + dom, "dds.config=" + b});
    Executive exec(sc, loader);
    try {
      DdsBridge bridge(exec, sc.dds, sc.file);
      FAIL() << "expected a refusal";
    } catch (const ScenarioError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("dds.config: '" + b + "' cannot apply: DDS domain " + dom), std::string::npos) << what;
      EXPECT_NE(what.find("CYCLONEDDS_URI=file://" + a), std::string::npos) << what;
    }
  }
  {
    Scenario sc = load_scenario(scen, {"tasks.joystick.params.domain=" + dom, "tasks.joystick.params.config=" + a,
                                       "dds.domain=" + dom, "dds.config=" + a});
    Executive exec(sc, loader);
    DdsBridge bridge(exec, sc.dds, sc.file);
    EXPECT_EQ(bridge.cyclone_uri(), "file://" + a);
  }
  {
    // The same file named relative to the scenario on both sides (as the
    // README suggests), the scenario itself named relative to the working
    // directory (as on the command line).
    const auto cwd = std::filesystem::current_path();
    std::filesystem::current_path(test::source_path(""));
    Scenario sc = load_scenario("scenarios/remote_joystick.yaml", {"tasks.joystick.params.domain=" + dom,
                                       "tasks.joystick.params.config=../core/dds/loopback.xml", "dds.domain=" + dom,
                                       "dds.config=../core/dds/loopback.xml"});
    Executive exec(sc, loader);
    std::filesystem::current_path(cwd);
    DdsBridge bridge(exec, sc.dds, sc.file);
    EXPECT_EQ(bridge.cyclone_uri(), "file://" + std::filesystem::path(test::source_path("core/dds/loopback.xml"))
                                                    .lexically_normal()
                                                    .string());
  }
  {
    // No dds.config: the bridge follows the configuration the domain runs with.
    Scenario sc = load_scenario(scen, {"tasks.joystick.params.domain=" + dom, "tasks.joystick.params.config=" + a,
                                       "dds.domain=" + dom});
    Executive exec(sc, loader);
    DdsBridge bridge(exec, sc.dds, sc.file);
    EXPECT_EQ(bridge.cyclone_uri(), "file://" + a);
  }
  {
    // Another domain takes another file; the record of one domain does not
    // leak into the other's check.
    const std::string dom2 = std::to_string(kDomain + 6);
    Scenario sc = load_scenario(scen, {"tasks.joystick.params.domain=" + dom, "tasks.joystick.params.config=" + a,
                                       "dds.domain=" + dom2, "dds.config=" + b});
    Executive exec(sc, loader);
    DdsBridge bridge(exec, sc.dds, sc.file);
    EXPECT_EQ(bridge.cyclone_uri(), "file://" + b);
  }
  use_loopback();
}

TEST(DdsMonitor, EchoesAndCountsStateFromARun) {
  // omniexec-monitor (tools/monitor) against a real-time run: 3 s, state at
  // 100 Hz (the monitor's one reader is matched long before the run ends;
  // dds.wait_for_readers would wait for readers on every topic).
  use_loopback();
  const std::string mon = std::string(OMNIEXEC_BINARY_DIR) + "/bin/omniexec-monitor";
  const auto dir = test::temp_dir("dds_monitor");
  const std::string echo_out = (dir / "echo.txt").string();
  const int dom = kDomain + 3;
  std::thread monitor([&] {
    const std::string cmd = test::shell_quote(mon) + " echo state --domain " + std::to_string(dom) +
                            " --count 3 --seconds 20 >" + test::shell_quote(echo_out) + " 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto r = test::run_cli({"run", test::source_path("scenarios/hover_step.yaml"), "--out", dir.string(), "-q",
                                "--set", "dds.domain=" + std::to_string(dom), "--set", "clock=realtime",
                                "--set", "realtime.lock_memory=false", "--set", "duration=3",
                                "--set", "expect=[]", "--set", "dds.topics={state: {rate: 100}}"},
                               "dds");
  monitor.join();
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  const auto text = test::lines(test::read_file(echo_out));
  ASSERT_EQ(text.size(), 3u) << test::read_file(echo_out);
  for (const auto& l : text) {
    EXPECT_EQ(l.rfind("tick ", 0), 0u) << l;
    EXPECT_NE(l.find(" p_WB ["), std::string::npos) << l;
  }
}

TEST(DdsBridge, RefusesBadTopics) {
  use_loopback();
  PluginLoader loader;
  const std::string scen = test::source_path("scenarios/hover_step.yaml");
  {
    Scenario sc = load_scenario(scen, {"dds.topics={x: {signal: no_such_signal}}"});
    Executive exec(sc, loader);
    try {
      DdsBridge b(exec, sc.dds, sc.file);
      FAIL() << "expected a refusal";
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find("dds.topics.x.signal: no signal named 'no_such_signal'"),
                std::string::npos)
          << e.what();
    }
  }
  {
    Scenario sc = load_scenario(scen, {"dds.topics={state: {rate: 300}}"});
    Executive exec(sc, loader);
    EXPECT_THROW(DdsBridge(exec, sc.dds, sc.file), ScenarioError);
  }
  {
    // 64 topics are the most: every bit of the due mask, the last one too.
    std::string most = "dds.topics={";
    for (int i = 0; i < 64; ++i) most += (i ? ", s" : "s") + std::to_string(i) + ": {signal: state}";
    Scenario sc = load_scenario(scen, {most + "}", "dds.domain=" + std::to_string(kDomain + 7)});
    Executive exec(sc, loader);
    exec.start("");
    DdsBridge b(exec, sc.dds, sc.file);
    for (int k = 0; k < 5; ++k) {
      TickInfo info;
      info.tick = k;
      b.on_tick(info);
    }
    b.close();
    const auto st = b.stats();
    ASSERT_EQ(st.size(), 65u);  // and omniexec/events
    for (int i = 0; i < 64; ++i) {
      EXPECT_EQ(st[static_cast<std::size_t>(i)].pushed, 5u) << st[static_cast<std::size_t>(i)].topic;
      EXPECT_EQ(st[static_cast<std::size_t>(i)].written, 5u) << st[static_cast<std::size_t>(i)].topic;
    }
  }
  {
    // One ring carries every topic, with a 64-bit mask of the due ones.
    std::string many = "dds.topics={";
    for (int i = 0; i < 65; ++i) many += (i ? ", s" : "s") + std::to_string(i) + ": {signal: state}";
    Scenario sc = load_scenario(scen, {many + "}"});
    Executive exec(sc, loader);
    try {
      DdsBridge b(exec, sc.dds, sc.file);
      FAIL() << "expected a refusal";
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find("more than 64 DDS topics in one run"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(load_scenario(scen, {"dds.topics={events: {}}"}), ScenarioError);
  EXPECT_THROW(load_scenario(scen, {"dds.domain=999"}), ScenarioError);
}

// `omniexec check` makes every load-time check `omniexec run` makes of the
// dds: section (dds_check(), the bridge constructor's checks without the
// bridge): each refusal of run is a refusal of check with the same message
// and exit code 2, and what run accepts check accepts, naming the topics.
TEST(DdsBridge, CheckRefusesWhatRunRefusesWithTheSameMessage) {
  use_loopback();
  const auto dir = test::temp_dir("dds_check_vs_run");
  const std::string a = (dir / "a.xml").string(), b = (dir / "b.xml").string();
  for (const auto& f : {a, b}) {
    std::filesystem::copy_file(test::source_path("core/dds/loopback.xml"), f,
                               std::filesystem::copy_options::overwrite_existing);
  }
  const std::string broken = test::write_file(dir / "broken.xml", "<CycloneDDS><Domain id=\"any\"><General>");
  const std::string hover = test::source_path("scenarios/hover_step.yaml");
  const std::string remote = test::source_path("scenarios/remote_joystick.yaml");
  const std::string dom = std::to_string(kDomain + 8);
  std::string many = "dds.topics={";
  for (int i = 0; i < 65; ++i) many += (i ? ", s" : "s") + std::to_string(i) + ": {signal: state}";
  many += "}";
  struct Case {
    std::string scenario;
    std::vector<std::string> sets;
    std::string want;  // in the message
  };
  const std::vector<Case> cases = {
      {hover, {"dds.topics={x: {signal: nosuch}}"}, "dds.topics.x.signal: no signal named 'nosuch' in this run"},
      {hover, {"dds.topics={state: {rate: 300}}"}, "dds.topics.state.rate: 300 Hz does not divide"},
      {remote, {"dds.topics={lost: {signal: link_lost}}"}, "signal 'link_lost' is of type scalar, which has no DDS type"},
      {hover, {many}, "more than 64 DDS topics in one run"},
      {hover, {"dds.ros2=true", "dds.topics={state: {}, pose: {signal: reference}}"},
       "dds.ros2: ROS 2 topic 'rt/omniexec/pose' of dds.topics.state is already the mirror of dds.topics.pose"},
      {remote, {"tasks.joystick.params.config=" + a, "dds.config=" + b},
       "dds.config: '" + b + "' cannot apply: DDS domain " + dom},
      {remote, {"tasks.joystick.params.vehicle_id=uav1", "dds.vehicle_id=uav2"},
       "dds.vehicle_id: 'uav2' differs from the vehicle_id 'uav1' of this run's dds_joystick task on DDS domain " +
           dom},
      {hover, {"dds.config=" + broken}, "dds: cannot create a DDS participant on domain " + dom},
  };
  auto message = [](const std::string& err, const std::string& want) {
    for (const auto& l : test::lines(err)) {
      if (l.rfind("omniexec: ", 0) == 0 && l.find(want) != std::string::npos) return l;
    }
    return std::string();
  };
  int n = 0;
  for (const auto& c : cases) {
    std::vector<std::string> sets = {"--set", "dds.enabled=true", "--set", "dds.domain=" + dom, "--set",
                                     "tasks.joystick.params.domain=" + dom};
    if (c.scenario == hover) sets.resize(4);  // hover_step has no joystick task
    for (const auto& x : c.sets) sets.insert(sets.end(), {"--set", x});
    std::vector<std::string> run_args = {"run", c.scenario, "--out", (dir / std::to_string(n++)).string(), "-q",
                                         "--no-plots", "--set", "realtime.lock_memory=false"};
    run_args.insert(run_args.end(), sets.begin(), sets.end());
    std::vector<std::string> check_args = {"check", c.scenario};
    check_args.insert(check_args.end(), sets.begin(), sets.end());
    const auto run = test::run_cli(run_args, "dds");
    const auto check = test::run_cli(check_args, "dds");
    EXPECT_EQ(run.code, 2) << c.want << "\n" << run.out << run.err;
    EXPECT_EQ(check.code, 2) << c.want << ": check accepted what run refuses\n" << check.out << check.err;
    const std::string rm = message(run.err, c.want), cm = message(check.err, c.want);
    EXPECT_FALSE(rm.empty()) << "run: no message with '" << c.want << "' in\n" << run.err;
    EXPECT_EQ(cm, rm) << "check and run differ";
    EXPECT_EQ(check.out.find(": valid"), std::string::npos) << check.out;
  }
  // Accepted: check says valid and lists what the bridge would publish.
  const auto ok = test::run_cli({"check", remote, "--set", "dds.domain=" + dom, "--set",
                                 "tasks.joystick.params.domain=" + dom, "--set",
                                 "tasks.joystick.params.vehicle_id=uav1", "--set", "dds.ros2=true"},
                                "dds");
  EXPECT_EQ(ok.code, 0) << ok.out << ok.err;
  EXPECT_NE(ok.out.find("dds: domain " + dom + ", vehicle id 'uav1' (the dds_joystick task's)"), std::string::npos)
      << ok.out;
  EXPECT_NE(ok.out.find("  dds omniexec/uav1/state <- state at 50 Hz, rt/omniexec/pose, rt/omniexec/twist"),
            std::string::npos)
      << ok.out;
  EXPECT_NE(ok.out.find("  dds omniexec/uav1/events (run events)"), std::string::npos) << ok.out;
  EXPECT_NE(ok.out.find("remote_joystick.yaml: valid"), std::string::npos) << ok.out;
}

// With dds.vehicle_id the bridge's topics, its run events included, live
// under omniexec/<id>/ (omniexec/dds_pairing.hpp), and nothing is written
// under the default names; without it the bridge takes the id of the run's
// dds_joystick task.
TEST(DdsBridge, VehicleIdNamesTheTopics) {
  use_loopback();
  const int dom = kDomain + 9;
  const dds_entity_t pp = dds_create_participant(dom, nullptr, nullptr);
  ASSERT_GT(pp, 0);
  Reader<omniexec_dds_State> mine(pp, &omniexec_dds_State_desc, "omniexec/uav3/state", false);
  Reader<omniexec_dds_State> plain(pp, &omniexec_dds_State_desc, "omniexec/state", false);
  Reader<omniexec_dds_RunEvent> events(pp, &omniexec_dds_RunEvent_desc, "omniexec/uav3/events", true);
  const auto out = test::temp_dir("dds_vehicle_id");
  const auto r = test::run_cli({"run", test::source_path("scenarios/hover_step.yaml"), "--out", out.string(), "-q",
                                "--no-plots", "--set", "duration=2", "--set", "expect=[]", "--set",
                                "dds.domain=" + std::to_string(dom), "--set", "dds.vehicle_id=uav3", "--set",
                                "dds.wait_for_readers=1", "--set", "dds.topics={state: {rate: 100}}"},
                               "dds");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_GT(mine.take_all().size(), 100u);
  EXPECT_EQ(plain.take_all().size(), 0u);
  EXPECT_EQ(events.take_all().size(), 2u);
  dds_delete(pp);
  // The bridge follows the dds_joystick task's id.
  PluginLoader loader;
  Scenario sc = load_scenario(test::source_path("scenarios/remote_joystick.yaml"),
                              {"dds.domain=" + std::to_string(dom + 1),
                               "tasks.joystick.params.domain=" + std::to_string(dom + 1),
                               "tasks.joystick.params.vehicle_id=uav4", "tasks.joystick.params.pairing_wait=0"});
  Executive exec(sc, loader);
  DdsBridge bridge(exec, sc.dds, sc.file);
  EXPECT_EQ(bridge.vehicle_id(), "uav4");
  bool named = false;
  for (const auto& st : bridge.stats()) named = named || st.topic == "omniexec/uav4/events";
  EXPECT_TRUE(named);
  EXPECT_THROW(load_scenario(test::source_path("scenarios/hover_step.yaml"), {"dds.vehicle_id=a/b"}), ScenarioError);
  EXPECT_THROW(load_scenario(test::source_path("scenarios/hover_step.yaml"), {"dds.vehicle_id=joystick"}),
               ScenarioError);
}

// What docs/dds.md ("What is bound, what is reachable") says of the shipped
// loopback.xml on Cyclone DDS 0.10, read from /proc while a real executive
// runs: its receive sockets are bound to 0.0.0.0 (7410 + 250 d + 2 i and the
// next port), its one transmit socket to 127.0.0.1; nothing else.
TEST(DdsBridge, LoopbackConfigurationBindsWhatTheDocsSay) {
  use_loopback();
  const int dom = kDomain + 11;
  const auto dir = test::temp_dir("dds_binding");
  std::vector<std::string> args = {test::omniexec_binary(), "run", test::source_path("scenarios/hover_step.yaml"),
                                   "--out", dir.string(), "-q", "--no-plots", "--set", "clock=realtime",
                                   "--set", "realtime.lock_memory=false", "--set", "duration=4", "--set",
                                   "expect=[]", "--set", "dds.enabled=true", "--set",
                                   "dds.domain=" + std::to_string(dom)};
  const pid_t pid = fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    dup2(null, 1);
    std::vector<char*> v;
    for (auto& a : args) v.push_back(a.data());
    v.push_back(nullptr);
    execv(v[0], v.data());
    _exit(127);
  }
  ASSERT_GT(pid, 0);
  test::expect_loopback_binding(pid, dom, "omniexec run (bridge)");
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
}

}  // namespace
}  // namespace omniexec
