// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// omniexec-monitor (tools/monitor) against real omniexec runs on loopback:
// record writes complete CSV rows and stops cleanly on SIGINT, latency prints
// its table, unknown topics are named with the valid ones listed, --help is
// complete. Behaviour only: counts, names, values, order; no timing thresholds.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <fcntl.h>

#include <chrono>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "dds_bridge.hpp"
#include "support.hpp"
#include "support/dds_isolation.hpp"
#include "support/dds_sockets.hpp"

extern char** environ;

namespace omniexec {
namespace {

constexpr int kDomain = 71;  // apart from dds_test (41..) and dds_ros2_test (61..)

void use_loopback() { test::use_isolated_loopback(); }
std::string monitor_binary() { return std::string(OMNIEXEC_BINARY_DIR) + "/bin/omniexec-monitor"; }

// omniexec-monitor as a child process, stdout and stderr to files.
struct Monitor {
  pid_t pid = -1;
  std::string out, err;
  Monitor(const std::vector<std::string>& args, const std::filesystem::path& dir, const std::string& tag) {
    out = (dir / (tag + ".out")).string();
    err = (dir / (tag + ".err")).string();
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::vector<std::string> all = {monitor_binary()};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    EXPECT_EQ(posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&fa);
  }
  // Exit code, waiting at most `seconds` (then SIGKILL and -1).
  int wait(double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    int status = 0;
    while (waitpid(pid, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > end) {
        kill(pid, SIGKILL);
        waitpid(pid, &status, 0);
        ADD_FAILURE() << "omniexec-monitor did not exit within " << seconds << " s";
        return -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    pid = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  ~Monitor() {
    if (pid > 0) {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
    }
  }
};

// A paced run (the monitor sees it live): hover_step for `seconds`, state at
// 1 kHz, with the ROS 2 mirrors.
test::CliResult paced_run(const std::filesystem::path& dir, int domain, double seconds) {
  return test::run_cli({"run", test::source_path("scenarios/hover_step.yaml"), "--out", dir.string(), "-q",
                        "--set", "dds.domain=" + std::to_string(domain), "--set", "dds.ros2=true", "--set",
                        "clock=realtime", "--set", "realtime.lock_memory=false", "--set",
                        "duration=" + std::to_string(seconds), "--set", "expect=[]", "--set", "timeline=[]",
                        "--set", "dds.topics={state: {rate: 1000}, reference: {rate: 100}}"},
                       "dds_monitor");
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::stringstream s(line);
  for (std::string c; std::getline(s, c, sep);) out.push_back(c);
  return out;
}

TEST(DdsMonitor, RecordWritesCompleteCsvAndStopsOnSigint) {
  use_loopback();
  const auto dir = test::temp_dir("dds_monitor_record");
  const auto rec = dir / "rec";
  const int dom = kDomain;
  // --seconds 0: until SIGINT.
  Monitor mon({"record", "state", "rt/omniexec/pose", "--out", rec.string(), "--domain", std::to_string(dom),
               "--wait", "20"},
              dir, "record");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto r = paced_run(dir, dom, 2.0);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(kill(mon.pid, SIGINT), 0);
  EXPECT_EQ(mon.wait(10), 0) << test::read_file(mon.err);
  const std::string out = test::read_file(mon.out);
  EXPECT_NE(out.find("samples of omniexec/state to " + (rec / "omniexec_state.csv").string()), std::string::npos)
      << out;

  const std::string state_csv = test::read_file(rec / "omniexec_state.csv");
  const std::string pose_csv = test::read_file(rec / "rt_omniexec_pose.csv");
  const std::size_t n_state = test::check_csv_complete(state_csv);
  const std::size_t n_pose = test::check_csv_complete(pose_csv);
  EXPECT_GT(n_state, 0u);
  EXPECT_GT(n_pose, 0u);
  EXPECT_LE(n_state, 2001u);
  const auto sl = test::lines(state_csv);
  const auto pl = test::lines(pose_csv);
  EXPECT_EQ(sl[0],
            "source_timestamp_ns,reception_ns,tick,t,p_WB.x,p_WB.y,p_WB.z,q_WB.w,q_WB.x,q_WB.y,q_WB.z,v_WB_W.x,"
            "v_WB_W.y,v_WB_W.z,w_WB_B.x,w_WB_B.y,w_WB_B.z");
  EXPECT_EQ(pl[0],
            "source_timestamp_ns,reception_ns,stamp_sec,stamp_nanosec,frame_id,position.x,position.y,position.z,"
            "orientation.x,orientation.y,orientation.z,orientation.w");
  // The pose rows carry the same numbers as the state rows of the same tick
  // (both written from one queued row); the cells are round-trip exact.
  std::map<long long, std::vector<std::string>> state_by_tick;
  for (std::size_t i = 1; i < sl.size(); ++i) {
    const auto c = split(sl[i], ',');
    ASSERT_EQ(c.size(), 17u);
    EXPECT_LE(std::stoll(c[0]), std::stoll(c[1])) << "source timestamp after reception";
    state_by_tick[std::stoll(c[2])] = c;
  }
  std::size_t compared = 0;
  for (std::size_t i = 1; i < pl.size(); ++i) {
    const auto c = split(pl[i], ',');
    ASSERT_EQ(c.size(), 12u);
    EXPECT_EQ(c[4], "world");
    const long long tick = std::stoll(c[2]) * 1000 + std::stoll(c[3]) / 1000000;
    const auto it = state_by_tick.find(tick);
    if (it == state_by_tick.end()) continue;  // best-effort native sample lost
    const auto& s = it->second;
    EXPECT_EQ(c[5], s[4]) << "x, tick " << tick;
    EXPECT_EQ(c[6], s[5]) << "y, tick " << tick;
    EXPECT_EQ(c[7], s[6]) << "z, tick " << tick;
    EXPECT_EQ(c[11], s[7]) << "w, tick " << tick;
    ++compared;
  }
  EXPECT_GT(compared, 0u);
}

TEST(DdsMonitor, LatencyPrintsATablePerTopic) {
  use_loopback();
  const auto dir = test::temp_dir("dds_monitor_latency");
  const int dom = kDomain + 1;
  Monitor mon({"latency", "state", "rt/omniexec/twist", "--count", "200", "--domain", std::to_string(dom), "--wait",
               "20", "--seconds", "30"},
              dir, "latency");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto r = paced_run(dir, dom, 2.0);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(mon.wait(30), 0) << test::read_file(mon.err);
  const auto text = test::lines(test::read_file(mon.out));
  ASSERT_EQ(text.size(), 4u) << test::read_file(mon.out);
  EXPECT_EQ(text[0].rfind("# one-way latency", 0), 0u);
  for (std::size_t i = 2; i < 4; ++i) {
    std::istringstream ls(text[i]);
    std::string topic;
    long n = 0;
    double mn = -1, p50 = -1, p99 = -1, mx = -1;
    ASSERT_TRUE(ls >> topic >> n >> mn >> p50 >> p99 >> mx) << text[i];
    EXPECT_EQ(topic, i == 2 ? "omniexec/state" : "rt/omniexec/twist");
    EXPECT_EQ(n, 200);  // --count per topic
    EXPECT_GT(mn, 0.0);  // same host, same clock: reception after the write
    EXPECT_LE(mn, p50);
    EXPECT_LE(p50, p99);
    EXPECT_LE(p99, mx);
  }
}

TEST(DdsMonitor, UnknownTopicIsNamedWithTheValidOnes) {
  use_loopback();
  const auto dir = test::temp_dir("dds_monitor_unknown");
  const int dom = kDomain + 2;
  std::thread run([&] { EXPECT_EQ(paced_run(dir, dom, 3.0).code, 0); });
  Monitor mon({"hz", "no_such_topic", "--domain", std::to_string(dom), "--wait", "2"}, dir, "unknown");
  EXPECT_EQ(mon.wait(20), 1);
  run.join();
  const std::string err = test::read_file(mon.err);
  EXPECT_NE(err.find("topic 'omniexec/no_such_topic': no writer seen within 2 s"), std::string::npos) << err;
  for (const char* t : {"omniexec/state  (omniexec::dds::State)", "omniexec/reference  (omniexec::dds::Reference)",
                        "rt/omniexec/pose  (geometry_msgs::msg::dds_::PoseStamped_)",
                        "rt/omniexec/twist  (geometry_msgs::msg::dds_::TwistStamped_)"}) {
    EXPECT_NE(err.find(t), std::string::npos) << t << " not listed in:\n" << err;
  }
}

TEST(DdsMonitor, HelpListsEveryCommand) {
  const auto dir = test::temp_dir("dds_monitor_help");
  Monitor mon({"--help"}, dir, "help");
  EXPECT_EQ(mon.wait(10), 0);
  const std::string out = test::read_file(mon.out);
  for (const char* c : {"list", "echo", "hz", "record", "latency", "CYCLONEDDS_URI"}) {
    EXPECT_NE(out.find(c), std::string::npos) << c;
  }
  Monitor rec({"record", "--help"}, dir, "help_record");
  EXPECT_EQ(rec.wait(10), 0);
  const std::string r = test::read_file(rec.out);
  for (const char* c : {"--out", "--seconds", "--count", "--wait", "--domain", "SIGINT", "source_timestamp_ns"}) {
    EXPECT_NE(r.find(c), std::string::npos) << c;
  }
  Monitor lat({"latency", "--help"}, dir, "help_latency");
  EXPECT_EQ(lat.wait(10), 0);
  EXPECT_NE(test::read_file(lat.out).find("source timestamp"), std::string::npos);
  Monitor bad({"record", "state"}, dir, "no_out");  // --out is required
  EXPECT_NE(bad.wait(10), 0);
  EXPECT_NE(test::read_file(bad.err).find("--out"), std::string::npos) << test::read_file(bad.err);
}

// What `omniexec-monitor --help` says it binds is what it binds (docs/dds.md,
// "What is bound, what is reachable"): with the shipped loopback.xml it
// sends on loopback only, but Cyclone DDS 0.10 binds its two receive
// sockets to 0.0.0.0; read from /proc while it runs. And --vehicle-id
// expands a key to the vehicle's topic (a run with dds.vehicle_id).
TEST(DdsMonitor, BindsWhatItsHelpSaysAndReadsAVehiclesTopics) {
  use_loopback();
  const auto dir = test::temp_dir("dds_monitor_binding");
  Monitor help({"--help"}, dir, "help_bind");
  EXPECT_EQ(help.wait(10), 0);
  const std::string h = test::read_file(help.out);
  EXPECT_EQ(h.find("Binds to loopback"), std::string::npos) << h;
  for (const char* c : {"sends on the loopback interface only", "binds its two receive sockets to 0.0.0.0",
                        "7410 + 250 domain + 2 i", "firewall them", "--vehicle-id"}) {
    EXPECT_NE(h.find(c), std::string::npos) << c << " not in\n" << h;
  }
  const int dom = kDomain + 5;
  Monitor mon({"echo", "state", "--vehicle-id", "uav9", "--domain", std::to_string(dom), "--count", "3", "--seconds",
               "30", "--wait", "30"},
              dir, "echo_vehicle");
  test::expect_loopback_binding(mon.pid, dom, "omniexec-monitor");
  const auto r = test::run_cli({"run", test::source_path("scenarios/hover_step.yaml"), "--out", dir.string(), "-q",
                                "--no-plots", "--set", "dds.domain=" + std::to_string(dom), "--set",
                                "dds.vehicle_id=uav9", "--set", "clock=realtime", "--set",
                                "realtime.lock_memory=false", "--set", "duration=4", "--set", "expect=[]", "--set",
                                "dds.topics={state: {rate: 100}}"},
                               "dds_monitor");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(mon.wait(30), 0) << test::read_file(mon.err);
  const auto text = test::lines(test::read_file(mon.out));
  ASSERT_EQ(text.size(), 3u) << test::read_file(mon.out) << test::read_file(mon.err);
  for (const auto& l : text) EXPECT_EQ(l.rfind("tick ", 0), 0u) << l;
}

}  // namespace
}  // namespace omniexec
