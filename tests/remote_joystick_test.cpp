// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The remote joystick end to end, with real processes and real Cyclone DDS:
//
// - two processes on loopback: the executive (omniexec run
//   scenarios/remote_joystick.yaml, real-time clock) and omniexec-joystick
//   with the simulated operator pushing the right stick forward. The sticks
//   cross DDS, the vehicle flies forward; SIGKILL of the joystick process
//   puts the executive in its failsafe (seen on omniexec/events and in the
//   log columns), a restarted joystick resumes it; SIGTERM ends the joystick
//   cleanly;
// - two hosts: the same across a veth pair between two network namespaces,
//   each process bound by its own Cyclone configuration to its veth end with
//   the other as its unicast peer. Skipped (GTEST_SKIP) without the
//   privileges for `ip netns add`.
//
// What is asserted is behaviour (counts, transitions, the order of events,
// the failsafe output, the invariant "valid only with a sample younger than
// failsafe_timeout"), with generous bounded waits; no wall-clock threshold.
#include <dds/dds.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <pty.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "dds_bridge.hpp"
#include "support/dds_event_reader.hpp"
#include "support/dds_isolation.hpp"
#include "support/dds_sockets.hpp"
#include "executive.hpp"
#include "omniexec/dds_pairing.hpp"
#include "omniexec_signals.h"
#include "support.hpp"
#include "support/alloc_counter.hpp"

namespace omniexec {
namespace {

using Clock = std::chrono::steady_clock;

// s, the scenario's failsafe_timeout (and deadline, lease) in these runs: generous,
// so that a busy shared machine does not trip it by itself.
constexpr double kFailsafeTimeout = 0.5;
// The scenario records at 100 Hz; a tick on this shared VM may be late by
// tens of ms: the failsafe row's sample age may exceed the timeout by that.
constexpr double kAgeSlack = 0.25;  // s, generous
const std::string kPush =
    "{profile_ry: step, amplitude: [0, 0, 0, 0.1, 0, 0], start: [0, 0, 0, 0.5, 0, 0], duration: [0, 0, 0, 0, 0, 0]}";

constexpr int kPoisonEach = 5;             // NaN samples, and as many beyond the stick limit
constexpr double kPoison = 0.123456789;     // right.y of the NaN samples
constexpr double kPoisonOutOfRange = 1.6;   // rad, right.y beyond the 1.534 rad stick limit
constexpr int kForeign = 5;                 // good samples from a second joystick while the paired one flies
constexpr double kForeignMark = 0.0123;     // their right.y

std::string bin(const std::string& name) { return std::string(OMNIEXEC_BINARY_DIR) + "/bin/" + name; }

// A child process with stdout and stderr in files.
struct Child {
  pid_t pid = -1;
  int status = -1;
  std::string out, err;
  Child(const std::vector<std::string>& argv, const std::string& base) : out(base + ".out"), err(base + ".err") {
    pid = fork();
    if (pid == 0) {
      const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int in = ::open("/dev/null", O_RDONLY);
      dup2(o, 1);
      dup2(e, 2);
      dup2(in, 0);
      std::vector<std::string> a = argv;
      std::vector<char*> v;
      for (auto& s : a) v.push_back(s.data());
      v.push_back(nullptr);
      execv(v[0], v.data());
      _exit(127);
    }
  }
  ~Child() {
    if (pid > 0 && status < 0) {
      ::kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
    }
  }
  // Waits at most `seconds`; true when it exited (status set).
  bool wait(double seconds) {
    const auto end = Clock::now() + std::chrono::duration<double>(seconds);
    while (Clock::now() < end) {
      if (waitpid(pid, &status, WNOHANG) == pid) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  void signal(int sig) const { ::kill(pid, sig); }
  int exit_code() const { return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status); }
  std::string output() const { return test::read_file(out) + test::read_file(err); }
};

struct Events : test::DdsEventReader {
  std::vector<omniexec_dds_RunEvent> seen;
  explicit Events(int domain) : DdsEventReader(domain) { EXPECT_GT(pp, 0); }
  // The joystick events only (the bridge's start/stop share the topic).
  std::vector<omniexec_dds_RunEvent> joystick() {
    take(seen);
    std::vector<omniexec_dds_RunEvent> out;
    for (const auto& e : seen)
      if (e.kind == omniexec_dds_kEventJoystickFailsafe || e.kind == omniexec_dds_kEventJoystickResume)
        out.push_back(e);
    return out;
  }
  // Waits (bounded) until the joystick events number `n`.
  bool wait_count(std::size_t n, double seconds) {
    const auto end = Clock::now() + std::chrono::duration<double>(seconds);
    while (Clock::now() < end) {
      if (joystick().size() >= n) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
};

// log.csv as columns by name (the header's "name [unit]" without the unit).
struct Log {
  std::map<std::string, std::vector<double>> col;
  std::size_t rows = 0;
  explicit Log(const std::string& text) {
    const auto ls = test::lines(text);
    if (ls.empty()) return;
    std::vector<std::string> names;
    std::stringstream h(ls[0]);
    for (std::string c; std::getline(h, c, ',');) names.push_back(c.substr(0, c.find(" [")));
    for (std::size_t r = 1; r < ls.size(); ++r) {
      std::stringstream s(ls[r]);
      std::size_t i = 0;
      // strtod, not stod: the log holds subnormal values (stod throws on them).
      for (std::string c; std::getline(s, c, ',') && i < names.size(); ++i)
        col[names[i]].push_back(std::strtod(c.c_str(), nullptr));
    }
    rows = ls.size() - 1;
  }
  const std::vector<double>& operator[](const std::string& name) const {
    static const std::vector<double> none;
    auto it = col.find(name);
    EXPECT_NE(it, col.end()) << "no log column " << name;
    return it == col.end() ? none : it->second;
  }
};

std::optional<double> summary_metric(const std::string& json, const std::string& name) {
  const auto at = json.find("\"name\": \"" + name + "\"");
  if (at == std::string::npos) return std::nullopt;
  const auto m = json.find("\"measured\": ", at);
  if (m == std::string::npos) return std::nullopt;
  return std::strtod(json.c_str() + m + 12, nullptr);
}

std::vector<std::string> executive_args(const std::string& out, int domain, double duration,
                                        const std::vector<std::string>& extra = {}) {
  std::vector<std::string> a = {bin("omniexec"), "run", test::source_path("scenarios/remote_joystick.yaml"),
                                "--out", out, "--no-plots",
                                "--set", "duration=" + std::to_string(duration),
                                "--set", "dds.domain=" + std::to_string(domain),
                                "--set", "tasks.joystick.params.domain=" + std::to_string(domain),
                                "--set", "tasks.joystick.params.failsafe_timeout=" + std::to_string(kFailsafeTimeout),
                                "--set", "tasks.joystick.params.deadline=0.5",
                                "--set", "tasks.joystick.params.lease=0.5",
                                "--set", "realtime.lock_memory=false"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

std::vector<std::string> joystick_args(int domain, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> a = {bin("omniexec-joystick"), "--domain", std::to_string(domain), "--params", kPush,
                                "--deadline", "0.1", "--lease", "0.25", "--wait-for-reader", "30"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

// What every run's log must show, whatever the timing: valid only with a
// young sample, the failsafe output centred, and the hold (zero-velocity
// reference) whenever the sticks are invalid after the first sample.
void expect_failsafe_invariants(const Log& log) {
  const auto& lost = log["link_lost.value"];
  const auto& age = log["sample_age.value"];
  const auto& valid = log["sticks.valid"];
  const auto& ry = log["sticks.right.y"];
  const auto& vx = log["reference.v_WB_W.x"];
  const auto& vy = log["reference.v_WB_W.y"];
  const auto& vz = log["reference.v_WB_W.z"];
  const auto& haptic_fs = log["failsafe.value"];
  for (std::size_t i = 0; i < log.rows; ++i) {
    if (lost[i] == 0.0) {
      ASSERT_LE(age[i], kFailsafeTimeout) << "row " << i << ": valid sticks from a sample older than the timeout";
      ASSERT_EQ(valid[i], 1.0) << "row " << i;
    } else {
      ASSERT_EQ(valid[i], 0.0) << "row " << i;
      ASSERT_EQ(ry[i], 0.0) << "row " << i;
      // sticks -> rc_admittance within the tick: it holds in the same row.
      ASSERT_EQ(haptic_fs[i], 1.0) << "row " << i;
      ASSERT_EQ(vx[i], 0.0) << "row " << i;
      ASSERT_EQ(vy[i], 0.0) << "row " << i;
      ASSERT_EQ(vz[i], 0.0) << "row " << i;
    }
  }
}

TEST(RemoteJoystick, FliesAcrossDdsFailsSafeWhenKilledAndResumesWhenRestarted) {
  test::use_isolated_loopback();
  const int dom = 61;
  Events events(dom);
  const auto dir = test::temp_dir("remote_joystick_kill");
  const std::string out = (dir / "out").string();
  Child exec(executive_args(out, dom, 22.0), (dir / "exec").string());
  std::optional<Child> js;
  js.emplace(joystick_args(dom), (dir / "js1").string());

  // 1. The first sample: the executive leaves its initial failsafe.
  ASSERT_TRUE(events.wait_count(1, 30)) << exec.output() << js->output();
  EXPECT_EQ(events.joystick()[0].kind, omniexec_dds_kEventJoystickResume);
  std::this_thread::sleep_for(std::chrono::seconds(4));  // flying forward

  // 2. SIGKILL: no goodbye; deadline, timeout or the lease notices. (A busy
  // machine may have caused a failsafe and resume before: count from here.)
  std::size_t before = events.joystick().size();
  if (before % 2 == 0) {  // in failsafe just now: wait for its resume
    ASSERT_TRUE(events.wait_count(before + 1, 10));
    ++before;
  }
  js->signal(SIGKILL);
  ASSERT_TRUE(js->wait(10));
  EXPECT_EQ(js->exit_code(), 128 + SIGKILL);
  ASSERT_TRUE(events.wait_count(before + 1, 10)) << "no failsafe event after SIGKILL\n" << exec.output();
  const auto fs = events.joystick()[before];
  EXPECT_EQ(fs.kind, omniexec_dds_kEventJoystickFailsafe);
  EXPECT_NE(fs.status, 0);
  EXPECT_EQ(fs.status & omniexec_dds_kFailsafeNoSample, 0);
  EXPECT_EQ(fs.status & ~(omniexec_dds_kFailsafeTimeout | omniexec_dds_kFailsafeDeadline |
                          omniexec_dds_kFailsafeLiveliness),
            0)
      << "reason bits " << fs.status;
  std::this_thread::sleep_for(std::chrono::seconds(1));

  // 3. Malformed samples from another writer straight on the C API, while no
  // joystick is paired (the killed one has been silent for longer than the
  // failsafe timeout): rejected and counted, they never reach the sticks.
  {
    const dds_entity_t pp = dds_create_participant(dom, nullptr, nullptr);
    const dds_entity_t tp =
        dds_create_topic(pp, &omniexec_dds_Sticks_desc, "omniexec/joystick/sticks", nullptr, nullptr);
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
    dds_qset_deadline(q, DDS_MSECS(500));
    dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_MSECS(500));
    const dds_entity_t wr = dds_create_writer(pp, tp, q, nullptr);
    dds_delete_qos(q);
    ASSERT_GT(wr, 0);
    const auto end = Clock::now() + std::chrono::seconds(10);
    dds_publication_matched_status_t m{};
    while (Clock::now() < end && (dds_get_publication_matched_status(wr, &m) != DDS_RETCODE_OK || m.current_count == 0))
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ASSERT_GT(m.current_count, 0u) << "the executive's sticks reader did not match the test writer";
    for (int i = 0; i < kPoisonEach; ++i) {
      omniexec_dds_Sticks x{};
      x.valid = 1.0;
      x.seq = 1000000 + 2 * i;  // far ahead: only the values are wrong
      x.right[1] = kPoison;     // a marker that must never show in the log
      x.left[0] = std::numeric_limits<double>::quiet_NaN();
      ASSERT_EQ(dds_write(wr, &x), DDS_RETCODE_OK);
      omniexec_dds_Sticks y{};
      y.valid = 1.0;
      y.seq = 1000000 + 2 * i + 1;
      y.right[1] = kPoisonOutOfRange;  // beyond stick_limit (1.534 rad)
      ASSERT_EQ(dds_write(wr, &y), DDS_RETCODE_OK);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    EXPECT_EQ(dds_wait_for_acks(wr, DDS_SECS(5)), DDS_RETCODE_OK);  // all delivered
    dds_delete(pp);
  }

  // 4. A new joystick process (a new writer, seq from 1 again): resume.
  js.emplace(joystick_args(dom), (dir / "js2").string());
  ASSERT_TRUE(events.wait_count(before + 2, 30)) << "no resume after the restart\n" << exec.output() << js->output();
  const auto back_ev = events.joystick()[before + 1];
  EXPECT_EQ(back_ev.kind, omniexec_dds_kEventJoystickResume);
  std::this_thread::sleep_for(std::chrono::seconds(1));

  // 5. Good samples from a second joystick (a C-API writer) while the new
  // one flies: the executive is paired with the new one and does not take
  // them (samples_unpaired, exactly); their mark never shows in the log.
  {
    const dds_entity_t pp = dds_create_participant(dom, nullptr, nullptr);
    const dds_entity_t tp =
        dds_create_topic(pp, &omniexec_dds_Sticks_desc, "omniexec/joystick/sticks", nullptr, nullptr);
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
    dds_qset_deadline(q, DDS_MSECS(500));
    dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_MSECS(500));
    const dds_entity_t wr = dds_create_writer(pp, tp, q, nullptr);
    dds_delete_qos(q);
    ASSERT_GT(wr, 0);
    const auto end = Clock::now() + std::chrono::seconds(10);
    dds_publication_matched_status_t m{};
    while (Clock::now() < end && (dds_get_publication_matched_status(wr, &m) != DDS_RETCODE_OK || m.current_count == 0))
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ASSERT_GT(m.current_count, 0u);
    for (int i = 0; i < kForeign; ++i) {
      omniexec_dds_Sticks x{};
      x.valid = 1.0;
      x.seq = static_cast<unsigned long long>(i) + 1;
      x.right[1] = kForeignMark;
      ASSERT_EQ(dds_write(wr, &x), DDS_RETCODE_OK);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    EXPECT_EQ(dds_wait_for_acks(wr, DDS_SECS(5)), DDS_RETCODE_OK);
    dds_delete(pp);
  }

  // 6. The run ends by its duration; then SIGTERM ends the joystick cleanly.
  ASSERT_TRUE(exec.wait(90)) << "the executive did not finish";
  EXPECT_EQ(exec.exit_code(), 0) << exec.output();
  js->signal(SIGTERM);
  ASSERT_TRUE(js->wait(10));
  EXPECT_EQ(js->exit_code(), 0) << js->output();
  EXPECT_NE(js->output().find("(SIGTERM)"), std::string::npos) << js->output();
  EXPECT_NE(js->output().find("sticks samples written (0 errors)"), std::string::npos) << js->output();

  // Events alternate resume, failsafe, resume, ...
  const auto ev = events.joystick();
  for (std::size_t i = 0; i < ev.size(); ++i) {
    EXPECT_EQ(ev[i].kind, i % 2 == 0 ? omniexec_dds_kEventJoystickResume : omniexec_dds_kEventJoystickFailsafe)
        << "event " << i;
    if (i > 0) {
      EXPECT_GT(ev[i].tick, ev[i - 1].tick);
    }
  }
  std::size_t failsafes = 0, resumes = 0;
  for (const auto& e : ev) (e.kind == omniexec_dds_kEventJoystickResume ? resumes : failsafes) += 1;

  // The summary counts the same transitions.
  const std::string summary = test::read_file(std::filesystem::path(out) / "summary.json");
  EXPECT_EQ(summary_metric(summary, "failsafe_entries"), static_cast<double>(failsafes)) << summary;
  EXPECT_EQ(summary_metric(summary, "resumes"), static_cast<double>(resumes)) << summary;
  EXPECT_GE(resumes, 2u);
  EXPECT_GE(failsafes, 1u);
  EXPECT_EQ(summary_metric(summary, "samples_non_finite"), static_cast<double>(kPoisonEach));
  EXPECT_EQ(summary_metric(summary, "samples_out_of_range"), static_cast<double>(kPoisonEach));
  EXPECT_EQ(summary_metric(summary, "samples_unpaired"), static_cast<double>(kForeign)) << exec.output();
  EXPECT_EQ(summary_metric(summary, "other_executives"), 0.0);
  EXPECT_NE(exec.output().find("a second joystick writes the sticks (a writer without an omniexec identity); its "
                               "samples are not taken (samples_unpaired) while the paired joystick "
                               "(omniexec-joystick pid " + std::to_string(js->pid)),
            std::string::npos)
      << exec.output();
  EXPECT_GT(summary_metric(summary, "samples_ok").value_or(0), 500.0);

  const Log log(test::read_file(std::filesystem::path(out) / "log.csv"));
  ASSERT_GT(log.rows, 1000u);
  expect_failsafe_invariants(log);
  for (double v : log["sticks.right.y"]) {
    ASSERT_NE(v, kPoison);
    ASSERT_NE(v, kPoisonOutOfRange);
    ASSERT_NE(v, kForeignMark);
  }
  const auto& lost = log["link_lost.value"];
  const auto& reason = log["failsafe_reason.value"];
  const auto& age = log["sample_age.value"];
  const auto& x = log["state.p_WB.x"];
  const auto& vx_ref = log["reference.v_WB_W.x"];
  const auto& ry = log["sticks.right.y"];
  const auto& t = log["t"];
  // The rows of the first resume, of the kill's failsafe and of the resume
  // after the restart (the events' times; the log holds every 10th tick).
  auto row_at = [&](double te) {
    std::size_t i = 0;
    while (i < log.rows && t[i] < te - 1e-9) ++i;
    return i;
  };
  const std::size_t first_live = row_at(ev[0].t);
  const std::size_t kill_row = row_at(fs.t);
  ASSERT_LT(kill_row, log.rows);
  ASSERT_EQ(lost[kill_row], 1.0) << "row " << kill_row << " t " << t[kill_row];
  ASSERT_GT(kill_row, 0u);
  EXPECT_EQ(lost[kill_row - 1], 0.0) << "the row before the failsafe is live";
  // Logged with its reason, within the timeout of the last sample (plus the
  // slack of a 100 Hz log on a busy machine).
  EXPECT_NE(reason[kill_row], 0.0);
  EXPECT_EQ(static_cast<int>(reason[kill_row]) & omniexec_dds_kFailsafeNoSample, 0);
  EXPECT_LE(age[kill_row], kFailsafeTimeout + kAgeSlack) << "row " << kill_row;
  // The vehicle moved as commanded: stick forward (right.y > 0) -> +x
  // velocity reference -> x grows (about 0.2 m/s for 4 s).
  double max_ry = 0, max_vx = 0;
  for (std::size_t i = first_live; i < kill_row; ++i) {
    max_ry = std::max(max_ry, ry[i]);
    max_vx = std::max(max_vx, vx_ref[i]);
  }
  EXPECT_GT(max_ry, 0.1);
  EXPECT_GT(max_vx, 0.1);
  EXPECT_GT(x[kill_row] - x[first_live], 0.3) << "x from " << x[first_live] << " to " << x[kill_row];
  // Holding after the kill: the position reference stays where it was.
  const auto& px_ref = log["reference.p_WB.x"];
  const std::size_t back = row_at(back_ev.t);
  ASSERT_LT(back, log.rows) << "no live stretch after the restart";
  EXPECT_EQ(lost[back], 0.0);
  for (std::size_t i = kill_row; i < back; ++i) EXPECT_EQ(px_ref[i], px_ref[kill_row]) << "row " << i;
  // ... and the second joystick flies it on.
  EXPECT_GT(x.back(), x[back] + 0.1);
}

// The failsafe supervisor in the remote-joystick stack: the joystick process
// is killed in flight; dds_joystick's failsafe (timeout, deadline or
// liveliness) makes sticks.valid 0, the supervisor holds, lands and disarms;
// each transition on stderr (a real-time run), on omniexec/events (after
// the joystick's failsafe event) and in events.csv.
TEST(RemoteJoystick, ASupervisorHoldsLandsAndDisarmsWhenTheJoystickIsKilled) {
  test::use_isolated_loopback();
  const int dom = 66;
  Events events(dom);
  const auto dir = test::temp_dir("remote_joystick_supervised");
  const std::string out = (dir / "out").string();
  Child exec(executive_args(out, dom, 16.0,
                            {"--set", "tasks.supervisor={plugin: failsafe, params: {link_timeout: 0.05, hold_time: 1.0}}",
                             "--set", "tasks.controller.remap={reference: reference_cmd, wrench_cmd: wrench_request}",
                             "--set", "tasks.controller.delayed=[reference]", "--set", "record.signals=[]",
                             "--set", "stop_if=[{name: flipped, when: 'abs(roll(state_true.q_WB)) > 1.2'}]"}),
             (dir / "exec").string());
  std::optional<Child> js;
  js.emplace(joystick_args(dom), (dir / "js").string());
  ASSERT_TRUE(events.wait_count(1, 30)) << exec.output() << js->output();
  std::this_thread::sleep_for(std::chrono::seconds(2));  // flying forward
  js->signal(SIGKILL);
  ASSERT_TRUE(js->wait(10));
  ASSERT_TRUE(exec.wait(60)) << exec.output();
  EXPECT_EQ(exec.exit_code(), 0) << exec.output();
  const std::string err = test::read_file(exec.err);
  const auto hold = err.find("supervisor mode free -> hold (link_lost, 0.05)");
  const auto land = err.find("supervisor mode hold -> land (hold_timeout, 1)");
  const auto disarm = err.find("supervisor mode land -> disarm (touchdown, ");
  ASSERT_NE(hold, std::string::npos) << err;
  ASSERT_NE(land, std::string::npos) << err;
  ASSERT_NE(disarm, std::string::npos) << err;
  EXPECT_LT(hold, land);
  EXPECT_LT(land, disarm);
  // On DDS: the joystick's failsafe, then the three mode changes, in order.
  events.take(events.seen);
  std::vector<std::string> order;
  for (const auto& e : events.seen) {
    if (e.kind == omniexec_dds_kEventJoystickFailsafe) order.push_back("joystick_failsafe");
    if (e.kind == omniexec_dds_kEventTask) order.push_back(std::string(e.source) + " " + e.what + " " + e.reason);
  }
  const std::vector<std::string> tail = {"joystick_failsafe", "supervisor mode free -> hold link_lost",
                                         "supervisor mode hold -> land hold_timeout",
                                         "supervisor mode land -> disarm touchdown"};
  ASSERT_GE(order.size(), tail.size());
  EXPECT_EQ(std::vector<std::string>(order.end() - 4, order.end()), tail);
  // events.csv has them too; the vehicle is on its gear, rotors stopped.
  const auto ev = test::lines(test::read_file(dir / "out" / "events.csv"));
  ASSERT_EQ(ev.size(), 4u) << test::read_file(dir / "out" / "events.csv");
  EXPECT_NE(ev[1].find(",supervisor,mode,free,hold,link_lost,"), std::string::npos);
  const Log log(test::read_file(dir / "out" / "log.csv"));
  EXPECT_EQ(log["supervisor_status.mode"].back(), 4.0);
  EXPECT_LT(log["state.p_WB.z"].back(), 0.13);
  EXPECT_GT(*std::max_element(log["state.p_WB.x"].begin(), log["state.p_WB.x"].end()), 0.05);  // it flew first
}

TEST(RemoteJoystick, ToolHelpAndBadInput) {
  const auto dir = test::temp_dir("remote_joystick_cli");
  {
    Child c({bin("omniexec-joystick"), "--help"}, (dir / "help").string());
    ASSERT_TRUE(c.wait(30));
    EXPECT_EQ(c.exit_code(), 0);
    for (const char* opt : {"--source", "--device", "--params", "--params-file", "--rate", "--domain", "--config",
                            "--deadline", "--liveliness", "--lease", "--feedback-timeout", "--torque-limit",
                            "--vehicle-id"})
      EXPECT_NE(c.output().find(opt), std::string::npos) << opt;
    // What it binds, as docs/dds.md says (tests/dds_test.cpp checks the sockets).
    EXPECT_NE(c.output().find("binds its two receive ports"), std::string::npos) << c.output();
    EXPECT_NE(c.output().find("0.0.0.0"), std::string::npos) << c.output();
  }
  {
    Child c({bin("omniexec-joystick"), "--vehicle-id", "a/b", "--duration", "0.1"}, (dir / "vid").string());
    ASSERT_TRUE(c.wait(30));
    EXPECT_EQ(c.exit_code(), 2);
    EXPECT_NE(c.output().find("--vehicle-id"), std::string::npos) << c.output();
    EXPECT_NE(c.output().find("not a vehicle id"), std::string::npos) << c.output();
  }
  {
    Child c({bin("omniexec-joystick"), "--params", "{bogus: 1}", "--duration", "0.1"}, (dir / "bogus").string());
    ASSERT_TRUE(c.wait(30));
    EXPECT_EQ(c.exit_code(), 2);
    EXPECT_NE(c.output().find("plugin finger has no parameter 'bogus'"), std::string::npos) << c.output();
  }
  {
    Child c({bin("omniexec-joystick"), "--liveliness", "sometimes"}, (dir / "live").string());
    ASSERT_TRUE(c.wait(30));
    EXPECT_EQ(c.exit_code(), 2);
    EXPECT_NE(c.output().find("--liveliness"), std::string::npos) << c.output();
  }
  {
    Child c({bin("omniexec-joystick"), "--device", "/nonexistent/tty", "--duration", "0.1"}, (dir / "dev").string());
    ASSERT_TRUE(c.wait(30));
    EXPECT_EQ(c.exit_code(), 2);
    EXPECT_NE(c.output().find("device = '/nonexistent/tty': open failed"), std::string::npos) << c.output();
  }
}

// The real-device path: omniexec-joystick --device on a pseudo-terminal
// whose master plays the Haptic-OmniQuad firmware (frames in, feedback
// frames out), through the serial_joystick driver's own code.
TEST(RemoteJoystick, ToolDrivesTheRealDeviceThroughTheSerialDriver) {
  test::use_isolated_loopback();
  int master = -1, slave = -1;
  ASSERT_EQ(::openpty(&master, &slave, nullptr, nullptr, nullptr), 0);
  const std::string tty = ::ptsname(master);
  ::fcntl(master, F_SETFL, ::fcntl(master, F_GETFL) | O_NONBLOCK);
  const int dom = 64;
  const dds_entity_t pp = dds_create_participant(dom, nullptr, nullptr);
  const dds_entity_t st = dds_create_topic(pp, &omniexec_dds_Sticks_desc, "omniexec/joystick/sticks", nullptr, nullptr);
  dds_qos_t* rq = dds_create_qos();
  dds_qset_reliability(rq, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  const dds_entity_t rd = dds_create_reader(pp, st, rq, nullptr);
  dds_delete_qos(rq);
  const dds_entity_t ft =
      dds_create_topic(pp, &omniexec_dds_HapticFeedback_desc, "omniexec/joystick/feedback", nullptr, nullptr);
  const dds_entity_t fw = dds_create_writer(pp, ft, nullptr, nullptr);
  ASSERT_GT(rd, 0);
  ASSERT_GT(fw, 0);

  const auto dir = test::temp_dir("remote_joystick_device");
  Child js({bin("omniexec-joystick"), "--device", tty, "--domain", std::to_string(dom), "--duration", "30"},
           (dir / "js").string());
  // The device: M2 at 1100 (left.x), M4 at 900 (right.y), body P at 1200.
  const std::string frame = "ia1000b1100c1000d900p1200r1000o\r\n";
  constexpr double kStick = 2.0 * 3.14159265358979323846 / 4096.0;  // the driver's default rad per count
  constexpr double kImu = 3.14159265358979323846 / 2000.0;
  // Defaults: left.x = -(M2 - 1000) k, right.y = +(M4 - 1000) k, roll = -(P - 1000) k_imu.
  const double want_lx = -1.0 * (1100 - 1000) * kStick;
  const double want_ry = 1.0 * (900 - 1000) * kStick;
  const double want_roll = -1.0 * (1200 - 1000) * kImu;
  omniexec_dds_HapticFeedback fb{};
  fb.tau[0] = 0.0441;  // lx: M2 gets 1000 + round(p s tau / k_tau) = 1000 + (-1)(-1)(100) = 1100
  bool got_sticks = false, got_feedback = false;
  std::string from_device;
  const auto end = Clock::now() + std::chrono::seconds(20);
  while (Clock::now() < end && !(got_sticks && got_feedback)) {
    [[maybe_unused]] const ssize_t w = ::write(master, frame.data(), frame.size());
    fb.seq += 1;
    dds_write(fw, &fb);
    char buf[256];
    for (ssize_t n; (n = ::read(master, buf, sizeof buf)) > 0;) from_device.append(buf, static_cast<std::size_t>(n));
    // The torque comes back as the b field (servo M2, which measures left.x).
    got_feedback = got_feedback || from_device.find("ia1000b1100c1000d1000o") != std::string::npos;
    omniexec_dds_Sticks s{};
    void* p = &s;
    dds_sample_info_t info;
    while (dds_take(rd, &p, &info, 1, 1) > 0) {
      if (info.valid_data && s.valid == 1.0) {
        EXPECT_EQ(s.left[0], want_lx);
        EXPECT_EQ(s.right[1], want_ry);
        EXPECT_EQ(s.body[0], want_roll);
        EXPECT_GT(s.seq, 0u);
        got_sticks = true;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(got_sticks) << js.output();
  EXPECT_TRUE(got_feedback) << "from the device: " << from_device.substr(0, 400) << js.output();
  js.signal(SIGINT);
  ASSERT_TRUE(js.wait(10));
  EXPECT_EQ(js.exit_code(), 0) << js.output();
  EXPECT_NE(js.output().find("(SIGINT)"), std::string::npos) << js.output();
  // At exit the driver leaves the device without torque.
  char buf[256];
  for (ssize_t n; (n = ::read(master, buf, sizeof buf)) > 0;) from_device.append(buf, static_cast<std::size_t>(n));
  EXPECT_EQ(from_device.rfind("ia1000b1000c1000d1000o"), from_device.size() - 22) << from_device.substr(
      from_device.size() > 200 ? from_device.size() - 200 : 0);
  dds_delete(pp);
  ::close(slave);
  ::close(master);
}

// The whole paced tick of remote_joystick.yaml, the DDS bridge observing it,
// with samples arriving, a silence (failsafe: its event queued on the tick)
// and samples again (resume): no allocation on the tick thread.
TEST(RemoteJoystick, PacedTickWithTheDdsJoystickDoesNotAllocate) {
  test::use_isolated_loopback();
  const int dom = 65;
  PluginLoader loader;
  Scenario sc = load_scenario(test::source_path("scenarios/remote_joystick.yaml"),
                              {"duration=3", "realtime.lock_memory=false", "realtime.priority=10",
                               "dds.domain=" + std::to_string(dom), "tasks.joystick.params.domain=" + std::to_string(dom),
                               "tasks.joystick.params.failsafe_timeout=0.2", "tasks.joystick.params.deadline=0.2"});
  Executive exec(sc, loader);
  const auto dir = test::temp_dir("remote_joystick_alloc");
  exec.start((dir / "log.csv").string());
  DdsBridge bridge(exec, sc.dds, sc.file);
  exec.set_tick_observer(&bridge);
  // The joystick: a C-API writer offering what the task requests.
  const dds_entity_t pp = dds_create_participant(dom, nullptr, nullptr);
  const dds_entity_t tp = dds_create_topic(pp, &omniexec_dds_Sticks_desc, "omniexec/joystick/sticks", nullptr, nullptr);
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_deadline(q, DDS_MSECS(50));
  dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_MSECS(100));
  const dds_entity_t wr = dds_create_writer(pp, tp, q, nullptr);
  dds_delete_qos(q);
  ASSERT_GT(wr, 0);
  std::atomic<bool> quit{false};
  std::thread feeder([&] {
    const auto t0 = Clock::now();
    std::uint64_t seq = 0;
    while (!quit.load()) {
      const double el = std::chrono::duration<double>(Clock::now() - t0).count();
      if (el < 1.0 || el > 1.6) {  // silent for 0.6 s in between
        omniexec_dds_Sticks x{};
        x.valid = 1.0;
        x.right[1] = 0.2;
        x.seq = ++seq;
        dds_write(wr, &x);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });
  test::g_allocations = 0;
  test::t_counting = true;
  int* volatile probe = new int(1);  // the counter counts in this binary
  delete probe;
  test::t_counting = false;
  ASSERT_GT(test::g_allocations.load(), 0);
  test::g_allocations = 0;
  test::t_counting = true;
  exec.run();
  test::t_counting = false;
  quit = true;
  feeder.join();
  exec.set_tick_observer(nullptr);
  const RunSummary r = exec.finish();
  bridge.close();
  dds_delete(pp);
  EXPECT_EQ(test::g_allocations.load(), 0) << "allocations on the paced tick with dds_joystick and the bridge";
  EXPECT_TRUE(r.error.empty()) << r.error;
  // The run saw a resume, the failsafe and a resume again.
  const Log log(test::read_file(dir / "log.csv"));
  ASSERT_GT(log.rows, 100u);
  EXPECT_GE(log["resumes.value"].back(), 2.0);
  EXPECT_GE(log["failsafe_entries.value"].back(), 1.0);
}

// --- one joystick, one executive: the vehicle id (docs/dds.md) ---

// Lines of `text` containing `what`, in order.
std::vector<std::string> lines_with(const std::string& text, const std::string& what) {
  std::vector<std::string> out;
  for (const auto& l : test::lines(text))
    if (l.find(what) != std::string::npos) out.push_back(l);
  return out;
}
std::size_t index_of(const std::string& text, const std::string& what) {
  const auto at = text.find(what);
  return at == std::string::npos ? std::numeric_limits<std::size_t>::max() : at;
}

// Two executives on one vehicle id and one joystick: the executive that
// started first flies; the second holds in failsafe (reason 32), takes no
// sample and writes no feedback, and both say so on stderr, the joystick
// too (it takes the torques of the first only). When the first ends, the
// second takes the joystick and flies.
TEST(RemoteJoystick, TwoExecutivesOnOneVehicleIdTheFirstFliesTheSecondHoldsThenTakesOver) {
  test::use_isolated_loopback();
  const int dom = 66;
  const auto dir = test::temp_dir("remote_joystick_two_exec");
  const std::string out_a = (dir / "a").string(), out_b = (dir / "b").string();
  const std::vector<std::string> vid = {"--set", "tasks.joystick.params.vehicle_id=uav7"};
  Child a(executive_args(out_a, dom, 10.0, vid), (dir / "a").string());
  Child js(joystick_args(dom, {"--vehicle-id", "uav7"}), (dir / "js").string());
  std::this_thread::sleep_for(std::chrono::seconds(2));
  Child b(executive_args(out_b, dom, 14.0, vid), (dir / "b").string());
  ASSERT_TRUE(a.wait(90)) << "the first executive did not finish";
  ASSERT_TRUE(b.wait(90)) << "the second executive did not finish";
  js.signal(SIGTERM);
  ASSERT_TRUE(js.wait(10));
  EXPECT_EQ(a.exit_code(), 0) << a.output();
  EXPECT_EQ(b.exit_code(), 0) << b.output();
  EXPECT_EQ(js.exit_code(), 0) << js.output();
  const std::string ea = test::read_file(a.err), eb = test::read_file(b.err), ej = test::read_file(js.err);
  const std::string pa = std::to_string(a.pid), pb = std::to_string(b.pid);
  // What each says.
  EXPECT_NE(ea.find("dds_joystick: vehicle id 'uav7' (omniexec/uav7/joystick/sticks): a second executive reads this "
                    "joystick: omniexec pid " + pb + " on host "),
            std::string::npos)
      << ea;
  EXPECT_NE(ea.find("it holds in failsafe, this executive keeps the joystick"), std::string::npos) << ea;
  const std::size_t held = index_of(eb, "another executive already reads this joystick: omniexec pid " + pa + " on host ");
  const std::size_t takes = index_of(eb, "the other executive (omniexec pid " + pa + " on host ");
  const std::size_t resumed = index_of(eb, "dds_joystick: resumed at");
  EXPECT_LT(held, takes) << eb;
  EXPECT_NE(eb.find("is gone; this executive takes the joystick"), std::string::npos) << eb;
  EXPECT_LT(takes, resumed) << "the second executive flew before the first was gone\n" << eb;
  EXPECT_NE(ej.find("omniexec-joystick: vehicle id 'uav7': 2 executives read these sticks: pid " + pa + " on host "),
            std::string::npos)
      << ej;
  EXPECT_NE(ej.find("(flies it: it started first), pid " + pb + " on host "), std::string::npos) << ej;
  EXPECT_NE(ej.find("the executive that flew it (pid " + pa + " on host "), std::string::npos) << ej;
  EXPECT_NE(ej.find("is gone; now flying pid " + pb + " on host "), std::string::npos) << ej;
  // The holding executive wrote no torque while it held: nothing from it was
  // refused then. At the handover the second executive learns that the first
  // is gone (and starts writing) a moment before the joystick does, so its
  // first sample or two may be refused: no more than that.
  {
    const std::string o = js.output();
    const std::size_t at = o.find(" from an executive that does not fly it");
    ASSERT_NE(at, std::string::npos) << o;
    const std::size_t start = o.rfind(' ', at - 1) + 1;
    const int refused = std::stoi(o.substr(start, at - start));
    EXPECT_LE(refused, 3) << o;
  }
  EXPECT_NE(js.output().find("at most 2 executives on it at once"), std::string::npos) << js.output();
  // The summaries count it.
  const std::string sa = test::read_file(std::filesystem::path(out_a) / "summary.json");
  const std::string sb = test::read_file(std::filesystem::path(out_b) / "summary.json");
  EXPECT_EQ(summary_metric(sa, "other_executives"), 1.0) << sa;
  EXPECT_EQ(summary_metric(sb, "other_executives"), 1.0) << sb;
  EXPECT_GE(summary_metric(sa, "resumes").value_or(0), 1.0) << sa;
  EXPECT_GE(summary_metric(sb, "resumes").value_or(0), 1.0) << sb;
  EXPECT_GT(summary_metric(sb, "samples_unpaired").value_or(0), 10.0) << sb;
  // The logs: the second never live while the first was there, and held
  // with reason 32 then; the first flew on beside it; both moved forward.
  const Log la(test::read_file(std::filesystem::path(out_a) / "log.csv"));
  const Log lb(test::read_file(std::filesystem::path(out_b) / "log.csv"));
  ASSERT_GT(la.rows, 500u);
  ASSERT_GT(lb.rows, 500u);
  expect_failsafe_invariants(la);
  expect_failsafe_invariants(lb);
  std::size_t held_rows = 0, live_rows = 0, a_live_beside = 0;
  for (std::size_t i = 0; i < lb.rows; ++i) {
    if (lb["other_executives.value"][i] > 0) {
      ++held_rows;
      ASSERT_EQ(lb["link_lost.value"][i], 1.0) << "row " << i << ": the second flew beside the first";
      ASSERT_NE(static_cast<int>(lb["failsafe_reason.value"][i]) & omniexec_dds_kFailsafeNotOwner, 0) << "row " << i;
    } else if (lb["link_lost.value"][i] == 0.0) {
      ++live_rows;
    }
  }
  for (std::size_t i = 0; i < la.rows; ++i)
    a_live_beside += la["other_executives.value"][i] > 0 && la["link_lost.value"][i] == 0.0 ? 1 : 0;
  EXPECT_GT(held_rows, 300u);
  EXPECT_GT(live_rows, 100u);
  EXPECT_GT(a_live_beside, 300u);
  EXPECT_GT(la["state.p_WB.x"].back() - la["state.p_WB.x"].front(), 0.3);
  EXPECT_GT(lb["state.p_WB.x"].back() - lb["state.p_WB.x"].front(), 0.3);
}

// Two vehicles on one domain, each an executive and a joystick with their
// own vehicle id: each flies from its own joystick only (one forward, one
// backward), nobody sees a second executive or a second joystick.
TEST(RemoteJoystick, TwoVehicleIdsOnOneDomainDoNotInterfere) {
  test::use_isolated_loopback();
  const int dom = 67;
  const auto dir = test::temp_dir("remote_joystick_two_ids");
  const std::string out1 = (dir / "e1").string(), out2 = (dir / "e2").string();
  const std::string back =
      "{profile_ry: step, amplitude: [0, 0, 0, -0.1, 0, 0], start: [0, 0, 0, 0.5, 0, 0], duration: [0, 0, 0, 0, 0, 0]}";
  Child e1(executive_args(out1, dom, 8.0, {"--set", "tasks.joystick.params.vehicle_id=uav1"}), (dir / "e1").string());
  Child e2(executive_args(out2, dom, 8.0, {"--set", "tasks.joystick.params.vehicle_id=uav2"}), (dir / "e2").string());
  Child j1(joystick_args(dom, {"--vehicle-id", "uav1"}), (dir / "j1").string());
  std::vector<std::string> j2args = {bin("omniexec-joystick"), "--domain", std::to_string(dom), "--params", back,
                                     "--deadline", "0.1", "--lease", "0.25", "--wait-for-reader", "30",
                                     "--vehicle-id", "uav2"};
  Child j2(j2args, (dir / "j2").string());
  ASSERT_TRUE(e1.wait(90));
  ASSERT_TRUE(e2.wait(90));
  j1.signal(SIGTERM);
  j2.signal(SIGTERM);
  ASSERT_TRUE(j1.wait(10));
  ASSERT_TRUE(j2.wait(10));
  for (const Child* c : {&e1, &e2, &j1, &j2}) {
    EXPECT_EQ(c->exit_code(), 0) << c->output();
    for (const char* w : {"second executive", "another executive", "executives read these sticks", "another joystick",
                          "second joystick"})
      EXPECT_EQ(c->output().find(w), std::string::npos) << w << "\n" << c->output();
  }
  for (const Child* c : {&j1, &j2}) {
    EXPECT_NE(c->output().find(" 0 from an executive that does not fly it"), std::string::npos) << c->output();
    EXPECT_NE(c->output().find("at most 1 executives on it at once"), std::string::npos) << c->output();
  }
  for (const auto& [out, sign] : {std::pair{out1, 1.0}, std::pair{out2, -1.0}}) {
    const std::string sum = test::read_file(std::filesystem::path(out) / "summary.json");
    EXPECT_EQ(summary_metric(sum, "other_executives"), 0.0) << sum;
    EXPECT_EQ(summary_metric(sum, "samples_unpaired"), 0.0) << sum;
    EXPECT_GE(summary_metric(sum, "resumes").value_or(0), 1.0) << sum;
    const Log log(test::read_file(std::filesystem::path(out) / "log.csv"));
    ASSERT_GT(log.rows, 300u);
    expect_failsafe_invariants(log);
    const auto& x = log["state.p_WB.x"];
    EXPECT_GT(sign * (x.back() - x.front()), 0.3) << out << ": x from " << x.front() << " to " << x.back();
  }
}

// omniexec-joystick between two executives of one vehicle id (stand-ins on
// the C API with executives' identities, one started before the other),
// with the real-device path behind it: only the first one's torque reaches
// the device; when the first goes, the second's does. With the shipped
// loopback.xml its sockets are what docs/dds.md says.
TEST(RemoteJoystick, ToolAppliesTheTorquesOfTheExecutiveThatFliesOnly) {
  test::use_isolated_loopback();
  int master = -1, slave = -1;
  ASSERT_EQ(::openpty(&master, &slave, nullptr, nullptr, nullptr), 0);
  const std::string tty = ::ptsname(master);
  ::fcntl(master, F_SETFL, ::fcntl(master, F_GETFL) | O_NONBLOCK);
  const int dom = 68;
  struct FakeExecutive {
    dds_entity_t pp = 0, reader = 0, writer = 0;
    FakeExecutive(int domain, std::int64_t since_ns, long pid) {
      pp = dds_create_participant(domain, nullptr, nullptr);
      dds_pairing::Peer p = dds_pairing::self(dds_pairing::kRoleExecutive, "", since_ns);
      p.pid = pid;
      const dds_entity_t st =
          dds_create_topic(pp, &omniexec_dds_Sticks_desc, "omniexec/joystick/sticks", nullptr, nullptr);
      dds_qos_t* rq = dds_create_qos();
      dds_qset_reliability(rq, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_pairing::set_identity(rq, p);
      reader = dds_create_reader(pp, st, rq, nullptr);
      dds_delete_qos(rq);
      const dds_entity_t ft =
          dds_create_topic(pp, &omniexec_dds_HapticFeedback_desc, "omniexec/joystick/feedback", nullptr, nullptr);
      dds_qos_t* wq = dds_create_qos();
      dds_qset_reliability(wq, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_pairing::set_identity(wq, p);
      writer = dds_create_writer(pp, ft, wq, nullptr);
      dds_delete_qos(wq);
    }
    void close() {
      if (pp > 0) dds_delete(pp);
      pp = 0;
    }
    ~FakeExecutive() { close(); }
  };
  const std::int64_t now = dds_pairing::realtime_now_ns();
  FakeExecutive first(dom, now - 5'000'000'000LL, 11111), second(dom, now, 22222);
  ASSERT_GT(first.writer, 0);
  ASSERT_GT(second.writer, 0);
  const auto dir = test::temp_dir("remote_joystick_owner_torque");
  Child js({bin("omniexec-joystick"), "--device", tty, "--domain", std::to_string(dom), "--duration", "40"},
           (dir / "js").string());
  test::expect_loopback_binding(js.pid, dom, "omniexec-joystick");
  const std::string frame = "ia1000b1100c1000d900p1200r1000o\r\n";
  omniexec_dds_HapticFeedback plus{}, minus{};
  plus.tau[0] = 0.0441;    // M2 -> b1100
  minus.tau[0] = -0.0441;  // M2 -> b900
  std::string from_device;
  auto pump = [&](double seconds, const std::function<bool()>& done) {
    const auto end = Clock::now() + std::chrono::duration<double>(seconds);
    while (Clock::now() < end && !done()) {
      [[maybe_unused]] const ssize_t w = ::write(master, frame.data(), frame.size());
      if (first.pp > 0) {
        plus.seq += 1;
        dds_write(first.writer, &plus);
      }
      minus.seq += 1;
      dds_write(second.writer, &minus);
      char buf[256];
      for (ssize_t n; (n = ::read(master, buf, sizeof buf)) > 0;) from_device.append(buf, static_cast<std::size_t>(n));
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  };
  const std::string b1100 = "ia1000b1100c1000d1000o", b900 = "ia1000b900c1000d1000o";
  // The first flies: its torque reaches the device, the second's never.
  pump(20, [&] { return from_device.find(b1100) != std::string::npos; });
  ASSERT_NE(from_device.find(b1100), std::string::npos) << js.output();
  pump(1.0, [] { return false; });
  EXPECT_EQ(from_device.find(b900), std::string::npos) << "the holding executive's torque reached the device";
  EXPECT_NE(js.output().find("2 executives read these sticks: pid 11111 on host "), std::string::npos) << js.output();
  EXPECT_NE(js.output().find("pid 22222 on host "), std::string::npos) << js.output();
  // The first goes: now the second's torque.
  first.close();
  const std::size_t mark = from_device.size();
  pump(20, [&] { return from_device.find(b900, mark) != std::string::npos; });
  EXPECT_NE(from_device.find(b900, mark), std::string::npos) << js.output();
  EXPECT_NE(js.output().find("the executive that flew it (pid 11111 on host "), std::string::npos) << js.output();
  EXPECT_NE(js.output().find("is gone; now flying pid 22222 on host "), std::string::npos) << js.output();
  js.signal(SIGINT);
  ASSERT_TRUE(js.wait(10));
  EXPECT_EQ(js.exit_code(), 0) << js.output();
  const auto counts = lines_with(js.output(), "from an executive that does not fly it");
  ASSERT_EQ(counts.size(), 1u) << js.output();
  const auto at = counts[0].find("(non-finite or out of order), ");
  ASSERT_NE(at, std::string::npos) << counts[0];
  EXPECT_GT(std::stol(counts[0].substr(at + 30)), 10L) << counts[0];
  ::close(slave);
  ::close(master);
}

// --- two hosts: network namespaces ---

bool run(const std::string& cmd) { return std::system((cmd + " >/dev/null 2>&1").c_str()) == 0; }

struct Netns {
  std::string a, b, va, vb;
  bool ok = false;
  Netns() {
    const std::string id = std::to_string(::getpid() % 100000);
    a = "omxjs_a" + id;
    b = "omxjs_b" + id;
    va = "omxa" + id;  // interface names: at most 15 characters
    vb = "omxb" + id;
    if (!run("ip netns add " + a)) return;
    ok = run("ip netns add " + b) && run("ip link add " + va + " type veth peer name " + vb) &&
         run("ip link set " + va + " netns " + a) && run("ip link set " + vb + " netns " + b) &&
         run("ip -n " + a + " addr add 10.211.0.1/24 dev " + va) &&
         run("ip -n " + b + " addr add 10.211.0.2/24 dev " + vb) && run("ip -n " + a + " link set lo up") &&
         run("ip -n " + b + " link set lo up") && run("ip -n " + a + " link set " + va + " up") &&
         run("ip -n " + b + " link set " + vb + " up");
  }
  ~Netns() {
    run("ip netns del " + a);
    run("ip netns del " + b);
  }
};

std::string cyclone_xml(const std::string& iface, const std::string& peer) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain id=\"any\"><General><Interfaces>"
         "<NetworkInterface name=\"" + iface + "\"/></Interfaces><AllowMulticast>false</AllowMulticast></General>"
         "<Discovery><ParticipantIndex>auto</ParticipantIndex><Peers><Peer address=\"" + peer +
         "\"/></Peers></Discovery></Domain></CycloneDDS>\n";
}

TEST(RemoteJoystick, TwoHostsOverAVethPairBetweenNetworkNamespaces) {
  Netns ns;
  if (!run("ip netns list")) GTEST_SKIP() << "no `ip` command: cannot build the two-host set-up";
  if (ns.a.empty() || !run("ip netns list | grep -q " + ns.a)) {
    GTEST_SKIP() << "`ip netns add` refused (needs root or CAP_SYS_ADMIN + CAP_NET_ADMIN): two-host test skipped";
  }
  ASSERT_TRUE(ns.ok) << "network namespaces created, but the veth pair could not be set up";
  const auto dir = test::temp_dir("remote_joystick_netns");
  // Joystick host A (10.211.0.1) and executive host B (10.211.0.2): each
  // binds to its veth end and has the other as its only peer.
  const std::string xa = test::write_file(dir / "host_a.xml", cyclone_xml(ns.va, "10.211.0.2"));
  const std::string xb = test::write_file(dir / "host_b.xml", cyclone_xml(ns.vb, "10.211.0.1"));
  const int dom = 63;
  const std::string out = (dir / "out").string();
  std::vector<std::string> ea = {"/usr/sbin/ip", "netns", "exec", ns.b};
  for (const auto& s : executive_args(out, dom, 10.0,
                                      {"--set", "dds.config=" + xb, "--set", "tasks.joystick.params.config=" + xb}))
    ea.push_back(s);
  std::vector<std::string> ja = {"/usr/sbin/ip", "netns", "exec", ns.a};
  for (const auto& s : joystick_args(dom, {"--config", xa, "--duration", "20"})) ja.push_back(s);
  Child exec(ea, (dir / "exec").string());
  Child js(ja, (dir / "js").string());
  ASSERT_TRUE(exec.wait(90)) << "the executive did not finish";
  EXPECT_EQ(exec.exit_code(), 0) << exec.output();
  js.signal(SIGTERM);
  ASSERT_TRUE(js.wait(10));
  EXPECT_EQ(js.exit_code(), 0) << js.output();
  // It really went over the veth, both ways: the executive took the
  // joystick's samples, the joystick the executive's feedback.
  const std::string jo = js.output();
  const auto at = jo.find("feedback: ");
  ASSERT_NE(at, std::string::npos) << jo;
  EXPECT_GT(std::stol(jo.substr(at + 10)), 100L) << jo;
  const std::string summary = test::read_file(std::filesystem::path(out) / "summary.json");
  EXPECT_GE(summary_metric(summary, "resumes").value_or(0), 1.0) << summary << exec.output() << js.output();
  EXPECT_GT(summary_metric(summary, "samples_ok").value_or(0), 300.0) << summary;
  EXPECT_GT(summary_metric(summary, "feedback_sent").value_or(0), 300.0) << summary;
  const Log log(test::read_file(std::filesystem::path(out) / "log.csv"));
  ASSERT_GT(log.rows, 500u);
  expect_failsafe_invariants(log);
  const auto& x = log["state.p_WB.x"];
  EXPECT_GT(x.back() - x.front(), 0.3) << "the vehicle did not fly forward";
}

}  // namespace
}  // namespace omniexec
