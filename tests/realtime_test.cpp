// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// Real-time mode, by behaviour (never by wall-clock thresholds): the paced
// clock's skip policy keeps the phase, deadline misses are counted exactly
// with injected overruns, abort-after-N aborts, refused real-time set-up is
// reported (and fatal with require_realtime), signals end a realtime run
// cleanly.
#include <gtest/gtest.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <linux/capability.h>

#include "clock.hpp"
#include "support.hpp"

namespace omniexec {
namespace {

TEST(PacedClock, SkipKeepsThePhase) {
  PacedClock clock;
  clock.start(0.010);  // 10 ms
  const std::int64_t r0 = clock.next_release_ns();
  const std::int64_t T = clock.period_ns();
  ASSERT_EQ(T, 10000000);
  // Tick 0 ends in time: the next release is r0 + T.
  EXPECT_FALSE(clock.finish_tick(r0 + T / 2));
  EXPECT_EQ(clock.next_release_ns(), r0 + T);
  // Tick 1 (released at r0 + T) ends at r0 + 3.5 T: missed, releases r0 + 2T
  // and r0 + 3T have passed and are skipped; the next is r0 + 4T.
  EXPECT_TRUE(clock.finish_tick(r0 + 3 * T + T / 2));
  EXPECT_EQ(clock.next_release_ns(), r0 + 4 * T);
  EXPECT_EQ(clock.skipped(), 2);
  // Ending exactly at the next release is not a miss.
  EXPECT_FALSE(clock.finish_tick(r0 + 5 * T));
  EXPECT_EQ((clock.next_release_ns() - r0) % T, 0);
}

TEST(PacedClock, ScaledRunsFasterOrSlower) {
  PacedClock fast(4.0, "scaled");
  fast.start(0.010);
  EXPECT_EQ(fast.period_ns(), 2500000);
  PacedClock slow(0.5, "scaled");
  slow.start(0.010);
  EXPECT_EQ(slow.period_ns(), 20000000);
  EXPECT_THROW(make_clock("scaled", 0.0), std::invalid_argument);
  EXPECT_THROW(make_clock("wallclock"), std::invalid_argument);
}

// 4 Hz: a 250 ms period; a 0.4 s burn overruns by 150 ms, so each burn is
// exactly one miss and skips exactly one release (the run has margins of
// 100 ms or more either side against machine noise).
std::string burn_scenario(const std::string& ticks, const std::string& extra = "") {
  return "name: burn\nduration: 3\nrate: 4\nclock: realtime\n"
         "realtime: {priority: 10" + extra + "}\n"
         "plant: {plugin: integrator}\n"
         "tasks:\n  b: {plugin: burn, params: {burn: 0.4, ticks: " + ticks + "}}\n";
}

TEST(Realtime, DeadlineMissesEqualInjectedOverruns) {
  const auto dir = test::temp_dir("rt_misses");
  const std::string s = test::write_file(dir / "s.yaml", burn_scenario("[2, 5, 9, -1, -1, -1, -1, -1]"));
  auto r = test::run_cli({"run", s, "--out", (dir / "out").string()});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const YAML::Node j = YAML::LoadFile((dir / "out" / "summary.json").string());
  EXPECT_EQ(j["clock"].as<std::string>(), "realtime");
  EXPECT_EQ(j["deadline_misses"].as<int>(), 3);
  EXPECT_EQ(j["skipped_releases"].as<int>(), 3);
  EXPECT_EQ(j["ticks"].as<int>(), 13);  // skipping releases never skips ticks
  EXPECT_EQ(j["timing"]["wakeup"]["count"].as<int>(), 13);
  EXPECT_EQ(j["timing"]["b"]["count"].as<int>(), 13);
  EXPECT_TRUE(j["timing"]["wakeup"]["p999_ns"].IsDefined());
  // The burns are in the task's own timing: its max is at least the burn.
  EXPECT_GE(j["timing"]["b"]["max_ns"].as<double>(), 0.4e9);
  // The log is the simulated-time log: one row per tick, as in sim.
  EXPECT_EQ(test::check_csv_complete(test::read_file(dir / "out" / "log.csv")), 13u);
}

TEST(Realtime, TimingExpectationsCanFailTheRun) {
  const auto dir = test::temp_dir("rt_expect");
  const std::string s = test::write_file(dir / "s.yaml", burn_scenario("[2, -1, -1, -1, -1, -1, -1, -1]") +
      "expect:\n  - {name: no_misses, timing: deadline_misses, below: 1}\n"
      "  - {name: burn_budget, timing: b, stat: max, below: 0.1}\n"
      "  - {name: sane, timing: tick, stat: count, above: 12}\n");
  auto r = test::run_cli({"run", s, "--out", (dir / "out").string()});
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  const YAML::Node j = YAML::LoadFile((dir / "out" / "summary.json").string());
  EXPECT_FALSE(j["expectations"][0]["pass"].as<bool>());
  EXPECT_EQ(j["expectations"][0]["measured"].as<int>(), 1);
  EXPECT_FALSE(j["expectations"][1]["pass"].as<bool>());
  EXPECT_GE(j["expectations"][1]["measured"].as<double>(), 0.4);
  EXPECT_TRUE(j["expectations"][2]["pass"].as<bool>());
  EXPECT_EQ(j["expectations"][2]["measured"].as<int>(), 13);
}

TEST(Realtime, AbortAfterNConsecutiveMisses) {
  const auto dir = test::temp_dir("rt_abort");
  const std::string s = test::write_file(dir / "s.yaml",
      burn_scenario("[2, 3, 4, 5, -1, -1, -1, -1]", ", overrun: abort, abort_after: 2"));
  auto r = test::run_cli({"run", s, "--out", (dir / "out").string()});
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("aborted after 2 consecutive deadline misses at t = 0.75 s"), std::string::npos) << r.err;
  const YAML::Node j = YAML::LoadFile((dir / "out" / "summary.json").string());
  EXPECT_EQ(j["deadline_misses"].as<int>(), 2);
  EXPECT_EQ(j["ticks"].as<int>(), 4);  // ticks 0..3
  EXPECT_EQ(test::check_csv_complete(test::read_file(dir / "out" / "log.csv")), 4u);
}

// Run omniexec in a child that cannot get SCHED_FIFO or lock memory:
// RLIMIT_RTPRIO and RLIMIT_MEMLOCK at 0 and, when root, CAP_SYS_NICE and
// CAP_IPC_LOCK dropped from the capability bounding set (so the exec'd
// program does not get them back).
test::CliResult run_unprivileged(const std::vector<std::string>& args, const std::string& tag) {
  const auto dir = std::filesystem::path(OMNIEXEC_BINARY_DIR) / "tests" / "tmp" / "cli_capture";
  std::filesystem::create_directories(dir);
  const std::string out = (dir / (tag + ".out")).string(), err = (dir / (tag + ".err")).string();
  const pid_t pid = fork();
  if (pid == 0) {
    rlimit zero{0, 0};
    setrlimit(RLIMIT_RTPRIO, &zero);
    setrlimit(RLIMIT_MEMLOCK, &zero);
    if (geteuid() == 0) {
      prctl(PR_CAPBSET_DROP, CAP_SYS_NICE, 0, 0, 0);
      prctl(PR_CAPBSET_DROP, CAP_IPC_LOCK, 0, 0, 0);
    }
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(o, 1);
    dup2(e, 2);
    std::vector<std::string> all{"omniexec"};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(test::omniexec_binary().c_str(), argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  test::CliResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = test::read_file(out);
  r.err = test::read_file(err);
  return r;
}

TEST(Realtime, RefusedSchedFifoIsReportedAndRunsOn) {
  const auto dir = test::temp_dir("rt_refused");
  const std::string s = test::write_file(dir / "s.yaml", burn_scenario("[-1, -1, -1, -1, -1, -1, -1, -1]"));
  auto r = run_unprivileged({"run", s, "--out", (dir / "out").string(), "--set", "duration=0.5"}, "rt_refused");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.err.find("omniexec: realtime: SCHED_FIFO priority 10 refused (EPERM: Operation not permitted; "
                       "needs CAP_SYS_NICE or RLIMIT_RTPRIO >= 10, RLIMIT_RTPRIO is 0): the tick thread stays SCHED_OTHER"),
            std::string::npos) << r.err;
  const YAML::Node j = YAML::LoadFile((dir / "out" / "summary.json").string());
  EXPECT_FALSE(j["realtime"]["sched_fifo"].as<bool>());
#if !defined(__SANITIZE_ADDRESS__)  // ASan's mlockall interceptor does nothing and succeeds
  EXPECT_NE(r.err.find("omniexec: realtime: mlockall refused"), std::string::npos) << r.err;
  EXPECT_FALSE(j["realtime"]["memory_locked"].as<bool>());
  EXPECT_EQ(j["realtime"]["refusals"].size(), 2u);
#endif
  EXPECT_EQ(j["ticks"].as<int>(), 3);
}

TEST(Realtime, RequireRealtimeExitsTwoBeforeTheFirstTick) {
  const auto dir = test::temp_dir("rt_required");
  const std::string s = test::write_file(dir / "s.yaml",
      "require_realtime: true\n" + burn_scenario("[-1, -1, -1, -1, -1, -1, -1, -1]"));
  auto r = run_unprivileged({"run", s, "--out", (dir / "out").string()}, "rt_required");
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("require_realtime is true but the system refused:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("SCHED_FIFO priority 10 refused"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "summary.json"));
  // Nothing ticked: the log holds the header only.
  EXPECT_EQ(test::lines(test::read_file(dir / "out" / "log.csv")).size(), 1u);
}

TEST(Realtime, SignalEndsARealtimeRunCleanly) {
  const std::string scenario =
      "name: rtsig\nduration: 100000\nrate: 1000\nclock: scaled\nrealtime: {scale: 10, priority: 10}\n"
      "plant: {plugin: integrator, remap: {u: rate_cmd}}\n"
      "signals:\n  v: {type: scalar, init: {value: 1}}\n"
      "tasks:\n  a: {plugin: relay, params: {mass: 1}, remap: {in: v, out: rate_cmd, steps: sa}}\n"
      "record: {rate: 100}\n";
  test::interrupt_run(SIGINT, scenario, {"--quiet"});
}

}  // namespace
}  // namespace omniexec
