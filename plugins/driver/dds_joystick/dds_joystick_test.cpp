// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// dds_joystick through the real loader (PluginHarness), against writers and
// readers written straight on the Cyclone C API in this process, on
// loopback: ports and refusals; a good sample passes verbatim; malformed
// samples (NaN, inf, beyond each limit, valid not 0/1, repeated seq) are
// rejected, counted and never reach the sticks port; the failsafe on
// silence (timeout), on a missed deadline and on a lost writer
// (liveliness), each with its reason bit, its event on omniexec/events and
// its resume; the feedback torques written back; step() does not allocate.
// Waits are bounded (10 s) polls; nothing asserts a wall-clock duration.
#include <dds/dds.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <thread>
#include <vector>

#include "omniexec/dds_pairing.hpp"
#include "omniexec/plugin_harness.hpp"
#include "omniexec_signals.h"
#include "support/alloc_counter.hpp"
#include "support/dds_event_reader.hpp"

namespace omniexec {
namespace {

using omniexec::PluginHarness;

// 120..133: no other DDS test uses them (dds_test 41.., dds_ros2_test 61..,
// remote_joystick_test 61..68, dds_monitor_test 71..), and this test is not
// in their RESOURCE_LOCK: ctest -j runs it beside them.
constexpr int kDomain = 120;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// loopback.xml with a discovery tag of this process's id: another test
// program on the same domain (ctest -j, another checkout's run) is not
// discovered (as tests/support/dds_isolation.hpp does for the others).
void use_loopback() {
  const std::string uri = "file://" OMNIEXEC_DDS_LOOPBACK_XML ",<Discovery><Tag>omniexec-test-" +
                          std::to_string(::getpid()) + "</Tag></Discovery>";
  setenv("CYCLONEDDS_URI", uri.c_str(), 1);
}

// The test's defaults (failsafe_timeout, deadline, lease 0.3 s), each
// replaced by `extra`'s value of the same key.
std::string params(int domain, const std::string& extra = "") {
  std::string p = "{domain: " + std::to_string(domain);
  for (const char* k : {"failsafe_timeout", "deadline", "lease"}) {
    if (extra.find(std::string(k) + ":") == std::string::npos) p += ", " + std::string(k) + ": 0.3";
  }
  return p + (extra.empty() ? "" : ", " + extra) + "}";
}

// A joystick as omniexec-joystick is one: a participant and a sticks writer
// offering what the plugin requests (reliable, deadline, automatic liveliness).
struct Joystick {
  dds_entity_t pp = 0, topic = 0, writer = 0;
  std::uint64_t seq = 0;
  explicit Joystick(int domain, double deadline = 0.3, double lease = 0.3,
                    const char* name = "omniexec/joystick/sticks") {
    pp = dds_create_participant(domain, nullptr, nullptr);
    EXPECT_GT(pp, 0);
    topic = dds_create_topic(pp, &omniexec_dds_Sticks_desc, name, nullptr, nullptr);
    EXPECT_GT(topic, 0);
    open_writer(deadline, lease);
  }
  ~Joystick() { dds_delete(pp); }
  void open_writer(double deadline = 0.3, double lease = 0.3) {
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
    dds_qset_deadline(q, static_cast<dds_duration_t>(deadline * 1e9));
    dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, static_cast<dds_duration_t>(lease * 1e9));
    writer = dds_create_writer(pp, topic, q, nullptr);
    dds_delete_qos(q);
    EXPECT_GT(writer, 0);
    seq = 0;
  }
  void close_writer() {
    dds_delete(writer);
    writer = 0;
  }
  bool matched() const {
    dds_publication_matched_status_t st{};
    return dds_get_publication_matched_status(writer, &st) == DDS_RETCODE_OK && st.current_count > 0;
  }
  static omniexec_dds_Sticks good() {
    omniexec_dds_Sticks s{};
    s.left[0] = 0.1;
    s.left[1] = -0.2;
    s.right[0] = 0.3;
    s.right[1] = -0.4;
    s.body[0] = 0.05;
    s.body[1] = -0.06;
    s.rate[0] = 1.0;
    s.rate[1] = -2.0;
    s.rate[2] = 3.0;
    s.rate[3] = -4.0;
    s.valid = 1.0;
    return s;
  }
  // Writes `s` with the next seq (or the given one).
  void write(omniexec_dds_Sticks s, std::uint64_t force_seq = 0) {
    s.seq = force_seq != 0 ? force_seq : ++seq;
    if (force_seq > seq) seq = force_seq;
    timespec ts{};
    clock_gettime(CLOCK_REALTIME, &ts);
    s.stamp_ns = static_cast<long long>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
    if (s.t == 0.0) s.t = static_cast<double>(s.seq) * 0.01;  // a spoiled t is kept
    s.tick = static_cast<long long>(s.seq);
    ASSERT_EQ(dds_write(writer, &s), DDS_RETCODE_OK);
  }
};

// Steps the harness (1 ms apart) until pred() holds; false after 10 s.
bool step_until(PluginHarness& h, const std::function<bool()>& pred, const std::function<void()>& each = {}) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (std::chrono::steady_clock::now() < end) {
    h.step();
    if (each) each();
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

double out(PluginHarness& h, const char* port) { return h.output<Scalar>(port).value; }

bool same_as(const Sticks& s, const omniexec_dds_Sticks& d) {
  for (int j = 0; j < 2; ++j) {
    if (s.left[j] != d.left[j] || s.right[j] != d.right[j] || s.body[j] != d.body[j]) return false;
  }
  for (int j = 0; j < 4; ++j) {
    if (s.rate[j] != d.rate[j]) return false;
  }
  return s.valid == d.valid;
}

bool failsafe_output(const Sticks& s) {
  const Sticks zero{};
  return std::memcmp(&s, &zero, sizeof s) == 0;
}

using EventReader = test::DdsEventReader;

// Another executive's dds_joystick on the same vehicle id, as discovery shows
// it: a feedback writer with an executive's identity (omniexec/dds_pairing.hpp)
// that came up at `since_ns`. It writes nothing.
struct OtherExecutive {
  dds_entity_t pp = 0, writer = 0;
  OtherExecutive(int domain, std::int64_t since_ns, const char* topic = "omniexec/joystick/feedback") {
    pp = dds_create_participant(domain, nullptr, nullptr);
    const dds_entity_t t = dds_create_topic(pp, &omniexec_dds_HapticFeedback_desc, topic, nullptr, nullptr);
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_pairing::Peer p = dds_pairing::self(dds_pairing::kRoleExecutive, "", since_ns);
    p.pid += 100000;  // another process, as far as the identity goes
    dds_pairing::set_identity(q, p);
    writer = dds_create_writer(pp, t, q, nullptr);
    dds_delete_qos(q);
    EXPECT_GT(writer, 0);
  }
  ~OtherExecutive() { close(); }
  void close() {
    if (pp > 0) dds_delete(pp);
    pp = 0;
  }
};

std::int64_t realtime_ns() { return dds_pairing::realtime_now_ns(); }

// Feedback samples received on `reader` since the last call.
int feedback_count(dds_entity_t reader) {
  int n = 0;
  omniexec_dds_HapticFeedback got{};
  void* p = &got;
  dds_sample_info_t info;
  while (dds_take(reader, &p, &info, 1, 1) > 0) n += info.valid_data ? 1 : 0;
  return n;
}

TEST(DdsJoystick, DescribesItsPortsAndDefaults) {
  use_loopback();
  PluginHarness h("dds_joystick", params(kDomain));
  EXPECT_STREQ(h.descriptor().name, "dds_joystick");
  EXPECT_STREQ(h.descriptor().category, "driver");
  const auto& outs = h.spec().outputs();
  ASSERT_FALSE(outs.empty());
  EXPECT_EQ(outs[0].name, "sticks");
  EXPECT_EQ(outs[0].type, SignalType::Sticks);
  ASSERT_EQ(h.spec().inputs().size(), 1u);
  EXPECT_EQ(h.spec().inputs()[0].name, "haptic_feedback");
  EXPECT_TRUE(h.spec().inputs()[0].optional);
  h.configure();
  h.activate();
  h.step();
  // Before any sample: failsafe, reason "no sample yet".
  EXPECT_TRUE(failsafe_output(h.output<Sticks>("sticks")));
  EXPECT_EQ(out(h, "link_lost"), 1.0);
  EXPECT_EQ(out(h, "failsafe_reason"), omniexec_dds_kFailsafeNoSample);
  EXPECT_EQ(out(h, "failsafe_entries"), 0.0);
  EXPECT_EQ(out(h, "resumes"), 0.0);
  EXPECT_EQ(out(h, "sample_age"), -1.0);
}

TEST(DdsJoystick, RefusesBadParameters) {
  use_loopback();
  auto refused = [](const std::string& p, const std::string& want) {
    try {
      PluginHarness h("dds_joystick", p);
      h.configure();
      ADD_FAILURE() << "accepted " << p;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
    }
  };
  refused(params(kDomain, "liveliness: bogus"), "'bogus' is not one of automatic, manual_by_participant (parameter 'liveliness' of plugin dds_joystick)");
  refused(params(kDomain, "config: no_such.xml"), "config = 'no_such.xml': no such file");
  refused(params(kDomain, "feedback_topic: omniexec/joystick/sticks"),
          "sticks_topic and feedback_topic are both 'omniexec/joystick/sticks'");
  refused(params(kDomain, "failsafe_timeout: 0"), "failsafe_timeout");
  refused(params(kDomain, "domain: 231"), "domain");
  refused(params(kDomain, "vehicle_id: 'a/b'"), "vehicle_id = 'a/b' is not a vehicle id");
  refused(params(kDomain, "vehicle_id: joystick"), "vehicle_id = 'joystick' is not a vehicle id");
  {
    // A domain already running in this process, brought up by an omniexec
    // component (here another dds_joystick with the shipped loopback.xml; in
    // a run, the DDS bridge) cannot take another file: Cyclone reads its
    // configuration once per domain and process. The same file is accepted,
    // and so is the other file on another domain.
    const std::string other = (std::filesystem::temp_directory_path() / "dds_joystick_other.xml").string();
    std::filesystem::copy_file(OMNIEXEC_DDS_LOOPBACK_XML, other, std::filesystem::copy_options::overwrite_existing);
    PluginHarness first("dds_joystick", params(kDomain + 9, "config: " OMNIEXEC_DDS_LOOPBACK_XML));
    first.configure();
    refused(params(kDomain + 9, "config: " + other),
            "config = '" + other + "' cannot apply: DDS domain " + std::to_string(kDomain + 9) +
                " already runs in this process with CYCLONEDDS_URI=file://" OMNIEXEC_DDS_LOOPBACK_XML);
    PluginHarness same("dds_joystick", params(kDomain + 9, "config: " OMNIEXEC_DDS_LOOPBACK_XML ", sticks_topic: s2, feedback_topic: f2"));
    EXPECT_NO_THROW(same.configure());
    PluginHarness elsewhere("dds_joystick", params(kDomain + 10, "config: " + other));
    EXPECT_NO_THROW(elsewhere.configure());
    use_loopback();
  }
}

TEST(DdsJoystick, MalformedSamplesAreRejectedCountedAndNeverReachTheSticks) {
  use_loopback();
  PluginHarness h("dds_joystick", params(kDomain + 1, "failsafe_timeout: 5, deadline: 5, lease: 5"));
  h.configure();
  h.activate();
  Joystick js(kDomain + 1, 5.0, 5.0);
  ASSERT_TRUE(step_until(h, [&] { return js.matched(); }));
  const omniexec_dds_Sticks good = Joystick::good();
  js.write(good);
  ASSERT_TRUE(step_until(h, [&] { return out(h, "samples_ok") == 1.0; }));
  h.step();
  const Sticks& s = h.output<Sticks>("sticks");
  EXPECT_TRUE(same_as(s, good));
  EXPECT_EQ(out(h, "link_lost"), 0.0);
  EXPECT_EQ(out(h, "resumes"), 1.0);

  struct Bad {
    const char* what;
    std::function<void(omniexec_dds_Sticks&)> spoil;
    const char* counter;
  };
  const double over_stick = 1000.0 * 2.0 * 3.14159265358979323846 / 4096.0 + 1e-9;
  const std::vector<Bad> bad = {
      {"NaN left.x", [](auto& x) { x.left[0] = kNaN; }, "samples_non_finite"},
      {"inf rate.ry", [](auto& x) { x.rate[3] = -kInf; }, "samples_non_finite"},
      {"NaN valid", [](auto& x) { x.valid = kNaN; }, "samples_non_finite"},
      {"NaN t", [](auto& x) { x.t = kNaN; }, "samples_non_finite"},
      {"right.y beyond stick_limit", [&](auto& x) { x.right[1] = -over_stick; }, "samples_out_of_range"},
      {"body roll beyond pi/2", [](auto& x) { x.body[0] = 1.5708; }, "samples_out_of_range"},
      {"rate beyond 100 rad/s", [](auto& x) { x.rate[0] = 100.5; }, "samples_out_of_range"},
      {"valid 0.5", [](auto& x) { x.valid = 0.5; }, "samples_out_of_range"},
  };
  double expected_nf = 0, expected_range = 0;
  for (const auto& b : bad) {
    omniexec_dds_Sticks x = good;
    x.left[1] = 0.7;  // a value the good sample does not have: it must never show
    b.spoil(x);
    if (std::string(b.counter) == "samples_non_finite") ++expected_nf;
    else ++expected_range;
    const double nf = expected_nf, rg = expected_range;
    js.write(x);
    const bool counted = step_until(
        h,
        [&] { return out(h, "samples_non_finite") >= nf && out(h, "samples_out_of_range") >= rg; },
        [&] { ASSERT_TRUE(same_as(s, good)) << b.what << " reached the sticks port"; });
    ASSERT_TRUE(counted) << b.what << ": not counted";
  }
  // Exact counts, and not one of them accepted.
  EXPECT_EQ(out(h, "samples_ok"), 1.0);
  EXPECT_EQ(out(h, "samples_non_finite"), expected_nf);
  EXPECT_EQ(out(h, "samples_out_of_range"), expected_range);
}

TEST(DdsJoystick, RepeatedOrOldSequenceNumbersAreRejected) {
  use_loopback();
  PluginHarness h("dds_joystick", params(kDomain + 2, "failsafe_timeout: 5, deadline: 5, lease: 5"));
  h.configure();
  h.activate();
  Joystick js(kDomain + 2, 5.0, 5.0);
  ASSERT_TRUE(step_until(h, [&] { return js.matched(); }));
  omniexec_dds_Sticks a = Joystick::good();
  js.write(a, 5);
  ASSERT_TRUE(step_until(h, [&] { return out(h, "samples_ok") == 1.0; }));
  omniexec_dds_Sticks b = a;
  b.left[0] = 0.9;
  js.write(b, 5);  // repeated
  js.write(b, 3);  // older
  ASSERT_TRUE(step_until(h, [&] { return out(h, "samples_out_of_order") == 2.0; },
                         [&] { ASSERT_TRUE(same_as(h.output<Sticks>("sticks"), a)); }));
  js.write(b, 6);
  ASSERT_TRUE(step_until(h, [&] { return out(h, "samples_ok") == 2.0; }));
  h.step();
  EXPECT_TRUE(same_as(h.output<Sticks>("sticks"), b));
  // A new writer (a restarted joystick) starts again at seq 1: accepted.
  js.close_writer();
  js.open_writer(5.0, 5.0);
  ASSERT_TRUE(step_until(h, [&] { return js.matched(); }));
  // It writes on at its rate, as a joystick does: samples that arrive before
  // the reader has learnt that the old writer is gone are another writer's
  // (samples_unpaired), the first after that is taken although its seq is low.
  std::uint64_t seq = 1;
  js.write(a, seq);
  ASSERT_TRUE(step_until(h, [&] { return out(h, "samples_ok") >= 3.0; }, [&] {
    if (out(h, "samples_ok") < 3.0) js.write(a, ++seq);
  })) << "ok " << out(h, "samples_ok") << ", unpaired " << out(h, "samples_unpaired") << ", out of order "
      << out(h, "samples_out_of_order") << ", stale " << out(h, "samples_stale") << ", writers " << out(h, "writers")
      << ", range " << out(h, "samples_out_of_range") << ", written " << seq;
  EXPECT_EQ(out(h, "samples_out_of_order"), 2.0);
}

TEST(DdsJoystick, FailsafeOnSilenceAndOnALostWriterWithEventsAndResume) {
  use_loopback();
  const int dom = kDomain + 3;
  EventReader events(dom);
  PluginHarness h("dds_joystick", params(dom, "deadline: 10, lease: 10"));  // timeout 0.3 s acts first
  h.configure();
  h.activate();
  Joystick js(dom, 10.0, 10.0);
  ASSERT_TRUE(step_until(h, [&] { return js.matched(); }));
  std::atomic<bool> writing{true}, quit{false};
  std::thread feeder([&] {
    while (!quit.load()) {
      if (writing.load() && js.writer > 0) js.write(Joystick::good());
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });
  // The invariant: valid = 1 only with a sample younger than the timeout.
  auto invariant = [&] {
    if (out(h, "link_lost") == 0.0) {
      ASSERT_LE(out(h, "sample_age"), 0.3);
      ASSERT_EQ(h.output<Sticks>("sticks").valid, 1.0);
    } else {
      ASSERT_TRUE(failsafe_output(h.output<Sticks>("sticks")));
    }
  };
  ASSERT_TRUE(step_until(h, [&] { return out(h, "link_lost") == 0.0; }, invariant));
  EXPECT_EQ(out(h, "resumes"), 1.0);
  // Silence (the writer stays): timeout.
  writing = false;
  ASSERT_TRUE(step_until(h, [&] { return out(h, "link_lost") == 1.0; }, invariant));
  EXPECT_EQ(out(h, "failsafe_reason"), omniexec_dds_kFailsafeTimeout);
  EXPECT_GT(out(h, "sample_age"), 0.3);
  EXPECT_EQ(out(h, "failsafe_entries"), 1.0);
  // Samples again: resume.
  writing = true;
  ASSERT_TRUE(step_until(h, [&] { return out(h, "link_lost") == 0.0; }, invariant));
  EXPECT_EQ(out(h, "resumes"), 2.0);
  // The writer goes away (as a joystick process that exits): liveliness.
  writing = false;
  quit = true;
  feeder.join();
  js.close_writer();
  ASSERT_TRUE(step_until(h, [&] { return out(h, "link_lost") == 1.0; }, invariant));
  EXPECT_NE(static_cast<int>(out(h, "failsafe_reason")) & omniexec_dds_kFailsafeLiveliness, 0)
      << out(h, "failsafe_reason");
  EXPECT_EQ(out(h, "failsafe_entries"), 2.0);
  EXPECT_EQ(out(h, "liveliness_lost"), 1.0);
  // The events, in order, on omniexec/events (reliable).
  std::vector<omniexec_dds_RunEvent> ev;
  step_until(h, [&] {
    events.take(ev);
    return ev.size() >= 4;
  });
  ASSERT_EQ(ev.size(), 4u);
  EXPECT_EQ(ev[0].kind, omniexec_dds_kEventJoystickResume);
  EXPECT_EQ(ev[1].kind, omniexec_dds_kEventJoystickFailsafe);
  EXPECT_EQ(ev[1].status, omniexec_dds_kFailsafeTimeout);
  EXPECT_EQ(ev[2].kind, omniexec_dds_kEventJoystickResume);
  EXPECT_EQ(ev[3].kind, omniexec_dds_kEventJoystickFailsafe);
  EXPECT_NE(ev[3].status & omniexec_dds_kFailsafeLiveliness, 0);
  for (std::size_t i = 1; i < ev.size(); ++i) EXPECT_GT(ev[i].tick, ev[i - 1].tick);
}

TEST(DdsJoystick, FailsafeOnAMissedDeadline) {
  use_loopback();
  const int dom = kDomain + 4;
  // Deadline 50 ms, timeout and lease long: the deadline acts first.
  PluginHarness h("dds_joystick", "{domain: " + std::to_string(dom) +
                                       ", failsafe_timeout: 5, deadline: 0.05, lease: 10}");
  h.configure();
  h.activate();
  Joystick js(dom, 0.05, 10.0);
  ASSERT_TRUE(step_until(h, [&] { return js.matched(); }));
  js.write(Joystick::good());
  ASSERT_TRUE(step_until(h, [&] { return out(h, "link_lost") == 0.0; }));
  // Nothing more: after 50 ms the reader's deadline is missed.
  ASSERT_TRUE(step_until(h, [&] { return out(h, "link_lost") == 1.0; }));
  EXPECT_EQ(out(h, "failsafe_reason"), omniexec_dds_kFailsafeDeadline);
  EXPECT_GE(out(h, "deadline_missed"), 1.0);
  js.write(Joystick::good());
  ASSERT_TRUE(step_until(h, [&] { return out(h, "link_lost") == 0.0; }));
  EXPECT_EQ(out(h, "resumes"), 2.0);
}

TEST(DdsJoystick, ManualLivelinessLostWhenTheWriterStopsAsserting) {
  // A joystick process that hangs (alive, its participant still there, but
  // its loop no longer asserting): manual_by_participant liveliness with a
  // 0.2 s lease notices it while timeout and deadline are long.
  use_loopback();
  const int dom = kDomain + 8;
  PluginHarness h("dds_joystick", "{domain: " + std::to_string(dom) +
                                       ", failsafe_timeout: 5, deadline: 5, liveliness: manual_by_participant, "
                                       "lease: 0.2}");
  h.configure();
  h.activate();
  const dds_entity_t pp = dds_create_participant(dom, nullptr, nullptr);
  const dds_entity_t tp = dds_create_topic(pp, &omniexec_dds_Sticks_desc, "omniexec/joystick/sticks", nullptr, nullptr);
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_deadline(q, DDS_SECS(5));
  dds_qset_liveliness(q, DDS_LIVELINESS_MANUAL_BY_PARTICIPANT, DDS_MSECS(200));
  const dds_entity_t wr = dds_create_writer(pp, tp, q, nullptr);
  dds_delete_qos(q);
  ASSERT_GT(wr, 0);
  ASSERT_TRUE(step_until(h, [&] {
    dds_publication_matched_status_t st{};
    return dds_get_publication_matched_status(wr, &st) == DDS_RETCODE_OK && st.current_count > 0;
  }));
  omniexec_dds_Sticks x = Joystick::good();
  x.seq = 1;
  ASSERT_EQ(dds_write(wr, &x), DDS_RETCODE_OK);
  ASSERT_TRUE(step_until(h, [&] { return out(h, "link_lost") == 0.0; }, [&] { dds_assert_liveliness(pp); }));
  // Asserting, without new samples, for a while: it stays live (lease 0.2 s).
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(600);
  while (std::chrono::steady_clock::now() < until) {
    dds_assert_liveliness(pp);
    h.step();
    ASSERT_EQ(out(h, "link_lost"), 0.0) << "failsafe while the writer asserts its liveliness";
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  // No more assertions: lost after the lease.
  ASSERT_TRUE(step_until(h, [&] { return out(h, "link_lost") == 1.0; }));
  EXPECT_EQ(out(h, "failsafe_reason"), omniexec_dds_kFailsafeLiveliness);
  EXPECT_EQ(out(h, "liveliness_lost"), 1.0);
  // Asserting again (a sample asserts too): live again.
  x.seq = 2;
  ASSERT_EQ(dds_write(wr, &x), DDS_RETCODE_OK);
  ASSERT_TRUE(step_until(h, [&] { return out(h, "link_lost") == 0.0; }, [&] { dds_assert_liveliness(pp); }));
  EXPECT_EQ(out(h, "resumes"), 2.0);
  dds_delete(pp);
}

TEST(DdsJoystick, SourceInvalidIsAFailsafe) {
  use_loopback();
  const int dom = kDomain + 5;
  PluginHarness h("dds_joystick", params(dom, "failsafe_timeout: 5, deadline: 5, lease: 5"));
  h.configure();
  h.activate();
  Joystick js(dom, 5.0, 5.0);
  ASSERT_TRUE(step_until(h, [&] { return js.matched(); }));
  omniexec_dds_Sticks s = Joystick::good();
  s.valid = 0.0;  // the remote's own device link is down
  js.write(s);
  ASSERT_TRUE(step_until(h, [&] { return out(h, "samples_ok") == 1.0; }));
  h.step();
  EXPECT_EQ(out(h, "link_lost"), 1.0);
  EXPECT_EQ(out(h, "failsafe_reason"), omniexec_dds_kFailsafeSourceInvalid);
  EXPECT_TRUE(failsafe_output(h.output<Sticks>("sticks")));
}

TEST(DdsJoystick, WritesTheFeedbackTorquesBack) {
  use_loopback();
  const int dom = kDomain + 6;
  PluginHarness h("dds_joystick", params(dom));
  h.configure();
  h.activate();
  const dds_entity_t pp = dds_create_participant(dom, nullptr, nullptr);
  const dds_entity_t t =
      dds_create_topic(pp, &omniexec_dds_HapticFeedback_desc, "omniexec/joystick/feedback", nullptr, nullptr);
  const dds_entity_t rd = dds_create_reader(pp, t, nullptr, nullptr);
  HapticFeedback& fb = h.input<HapticFeedback>("haptic_feedback");
  fb.tau[0] = 0.1;
  fb.tau[1] = -0.2;
  fb.tau[2] = 0.3;
  fb.tau[3] = -0.4;
  omniexec_dds_HapticFeedback got{};
  auto received = [&] {
    void* p = &got;
    dds_sample_info_t info;
    while (dds_take(rd, &p, &info, 1, 1) > 0) {
      if (info.valid_data && got.tau[0] == fb.tau[0] && got.tau[3] == fb.tau[3]) return true;
    }
    return false;
  };
  ASSERT_TRUE(step_until(h, received));
  EXPECT_EQ(got.tau[1], -0.2);
  EXPECT_EQ(got.tau[2], 0.3);
  EXPECT_GT(got.seq, 0u);
  EXPECT_GT(out(h, "feedback_sent"), 0.0);
  // Non-finite: counted, sent as no torque on that axis.
  fb.tau[0] = kNaN;
  fb.tau[3] = 0.25;
  ASSERT_TRUE(step_until(h, [&] {
    void* p = &got;
    dds_sample_info_t info;
    while (dds_take(rd, &p, &info, 1, 1) > 0) {
      if (info.valid_data && got.tau[3] == 0.25) return true;
    }
    return false;
  }));
  EXPECT_EQ(got.tau[0], 0.0);
  EXPECT_GE(out(h, "feedback_non_finite"), 1.0);
  dds_delete(pp);
}

TEST(DdsJoystick, StepDoesNotAllocate) {
  use_loopback();
  const int dom = kDomain + 7;
  PluginHarness h("dds_joystick", params(dom));
  h.configure();
  h.activate();
  Joystick js(dom);
  ASSERT_TRUE(step_until(h, [&] { return js.matched(); }));
  std::atomic<bool> quit{false};
  std::thread feeder([&] {
    while (!quit.load()) {
      js.write(Joystick::good());
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  ASSERT_TRUE(step_until(h, [&] { return out(h, "link_lost") == 0.0; }));
  HapticFeedback& fb = h.input<HapticFeedback>("haptic_feedback");
  fb.tau[1] = 0.1;
  test::g_allocations = 0;
  long steps = 0;
  test::t_counting = true;
  for (; steps < 3000; ++steps) {
    h.task()->step(StepContext{steps, steps * 1e-3, 1e-3});
    if (steps % 500 == 0) fb.tau[0] = kNaN;  // the non-finite path too
    if (steps % 500 == 1) fb.tau[0] = 0.0;
    if (steps % 100 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));  // let samples land
  }
  test::t_counting = false;
  quit = true;
  feeder.join();
  EXPECT_EQ(test::g_allocations.load(), 0) << "allocations in dds_joystick's step() over 3000 steps";
  EXPECT_GT(out(h, "samples_ok"), 0.0);
  // An executive that started first appears on the vehicle id: this one
  // holds (reason 32), its step() takes that path, still without allocating.
  OtherExecutive first(dom, realtime_ns() - 60'000'000'000LL);
  ASSERT_TRUE(step_until(h, [&] { return static_cast<int>(out(h, "failsafe_reason")) & omniexec_dds_kFailsafeNotOwner; }));
  test::g_allocations = 0;
  test::t_counting = true;
  for (long k = 0; k < 1000; ++k, ++steps) {
    h.task()->step(StepContext{steps, steps * 1e-3, 1e-3});
    if (k % 100 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  test::t_counting = false;
  EXPECT_EQ(test::g_allocations.load(), 0) << "allocations in step() while another executive owns the joystick";
  EXPECT_EQ(out(h, "link_lost"), 1.0);
  EXPECT_EQ(out(h, "other_executives"), 1.0);
}

// Two executives on one vehicle id: the one that started first owns the
// joystick. This one, seeing an earlier one (a stand-in with an executive's
// identity), holds in failsafe with reason 32, takes no sample
// (samples_unpaired) and writes no feedback; when that one goes, it takes
// the joystick: samples flow, it resumes and writes feedback. A later one
// changes nothing for it (it is counted, and it holds).
TEST(DdsJoystick, HoldsWhileAnEarlierExecutiveOwnsTheVehicleIdAndTakesOverWhenItGoes) {
  use_loopback();
  const int dom = kDomain + 11;
  OtherExecutive first(dom, realtime_ns() - 60'000'000'000LL);
  PluginHarness h("dds_joystick", params(dom, "failsafe_timeout: 5, deadline: 5, lease: 5"));
  h.configure();  // waits pairing_wait (0.25 s): `first` is usually known before the first step
  h.activate();
  ASSERT_TRUE(step_until(h, [&] { return out(h, "other_executives") == 1.0; }));
  EXPECT_EQ(out(h, "failsafe_reason"), omniexec_dds_kFailsafeNoSample | omniexec_dds_kFailsafeNotOwner);
  const dds_entity_t rp = dds_create_participant(dom, nullptr, nullptr);
  const dds_entity_t ft =
      dds_create_topic(rp, &omniexec_dds_HapticFeedback_desc, "omniexec/joystick/feedback", nullptr, nullptr);
  const dds_entity_t fb = dds_create_reader(rp, ft, nullptr, nullptr);
  Joystick js(dom, 5.0, 5.0);
  ASSERT_TRUE(step_until(h, [&] { return js.matched(); }));
  js.write(Joystick::good());
  js.write(Joystick::good());
  ASSERT_TRUE(step_until(h, [&] { return out(h, "samples_unpaired") == 2.0; }));
  EXPECT_EQ(out(h, "samples_ok"), 0.0);
  EXPECT_EQ(out(h, "link_lost"), 1.0);
  EXPECT_TRUE(failsafe_output(h.output<Sticks>("sticks")));
  EXPECT_NE(static_cast<int>(out(h, "failsafe_reason")) & omniexec_dds_kFailsafeNotOwner, 0);
  // Not owner: no torque goes to the joystick (100 Hz otherwise).
  for (int i = 0; i < 200; ++i) {
    h.step();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_EQ(feedback_count(fb), 0) << "a holding executive wrote feedback";
  EXPECT_EQ(out(h, "feedback_sent"), 0.0);
  // The owner goes: this one takes the joystick.
  first.close();
  ASSERT_TRUE(step_until(h, [&] { return out(h, "other_executives") == 0.0; }));
  js.write(Joystick::good());
  ASSERT_TRUE(step_until(h, [&] { return out(h, "link_lost") == 0.0; }));
  EXPECT_EQ(out(h, "samples_ok"), 1.0);
  EXPECT_EQ(out(h, "resumes"), 1.0);
  EXPECT_EQ(out(h, "failsafe_reason"), 0.0);
  ASSERT_TRUE(step_until(h, [&] { return feedback_count(fb) > 0; }));
  // A later executive: counted; this one keeps the joystick.
  OtherExecutive later(dom, realtime_ns() + 60'000'000'000LL);
  ASSERT_TRUE(step_until(h, [&] { return out(h, "other_executives") == 1.0; }));
  js.write(Joystick::good());
  ASSERT_TRUE(step_until(h, [&] { return out(h, "samples_ok") == 2.0; }));
  h.step();
  EXPECT_EQ(out(h, "link_lost"), 0.0);
  EXPECT_EQ(out(h, "samples_unpaired"), 2.0);
  dds_delete(rp);
}

// Two joysticks on one vehicle id: the executive takes the samples of the one
// it paired with (the writer of the last accepted sample) and not the
// other's (samples_unpaired, never on the sticks port), until the paired one
// has been silent for failsafe_timeout: then the other one pairs.
TEST(DdsJoystick, TakesOnlyThePairedJoystick) {
  use_loopback();
  const int dom = kDomain + 12;
  PluginHarness h("dds_joystick", params(dom, "failsafe_timeout: 0.3, deadline: 5, lease: 5"));
  h.configure();
  h.activate();
  Joystick a(dom, 5.0, 5.0), b(dom, 5.0, 5.0);
  ASSERT_TRUE(step_until(h, [&] { return a.matched() && b.matched(); }));
  const omniexec_dds_Sticks sa = Joystick::good();
  omniexec_dds_Sticks sb = Joystick::good();
  sb.right[1] = 0.77;  // b's mark
  a.write(sa);
  ASSERT_TRUE(step_until(h, [&] { return out(h, "samples_ok") == 1.0; }));
  for (int i = 0; i < 3; ++i) {
    b.write(sb);
    a.write(sa);
  }
  ASSERT_TRUE(step_until(h, [&] { return out(h, "samples_unpaired") == 3.0 && out(h, "samples_ok") == 4.0; },
                         [&] { ASSERT_TRUE(same_as(h.output<Sticks>("sticks"), sa)) << "b reached the sticks"; }));
  EXPECT_EQ(out(h, "writers"), 2.0);
  // a goes silent: after failsafe_timeout b pairs and flies.
  std::atomic<bool> quit{false};
  std::thread feeder([&] {
    while (!quit.load()) {
      b.write(sb);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });
  const bool paired_b = step_until(h, [&] { return h.output<Sticks>("sticks").right[1] == 0.77; });
  quit = true;
  feeder.join();
  ASSERT_TRUE(paired_b);
  EXPECT_EQ(out(h, "link_lost"), 0.0);
  EXPECT_GE(out(h, "failsafe_entries"), 1.0);  // a's silence: timeout, before b paired
}

// The vehicle id names the joystick link's topics: omniexec/<id>/joystick/sticks
// and .../feedback, and the events omniexec/<id>/events. A joystick on the
// default names does not reach it.
TEST(DdsJoystick, VehicleIdNamesItsTopics) {
  use_loopback();
  const int dom = kDomain + 13;
  EventReader events(dom, "omniexec/uav5/events");
  PluginHarness h("dds_joystick", params(dom, "vehicle_id: uav5, failsafe_timeout: 5, deadline: 5, lease: 5"));
  h.configure();
  h.activate();
  Joystick plain(dom, 5.0, 5.0);
  Joystick mine(dom, 5.0, 5.0, "omniexec/uav5/joystick/sticks");
  ASSERT_TRUE(step_until(h, [&] { return mine.matched(); }));
  EXPECT_FALSE(plain.matched());
  plain.write(Joystick::good());
  mine.write(Joystick::good());
  ASSERT_TRUE(step_until(h, [&] { return out(h, "link_lost") == 0.0; }));
  EXPECT_EQ(out(h, "samples_ok"), 1.0);
  EXPECT_EQ(out(h, "writers"), 1.0);
  std::vector<omniexec_dds_RunEvent> ev;
  ASSERT_TRUE(step_until(h, [&] {
    events.take(ev);
    return !ev.empty();
  }));
  EXPECT_EQ(ev[0].kind, omniexec_dds_kEventJoystickResume);
}

}  // namespace
}  // namespace omniexec
