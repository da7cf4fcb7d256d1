// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// ROS 2 compatibility of the DDS bridge (`dds.ros2: true`, core/dds/ros2_topics.hpp).
// A reader written on the Cyclone C API with its own IDL-compiled copy of the
// ROS 2 types (tests/dds_ros2_reader.idl, not core's) receives the mirrors
// that the real omniexec binary (a child process) publishes on loopback; the
// DDS topic and type names seen in discovery are exactly ROS 2's; the values
// match log.csv at the same tick (pose verbatim, twist rotated into B); the
// Joy mapping of the sticks signal; refusals. With the mirrors on, the tick side
// still does not allocate, and none of the bridge's threads (its writer thread,
// Cyclone's) is real-time when the tick thread is.
#include <dds/dds.h>
#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "dds_bridge.hpp"
#include "dds_ros2_reader.h"  // the test's own copy of the ROS 2 types
#include "omniexec_signals.h"
#include "ros2_topics.hpp"
#include "scenario.hpp"
#include "support.hpp"
#include "support/dds_isolation.hpp"
#include "support/alloc_counter.hpp"

namespace omniexec {
namespace {

constexpr int kDomain = 61;  // apart from dds_test's 41..44
constexpr double kTol = 1e-12;

void use_loopback() { test::use_isolated_loopback(); }

// A reader with ROS 2's default subscription QoS except the history (keep-all,
// to count): reliable, volatile.
dds_entity_t ros_reader(dds_entity_t pp, const dds_topic_descriptor_t* desc, const char* name) {
  const dds_entity_t topic = dds_create_topic(pp, desc, name, nullptr, nullptr);
  EXPECT_GT(topic, 0) << name;
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  const dds_entity_t rd = dds_create_reader(pp, topic, q, nullptr);
  dds_delete_qos(q);
  EXPECT_GT(rd, 0) << name;
  return rd;
}

// Take everything (loaned samples: the strings and sequences are Cyclone's),
// convert each with `f`.
template <class Sample, class Out, class F>
std::vector<Out> take_all(dds_entity_t rd, F f) {
  std::vector<Out> out;
  while (true) {
    void* ptrs[64] = {};
    dds_sample_info_t info[64];
    const dds_return_t n = dds_take(rd, ptrs, info, 64, 64);
    if (n <= 0) break;
    for (int i = 0; i < n; ++i) {
      if (info[i].valid_data) out.push_back(f(*static_cast<const Sample*>(ptrs[i])));
    }
    dds_return_loan(rd, ptrs, n);
  }
  return out;
}

struct Pose {
  std::int64_t ns;
  std::string frame;
  double p[3], q[4];  // q as ROS: x, y, z, w
};
struct Vec6 {
  std::int64_t ns;
  std::string frame;
  double a[3], b[3];
};
std::int64_t stamp_ns(const std_msgs_msg_dds__Header_& h) {
  return static_cast<std::int64_t>(h.stamp.sec) * 1000000000LL + h.stamp.nanosec;
}
Pose to_pose(const geometry_msgs_msg_dds__PoseStamped_& s) {
  const auto& p = s.pose;
  return {stamp_ns(s.header), s.header.frame_id ? s.header.frame_id : "",
          {p.position.x, p.position.y, p.position.z},
          {p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w}};
}

// v_B = R_WB^T v_W, written out independently of core (rotation matrix of
// q = (w, x, y, z), transposed).
void to_body(const double q[4], const double v[3], double out[3]) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double r00 = 1 - 2 * (y * y + z * z), r01 = 2 * (x * y - z * w), r02 = 2 * (x * z + y * w);
  const double r10 = 2 * (x * y + z * w), r11 = 1 - 2 * (x * x + z * z), r12 = 2 * (y * z - x * w);
  const double r20 = 2 * (x * z - y * w), r21 = 2 * (y * z + x * w), r22 = 1 - 2 * (x * x + y * y);
  out[0] = r00 * v[0] + r10 * v[1] + r20 * v[2];
  out[1] = r01 * v[0] + r11 * v[1] + r21 * v[2];
  out[2] = r02 * v[0] + r12 * v[1] + r22 * v[2];
}

TEST(DdsRos2, TopicAndTypeNamesAreRos2s) {
  // The test copy's type names: the strings ROS 2 (rmw_cyclonedds) uses.
  EXPECT_STREQ(geometry_msgs_msg_dds__PoseStamped__desc.m_typename, "geometry_msgs::msg::dds_::PoseStamped_");
  EXPECT_STREQ(geometry_msgs_msg_dds__TwistStamped__desc.m_typename, "geometry_msgs::msg::dds_::TwistStamped_");
  EXPECT_STREQ(geometry_msgs_msg_dds__WrenchStamped__desc.m_typename, "geometry_msgs::msg::dds_::WrenchStamped_");
  EXPECT_STREQ(sensor_msgs_msg_dds__Joy__desc.m_typename, "sensor_msgs::msg::dds_::Joy_");
  // The mapping core publishes.
  const auto st = ros2_topics_for("state", SignalType::State);
  ASSERT_EQ(st.size(), 2u);
  EXPECT_EQ(st[0].topic, "rt/omniexec/pose");
  EXPECT_EQ(st[0].type, "geometry_msgs::msg::dds_::PoseStamped_");
  EXPECT_EQ(st[1].topic, "rt/omniexec/twist");
  EXPECT_EQ(st[1].type, "geometry_msgs::msg::dds_::TwistStamped_");
  const auto truth = ros2_topics_for("truth", SignalType::State);
  ASSERT_EQ(truth.size(), 2u);
  EXPECT_EQ(truth[0].topic, "rt/omniexec/truth/pose");
  EXPECT_EQ(truth[1].topic, "rt/omniexec/truth/twist");
  ASSERT_EQ(ros2_topics_for("reference", SignalType::Reference).size(), 1u);
  EXPECT_EQ(ros2_topics_for("reference", SignalType::Reference)[0].topic, "rt/omniexec/reference");
  EXPECT_EQ(ros2_topics_for("wrench_est", SignalType::Wrench)[0].type, "geometry_msgs::msg::dds_::WrenchStamped_");
  EXPECT_EQ(ros2_topics_for("sticks", SignalType::Sticks)[0].topic, "rt/omniexec/sticks");
  EXPECT_EQ(ros2_topics_for("sticks", SignalType::Sticks)[0].type, "sensor_msgs::msg::dds_::Joy_");
  EXPECT_TRUE(ros2_topics_for("actuator_command", SignalType::ActuatorCommand).empty());
}

TEST(DdsRos2, StampIsSimulatedTimeInSecAndNanosec) {
  std::int32_t sec = -1;
  std::uint32_t ns = 1;
  ros2_stamp(0.0, sec, ns);
  EXPECT_EQ(sec, 0);
  EXPECT_EQ(ns, 0u);
  ros2_stamp(12.345, sec, ns);  // 12.345 s = 12 s + 345000000 ns (nearest ns)
  EXPECT_EQ(sec, 12);
  EXPECT_EQ(ns, 345000000u);
  ros2_stamp(19999.0 / 1000.0, sec, ns);
  EXPECT_EQ(sec, 19);
  EXPECT_EQ(ns, 999000000u);
}

TEST(DdsRos2, ReaderWithItsOwnRosTypesReceivesTheMirrorsOfARun) {
  use_loopback();
  const dds_entity_t pp = dds_create_participant(kDomain, nullptr, nullptr);
  ASSERT_GT(pp, 0);
  // Discovery: the writers' topic and type names, and their QoS.
  const dds_entity_t pubs = dds_create_reader(pp, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  ASSERT_GT(pubs, 0);
  const dds_entity_t pose_rd = ros_reader(pp, &geometry_msgs_msg_dds__PoseStamped__desc, "rt/omniexec/pose");
  const dds_entity_t twist_rd = ros_reader(pp, &geometry_msgs_msg_dds__TwistStamped__desc, "rt/omniexec/twist");
  const dds_entity_t ref_rd = ros_reader(pp, &geometry_msgs_msg_dds__PoseStamped__desc, "rt/omniexec/reference");
  const dds_entity_t wr_rd =
      ros_reader(pp, &geometry_msgs_msg_dds__WrenchStamped__desc, "rt/omniexec/wrench_est");
  const dds_entity_t clock_rd = ros_reader(pp, &rosgraph_msgs_msg_dds__Clock__desc, "rt/clock");
  // dds.wait_for_readers waits for a reader on every topic, the native ones too.
  std::vector<dds_entity_t> native;
  for (auto [desc, name] : {std::pair{&omniexec_dds_State_desc, "omniexec/state"},
                            std::pair{&omniexec_dds_Reference_desc, "omniexec/reference"},
                            std::pair{&omniexec_dds_Wrench_desc, "omniexec/wrench_est"}}) {
    native.push_back(dds_create_reader(pp, dds_create_topic(pp, desc, name, nullptr, nullptr), nullptr, nullptr));
  }
  dds_qos_t* evq = dds_create_qos();
  dds_qset_reliability(evq, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(evq, DDS_DURABILITY_TRANSIENT_LOCAL);
  native.push_back(dds_create_reader(
      pp, dds_create_topic(pp, &omniexec_dds_RunEvent_desc, "omniexec/events", nullptr, nullptr), evq, nullptr));
  dds_delete_qos(evq);
  for (auto rd : native) ASSERT_GT(rd, 0);

  const auto out = test::temp_dir("dds_ros2_run");
  const auto r = test::run_cli({"run", test::source_path("scenarios/hover_step.yaml"), "--out", out.string(),
                                "--set", "dds.ros2={clock: true}",
                                "--set", "dds.domain=" + std::to_string(kDomain),
                                "--set", "dds.wait_for_readers=1", "--set", "record.rate=1000",
                                // Paced at 5x real time (20 s in 4 s): in simulated time the writer
                                // thread bursts at 20x, and a keep-last-10 reliable writer then loses
                                // samples to a reader that a loaded machine holds off.
                                "--set", "clock=scaled", "--set", "realtime.scale=5", "--set",
                                "realtime.lock_memory=false", "--set",
                                "dds.topics={state: {rate: 1000}, reference: {rate: 100}, wrench_est: {rate: 100}}"},
                               "dds");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(r.err.find("warning: dds"), std::string::npos) << r.err;
  // The CLI's per-topic report: each mirror wrote every row its native topic
  // wrote (in simulated time the 1 kHz state may overrun its ring: counted drops).
  auto written = [&](const std::string& topic) -> long long {
    for (const auto& l : test::lines(r.out)) {
      std::istringstream ls(l);
      std::string dds, name, word;
      long long n = -1;
      if (ls >> dds >> name >> n >> word && dds == "dds:" && name == topic && word == "written,") return n;
    }
    ADD_FAILURE() << "no report line for " << topic << " in\n" << r.out;
    return -1;
  };
  EXPECT_EQ(written("rt/omniexec/pose"), written("omniexec/state"));
  EXPECT_EQ(written("rt/omniexec/twist"), written("omniexec/state"));
  EXPECT_EQ(written("rt/omniexec/reference"), 2001);
  EXPECT_EQ(written("rt/omniexec/wrench_est"), 2001);
  EXPECT_EQ(written("rt/clock"), written("omniexec/state"));  // once per row: state is on every tick

  // Discovery data of the child's writers: exact ROS 2 names, reliable, volatile.
  std::map<std::string, std::string> types;
  std::map<std::string, dds_reliability_kind_t> reliability;
  std::map<std::string, dds_durability_kind_t> durability;
  {
    void* ptrs[64] = {};
    dds_sample_info_t info[64];
    const dds_return_t n = dds_read(pubs, ptrs, info, 64, 64);
    for (int i = 0; i < n; ++i) {
      if (!info[i].valid_data) continue;
      const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(ptrs[i]);
      if (std::string(e->topic_name).rfind("rt/", 0) != 0) continue;
      types[e->topic_name] = e->type_name;
      dds_reliability_kind_t rk{};
      dds_duration_t blk{};
      if (dds_qget_reliability(e->qos, &rk, &blk)) reliability[e->topic_name] = rk;
      dds_durability_kind_t dk{};
      if (dds_qget_durability(e->qos, &dk)) durability[e->topic_name] = dk;
    }
    if (n > 0) dds_return_loan(pubs, ptrs, n);
  }
  // Our own readers are not in DCPSPublication; the child's five writers are.
  const std::map<std::string, std::string> want = {
      {"rt/omniexec/pose", "geometry_msgs::msg::dds_::PoseStamped_"},
      {"rt/omniexec/twist", "geometry_msgs::msg::dds_::TwistStamped_"},
      {"rt/omniexec/reference", "geometry_msgs::msg::dds_::PoseStamped_"},
      {"rt/omniexec/wrench_est", "geometry_msgs::msg::dds_::WrenchStamped_"},
      {"rt/clock", "rosgraph_msgs::msg::dds_::Clock_"}};
  EXPECT_EQ(types, want);
  for (const auto& [name, type] : want) {
    EXPECT_EQ(reliability[name], DDS_RELIABILITY_RELIABLE) << name;
    EXPECT_EQ(durability[name], DDS_DURABILITY_VOLATILE) << name;
  }

  const test::TickLog log = test::read_tick_log(test::read_file(out / "log.csv"));
  ASSERT_EQ(log.rows.size(), 20001u);
  const auto poses = take_all<geometry_msgs_msg_dds__PoseStamped_, Pose>(pose_rd, to_pose);
  const auto refs = take_all<geometry_msgs_msg_dds__PoseStamped_, Pose>(ref_rd, to_pose);
  const auto twists = take_all<geometry_msgs_msg_dds__TwistStamped_, Vec6>(twist_rd, [](const auto& s) {
    const auto& t = s.twist;
    return Vec6{stamp_ns(s.header), s.header.frame_id ? s.header.frame_id : "",
                {t.linear.x, t.linear.y, t.linear.z}, {t.angular.x, t.angular.y, t.angular.z}};
  });
  const auto wrenches = take_all<geometry_msgs_msg_dds__WrenchStamped_, Vec6>(wr_rd, [](const auto& s) {
    const auto& w = s.wrench;
    return Vec6{stamp_ns(s.header), s.header.frame_id ? s.header.frame_id : "",
                {w.force.x, w.force.y, w.force.z}, {w.torque.x, w.torque.y, w.torque.z}};
  });
  std::printf("received: pose %zu/20001, twist %zu/20001, reference %zu/2001, wrench_est %zu/2001\n", poses.size(),
              twists.size(), refs.size(), wrenches.size());
  // Reliable but keep-last 10 (ROS 2's default): on loopback most arrive; a
  // reader held off for more than 10 samples loses the oldest.
  EXPECT_GT(poses.size(), 20001u / 4);
  EXPECT_LE(poses.size(), 20001u);
  EXPECT_GT(twists.size(), 20001u / 4);
  EXPECT_GT(refs.size(), 2001u / 4);
  EXPECT_GT(wrenches.size(), 2001u / 4);

  // Stamps are simulated time on the topic's ticks: t_k = k / 1000 s.
  auto tick_of = [](std::int64_t ns) {
    EXPECT_EQ(ns % 1000000, 0) << "stamp " << ns << " ns is not on a 1 kHz tick";
    return ns / 1000000;
  };
  std::int64_t prev = -1;
  for (const auto& p : poses) {
    const std::int64_t k = tick_of(p.ns);
    EXPECT_GT(k, prev) << "pose stamps in order";
    prev = k;
    ASSERT_TRUE(log.rows.count(k)) << "tick " << k;
    EXPECT_EQ(p.frame, "world");
    // Position verbatim; quaternion reordered to ROS's (x, y, z, w).
    EXPECT_NEAR(p.p[0], log.at(k, "state.p_WB.x"), kTol) << "tick " << k;
    EXPECT_NEAR(p.p[1], log.at(k, "state.p_WB.y"), kTol) << "tick " << k;
    EXPECT_NEAR(p.p[2], log.at(k, "state.p_WB.z"), kTol) << "tick " << k;
    EXPECT_NEAR(p.q[0], log.at(k, "state.q_WB.x"), kTol);
    EXPECT_NEAR(p.q[1], log.at(k, "state.q_WB.y"), kTol);
    EXPECT_NEAR(p.q[2], log.at(k, "state.q_WB.z"), kTol);
    EXPECT_NEAR(p.q[3], log.at(k, "state.q_WB.w"), kTol);
  }
  // Sane: the final pose is the step's target (1.0, 0.5, 1.5) m, yaw 0.5 rad.
  const Pose& last = poses.back();
  if (last.ns == 20000000000LL) {
    EXPECT_NEAR(last.p[0], 1.0, 0.01);
    EXPECT_NEAR(last.p[1], 0.5, 0.01);
    EXPECT_NEAR(last.p[2], 1.5, 0.01);
    EXPECT_NEAR(2.0 * std::atan2(last.q[2], last.q[3]), 0.5, 0.01);  // yaw of a near-pure-yaw quaternion
  }
  bool moved = false;
  for (const auto& tw : twists) {
    const std::int64_t k = tick_of(tw.ns);
    EXPECT_EQ(tw.frame, "base_link");
    const double q[4] = {log.at(k, "state.q_WB.w"), log.at(k, "state.q_WB.x"), log.at(k, "state.q_WB.y"),
                         log.at(k, "state.q_WB.z")};
    const double v[3] = {log.at(k, "state.v_WB_W.x"), log.at(k, "state.v_WB_W.y"), log.at(k, "state.v_WB_W.z")};
    double v_B[3];
    to_body(q, v, v_B);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(tw.a[i], v_B[i], 1e-12) << "twist.linear tick " << k;
    EXPECT_NEAR(tw.b[0], log.at(k, "state.w_WB_B.x"), kTol);
    EXPECT_NEAR(tw.b[1], log.at(k, "state.w_WB_B.y"), kTol);
    EXPECT_NEAR(tw.b[2], log.at(k, "state.w_WB_B.z"), kTol);
    moved = moved || std::hypot(tw.a[0], tw.a[1], tw.a[2]) > 0.1;
  }
  EXPECT_TRUE(moved) << "the step to (1, 0.5, 1.5) m shows in the twist";
  for (const auto& p : refs) {
    const std::int64_t k = tick_of(p.ns);
    EXPECT_EQ(k % 10, 0);
    EXPECT_EQ(p.frame, "world");
    EXPECT_NEAR(p.p[2], log.at(k, "reference.p_WB.z"), kTol);
    EXPECT_NEAR(p.p[2], k < 3000 ? 1.0 : 1.5, kTol) << "reference tick " << k;
    EXPECT_NEAR(p.q[3], log.at(k, "reference.q_WB.w"), kTol);
  }
  bool saw_push = false;
  for (const auto& w : wrenches) {
    const std::int64_t k = tick_of(w.ns);
    const double frame = log.at(k, "wrench_est.frame");
    EXPECT_EQ(w.frame, frame == 1.0 ? "base_link" : "world") << "wrench_est.frame " << frame;
    EXPECT_NEAR(w.a[0], log.at(k, "wrench_est.f.x"), kTol);
    EXPECT_NEAR(w.a[1], log.at(k, "wrench_est.f.y"), kTol);
    EXPECT_NEAR(w.b[2], log.at(k, "wrench_est.tau.z"), kTol);
    if (k > 13000 && k < 14000) saw_push = saw_push || std::hypot(w.a[0], w.a[1], w.a[2]) > 4.0;
  }
  EXPECT_TRUE(saw_push) << "the 5 N push during [12, 14) s in rt/omniexec/wrench_est";
  // rt/clock: the simulated time of the rows, in order, on 1 kHz ticks.
  const auto clocks = take_all<rosgraph_msgs_msg_dds__Clock_, std::int64_t>(clock_rd, [](const auto& c) {
    return static_cast<std::int64_t>(c.clock.sec) * 1000000000 + c.clock.nanosec;
  });
  EXPECT_GT(clocks.size(), 20001u / 4);
  prev = -1;
  for (const std::int64_t ns : clocks) {
    const std::int64_t k = tick_of(ns);
    EXPECT_GT(k, prev) << "rt/clock in order";
    prev = k;
  }
  EXPECT_LE(prev, 20000);
  dds_delete(pp);
}

TEST(DdsRos2, SticksMapToJoy) {
  // The mirror exercised directly on a real participant, the way the
  // bridge's writer thread calls it.
  use_loopback();
  const dds_entity_t pp = dds_create_participant(kDomain + 1, nullptr, nullptr);
  ASSERT_GT(pp, 0);
  Ros2Topics ros2(pp);
  Ros2Mirror* joy = ros2.add("sticks", SignalType::Sticks, "test");
  ASSERT_NE(joy, nullptr);
  const dds_entity_t rd = ros_reader(pp, &sensor_msgs_msg_dds__Joy__desc, "rt/omniexec/sticks");
  for (int i = 0; i < 200 && !ros2.matched(1); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(ros2.matched(1));
  // Row: tick, t, then Sticks: left x y, right x y, body roll pitch, rate[4], valid.
  const double rows[2][13] = {{250, 0.25, 0.1, -0.2, 0.3, -0.4, 0.05, -0.06, 9, 9, 9, 9, 1},
                              {500, 0.5, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}};
  for (const auto& row : rows) joy->write(row[1], row + 2, dds_time());
  struct J {
    std::int64_t ns;
    std::string frame;
    std::vector<float> axes;
    std::vector<std::int32_t> buttons;
  };
  std::vector<J> got;
  for (int i = 0; i < 200 && got.size() < 2; ++i) {
    for (auto& j : take_all<sensor_msgs_msg_dds__Joy_, J>(rd, [](const sensor_msgs_msg_dds__Joy_& s) {
           return J{stamp_ns(s.header), s.header.frame_id, {s.axes._buffer, s.axes._buffer + s.axes._length},
                    {s.buttons._buffer, s.buttons._buffer + s.buttons._length}};
         })) {
      got.push_back(j);
    }
    if (got.size() < 2) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].ns, 250000000);
  EXPECT_EQ(got[0].frame, "joystick");
  EXPECT_EQ(got[0].axes, (std::vector<float>{0.1f, -0.2f, 0.3f, -0.4f, 0.05f, -0.06f}));
  EXPECT_EQ(got[0].buttons, (std::vector<std::int32_t>{1}));
  EXPECT_EQ(got[1].ns, 500000000);
  EXPECT_EQ(got[1].buttons, (std::vector<std::int32_t>{0}));  // failsafe: not valid
  const auto st = ros2.stats();
  ASSERT_EQ(st.size(), 1u);
  EXPECT_EQ(st[0].topic, "rt/omniexec/sticks");
  EXPECT_EQ(st[0].pushed, 2u);
  EXPECT_EQ(st[0].written, 2u);
  dds_delete(pp);
}

TEST(DdsRos2, TickSideDoesNotAllocateWithTheMirrors) {
  use_loopback();
  PluginLoader loader;
  Scenario sc = load_scenario(test::source_path("scenarios/hover_step.yaml"),
                              {"dds.ros2=true", "dds.domain=" + std::to_string(kDomain + 3),
                               "dds.topics={state: {rate: 1000}, reference: {rate: 1000}, wrench_est: {rate: 1000}}"});
  Executive exec(sc, loader);
  const auto dir = test::temp_dir("dds_ros2_alloc");
  exec.start((dir / "log.csv").string());
  DdsBridge bridge(exec, sc.dds, sc.file);
  exec.set_tick_observer(&bridge);
  for (int i = 0; i < 100; ++i) exec.tick();
  test::g_allocations = 0;
  test::t_counting = true;
  int done = 0;
  for (; done < 3000; ++done) {
    if (!exec.tick()) break;
  }
  test::t_counting = false;
  EXPECT_EQ(done, 3000);
  EXPECT_EQ(test::g_allocations.load(), 0) << "allocations on the tick path with the ROS 2 mirrors over 3000 ticks";
  exec.set_tick_observer(nullptr);
  exec.finish();
  bridge.close();
  std::map<std::string, std::uint64_t> written, pushed;
  for (const auto& st : bridge.stats()) {
    EXPECT_EQ(st.write_errors, 0u) << st.topic;
    written[st.topic] = st.written;
    pushed[st.topic] = st.pushed;
  }
  // Each mirror wrote one sample per row its native topic wrote.
  EXPECT_EQ(written.at("rt/omniexec/pose"), written.at("omniexec/state"));
  EXPECT_EQ(written.at("rt/omniexec/twist"), written.at("omniexec/state"));
  EXPECT_EQ(written.at("rt/omniexec/reference"), written.at("omniexec/reference"));
  EXPECT_EQ(written.at("rt/omniexec/wrench_est"), written.at("omniexec/wrench_est"));
  EXPECT_EQ(written.at("omniexec/state"), pushed.at("omniexec/state"));
  EXPECT_GE(pushed.at("omniexec/state"), 3100u);  // ticks 0..3099 at least
}

// The scheduling class of every thread of this process, by thread id.
std::map<long, int> thread_policies() {
  std::map<long, int> out;
  for (const auto& e : std::filesystem::directory_iterator("/proc/self/task")) {
    const long tid = std::stol(e.path().filename().string());
    out[tid] = sched_getscheduler(static_cast<pid_t>(tid));
  }
  return out;
}

TEST(DdsBridgeThreads, AreNotRealtimeUnderASchedFifoTickThread) {
  use_loopback();
  // The test thread plays the tick thread, as Executive::start does in a realtime run.
  sched_param sp{};
  sp.sched_priority = 10;
  if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) != 0) GTEST_SKIP() << "SCHED_FIFO not permitted here";
  const long self = syscall(SYS_gettid);
  {
    PluginLoader loader;
    Scenario sc = load_scenario(test::source_path("scenarios/hover_step.yaml"),
                                {"dds.ros2=true", "dds.domain=" + std::to_string(kDomain + 4)});
    Executive exec(sc, loader);
    exec.start("");
    const auto before = thread_policies();  // only the bridge's threads are looked at
    DdsBridge bridge(exec, sc.dds, sc.file);
    EXPECT_EQ(sched_getscheduler(0), SCHED_FIFO) << "the creating thread's policy is restored";
    int created = 0;
    for (const auto& [tid, policy] : thread_policies()) {
      if (tid == self || before.count(tid)) continue;
      ++created;
      EXPECT_EQ(policy, SCHED_OTHER) << "thread " << tid << " created by the bridge";
    }
    EXPECT_GE(created, 2) << "the writer thread and Cyclone's threads";
    exec.finish();
    bridge.close();
  }
  sp.sched_priority = 0;
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &sp);
}

// Pinned tick thread (realtime.cpu): the bridge's threads run on the other
// CPUs, never on the tick's core; the creating thread keeps its pin.
TEST(DdsBridgeThreads, StayOffAPinnedTickThreadsCpu) {
  use_loopback();
  if (sysconf(_SC_NPROCESSORS_ONLN) < 2) GTEST_SKIP() << "one CPU: nowhere else to run";
  cpu_set_t saved;
  ASSERT_EQ(pthread_getaffinity_np(pthread_self(), sizeof saved, &saved), 0);
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(1, &one);
  if (pthread_setaffinity_np(pthread_self(), sizeof one, &one) != 0) GTEST_SKIP() << "cannot pin to CPU 1";
  const long self = syscall(SYS_gettid);
  {
    PluginLoader loader;
    Scenario sc = load_scenario(test::source_path("scenarios/hover_step.yaml"),
                                {"dds.domain=" + std::to_string(kDomain + 5)});
    Executive exec(sc, loader);
    exec.start("");
    std::set<long> before;
    for (const auto& [tid, policy] : thread_policies()) before.insert(tid);
    DdsBridge bridge(exec, sc.dds, sc.file);
    cpu_set_t now;
    ASSERT_EQ(pthread_getaffinity_np(pthread_self(), sizeof now, &now), 0);
    EXPECT_TRUE(CPU_EQUAL(&now, &one)) << "the creating thread's pin is restored";
    int created = 0;
    for (const auto& [tid, policy] : thread_policies()) {
      if (tid == self || before.count(tid)) continue;
      ++created;
      cpu_set_t set;
      ASSERT_EQ(sched_getaffinity(static_cast<pid_t>(tid), sizeof set, &set), 0);
      EXPECT_FALSE(CPU_ISSET(1, &set)) << "thread " << tid << " created by the bridge may run on the tick's CPU";
      EXPECT_GT(CPU_COUNT(&set), 0);
    }
    EXPECT_GE(created, 2) << "the writer thread and Cyclone's threads";
    exec.finish();
    bridge.close();
  }
  pthread_setaffinity_np(pthread_self(), sizeof saved, &saved);
}

TEST(DdsRos2, Refusals) {
  use_loopback();
  const dds_entity_t pp = dds_create_participant(kDomain + 2, nullptr, nullptr);
  ASSERT_GT(pp, 0);
  {
    Ros2Topics ros2(pp);
    EXPECT_EQ(ros2.add("actuator_command", SignalType::ActuatorCommand, "x.yaml"), nullptr);  // no mapping
    ASSERT_NE(ros2.add("state", SignalType::State, "x.yaml"), nullptr);
    try {
      ros2.add("pose", SignalType::Reference, "x.yaml:3");  // would be rt/omniexec/pose too
      FAIL() << "expected a refusal";
    } catch (const ScenarioError& e) {
      EXPECT_STREQ(e.what(),
                   "x.yaml:3: dds.ros2: ROS 2 topic 'rt/omniexec/pose' of dds.topics.pose is already the mirror "
                   "of dds.topics.state; rename one of them");
    }
  }
  dds_delete(pp);
  try {
    load_scenario(test::source_path("scenarios/hover_step.yaml"), {"dds.ros2=maybe"});
    FAIL() << "expected a refusal";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("dds.ros2: expected true or false, got 'maybe'"), std::string::npos)
        << e.what();
  }
  auto refused = [](const std::string& set, const std::string& want) {
    try {
      load_scenario(test::source_path("scenarios/hover_step.yaml"), {set});
      ADD_FAILURE() << "accepted " << set;
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
    }
  };
  refused("dds.ros2={enabled: false, clock: true}", "dds.ros2.clock: needs the mirrors on");
  refused("dds.ros2={prefix: omniexec}", "dds.ros2.prefix: 'omniexec' is not a ROS 2 name");
  refused("dds.ros2={prefix: /uav1/}", "dds.ros2.prefix: '/uav1/' is not a ROS 2 name");
  refused("dds.ros2={prefix: /uav1//omniexec}", "is not a ROS 2 name");
  refused("dds.ros2={prefix: /1uav}", "is not a ROS 2 name");
  refused("dds.ros2={prefix: /uav-1}", "is not a ROS 2 name");
  refused("dds.ros2={frames: {world: /map}}", "dds.ros2.frames.world: '/map' is not a frame id");
  refused("dds.ros2={frames: {body: ''}}", "dds.ros2.frames.body: '' is not a frame id");
  refused("dds.ros2={frames: {odom: odom}}", "dds.ros2.frames.odom: unknown key (allowed: ");
  refused("dds.ros2={colour: red}", "dds.ros2.colour: unknown key (allowed: ");
  const Scenario ok = load_scenario(test::source_path("scenarios/hover_step.yaml"),
                                    {"dds.ros2={prefix: /uav1/omniexec, frames: {world: map, body: uav1/base_link}}"});
  EXPECT_TRUE(ok.dds.ros2.enabled);
  EXPECT_FALSE(ok.dds.ros2.clock);
  EXPECT_EQ(ok.dds.ros2.prefix, "/uav1/omniexec");
  EXPECT_EQ(ok.dds.ros2.world_frame, "map");
  EXPECT_EQ(ok.dds.ros2.body_frame, "uav1/base_link");
  EXPECT_EQ(ok.dds.ros2.joystick_frame, "joystick");
  EXPECT_TRUE(load_scenario(test::source_path("scenarios/hover_step.yaml"), {"dds.ros2=true"}).dds.ros2.enabled);
}

// dds.ros2.prefix and dds.ros2.frames: the names and frame ids a second
// vehicle on the same ROS graph needs, on real writers read by a reader of
// its own IDL copy.
TEST(DdsRos2, PrefixAndFrameIdsAreConfigurable) {
  use_loopback();
  const auto names = ros2_topics_for("state", SignalType::State, "/uav1/omniexec");
  ASSERT_EQ(names.size(), 2u);
  EXPECT_EQ(names[0].topic, "rt/uav1/omniexec/pose");
  EXPECT_EQ(names[1].topic, "rt/uav1/omniexec/twist");
  EXPECT_EQ(ros2_topics_for("wrench_est", SignalType::Wrench, "/uav1")[0].topic, "rt/uav1/wrench_est");
  const dds_entity_t pp = dds_create_participant(kDomain + 3, nullptr, nullptr);
  ASSERT_GT(pp, 0);
  Ros2Config cfg;
  cfg.enabled = true;
  cfg.prefix = "/uav1/omniexec";
  cfg.world_frame = "map";
  cfg.body_frame = "uav1/base_link";
  Ros2Topics ros2(pp, cfg);
  Ros2Mirror* state = ros2.add("state", SignalType::State, "test");
  ASSERT_NE(state, nullptr);
  const dds_entity_t pose_rd = ros_reader(pp, &geometry_msgs_msg_dds__PoseStamped__desc, "rt/uav1/omniexec/pose");
  const dds_entity_t twist_rd = ros_reader(pp, &geometry_msgs_msg_dds__TwistStamped__desc, "rt/uav1/omniexec/twist");
  for (int i = 0; i < 200 && !ros2.matched(1); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(ros2.matched(1));
  // State: p, q (w x y z), v_W, w_B.
  const double s[13] = {1, 2, 3, 1, 0, 0, 0, 0.5, 0, 0, 0, 0, 0.1};
  state->write(0.25, s, dds_time());
  std::vector<Pose> poses;
  std::vector<std::string> twist_frames;
  for (int i = 0; i < 200 && (poses.empty() || twist_frames.empty()); ++i) {
    for (auto& p : take_all<geometry_msgs_msg_dds__PoseStamped_, Pose>(pose_rd, to_pose)) poses.push_back(p);
    for (auto& f : take_all<geometry_msgs_msg_dds__TwistStamped_, std::string>(
             twist_rd, [](const auto& t) { return std::string(t.header.frame_id ? t.header.frame_id : ""); })) {
      twist_frames.push_back(f);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(poses.size(), 1u);
  EXPECT_EQ(poses[0].frame, "map");
  EXPECT_EQ(poses[0].ns, 250000000);
  EXPECT_NEAR(poses[0].p[2], 3.0, kTol);
  ASSERT_EQ(twist_frames.size(), 1u);
  EXPECT_EQ(twist_frames[0], "uav1/base_link");
  // A wrench's frame follows its `frame` field (1: B, 0: W); the Joy's is the joystick's.
  cfg.joystick_frame = "uav1/rc";
  Ros2Topics ros2b(pp, cfg);
  Ros2Mirror* wrench = ros2b.add("wrench_est", SignalType::Wrench, "test");
  Ros2Mirror* sticks = ros2b.add("sticks", SignalType::Sticks, "test");
  ASSERT_NE(wrench, nullptr);
  ASSERT_NE(sticks, nullptr);
  const dds_entity_t wr_rd = ros_reader(pp, &geometry_msgs_msg_dds__WrenchStamped__desc, "rt/uav1/omniexec/wrench_est");
  const dds_entity_t joy_rd = ros_reader(pp, &sensor_msgs_msg_dds__Joy__desc, "rt/uav1/omniexec/sticks");
  for (int i = 0; i < 200 && !ros2b.matched(1); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(ros2b.matched(1));
  // Wrench: f[3], tau[3], frame.
  const double in_body[7] = {1, 0, 0, 0, 0, 0, 1}, in_world[7] = {0, 1, 0, 0, 0, 0, 0};
  const double stick[11] = {0.1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1};
  wrench->write(0.5, in_body, dds_time());
  wrench->write(0.501, in_world, dds_time());
  sticks->write(0.5, stick, dds_time());
  std::vector<std::string> wrench_frames, joy_frames;
  auto frame_of = [](const auto& m) { return std::string(m.header.frame_id ? m.header.frame_id : ""); };
  for (int i = 0; i < 200 && (wrench_frames.size() < 2 || joy_frames.empty()); ++i) {
    for (auto& f : take_all<geometry_msgs_msg_dds__WrenchStamped_, std::string>(wr_rd, frame_of)) wrench_frames.push_back(f);
    for (auto& f : take_all<sensor_msgs_msg_dds__Joy_, std::string>(joy_rd, frame_of)) joy_frames.push_back(f);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(wrench_frames, (std::vector<std::string>{"uav1/base_link", "map"}));
  EXPECT_EQ(joy_frames, (std::vector<std::string>{"uav1/rc"}));
  dds_delete(pp);
}

}  // namespace
}  // namespace omniexec
