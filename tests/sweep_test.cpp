// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// `omniexec sweep` through the real binary: a grid and a list of --set
// variations in parallel processes, one row per run, a failed run a row with
// its error (tools/omniexec/sweep_command.cpp, docs/sweeps.md).
#include <gtest/gtest.h>
#include <poll.h>
#include <pty.h>

#include <cerrno>
#include <cstdio>

#include "support.hpp"

namespace omniexec {
namespace {

namespace fs = std::filesystem;

const char* kScenario =
    "name: sw\nduration: 0.3\nrate: 1000\nseed: 7\n"
    "plant: {plugin: integrator, remap: {u: rate_cmd}}\n"
    "signals:\n  v: {type: scalar, init: {value: 1}}\n"
    "tasks:\n"
    "  a: {plugin: relay, params: {mass: 1}, remap: {in: v, out: rate_cmd, steps: sa}}\n"
    "record: {rate: 100}\n"
    "expect:\n  - {name: small_x, metric: x.value, stat: final, below: 0.7}\n"
    "metrics:\n  - {name: peak, metric: rate_cmd.value, stat: max}\n";

TEST(Sweep, GridAndListOneRowPerRunFailuresKept) {
  const auto dir = test::temp_dir("sweep_grid");
  test::write_file(dir / "s.yaml", kScenario);
  const std::string sw = test::write_file(dir / "sweep.yaml",
      "name: t\nscenarios: [s.yaml]\n"
      "grid:\n"
      "  - {name: v0, key: signals.v.init.value, values: [1, 2]}\n"
      "  - name: mass\n    values:\n"
      "      - {label: light, set: {tasks.a.params.mass: 1}}\n"
      "      - {label: bad, set: {tasks.a.params.mass: -1}}\n"
      "list:\n  - {label: long, set: {duration: 1.0}}\n"
      "metrics: [peak, small_x]\njobs: 2\n");
  auto r = test::run_cli({"sweep", sw, "--out", (dir / "out").string()}, "sweep");
  EXPECT_EQ(r.code, 1) << r.out << r.err;  // some runs not ok
  const auto rows = test::lines(test::read_file(dir / "out" / "results.csv"));
  ASSERT_EQ(rows.size(), 6u) << test::read_file(dir / "out" / "results.csv");
  EXPECT_EQ(rows[0], "run,scenario,v0,mass,exit,ok,peak,small_x,error");
  // The relay sends v + 1; x' = v + 1 over 0.3 s: 0.6 (v = 1, ok), 0.9 (v = 2, fails small_x).
  EXPECT_EQ(rows[1].substr(0, 26), "000,s,1,light,0,true,2,0.6") << rows[1];
  EXPECT_EQ(rows[2].substr(0, 22), "001,s,1,bad,2,false,,,") << rows[2];
  EXPECT_NE(rows[2].find("-1 is outside [0, 100]"), std::string::npos) << rows[2];
  EXPECT_EQ(rows[3].substr(0, 26), "002,s,2,light,1,false,3,0.") << rows[3];
  EXPECT_NE(rows[3].find("failed: small_x"), std::string::npos) << rows[3];
  EXPECT_EQ(rows[5].substr(0, 20), "004,s,long,,1,false,") << rows[5];
  for (const char* run : {"000", "002", "004"}) {
    EXPECT_TRUE(fs::exists(dir / "out" / "runs" / run / "summary.json")) << run;
  }
  const std::string md = test::read_file(dir / "out" / "results.md");
  EXPECT_NE(md.find("| 000 | s | 1 | light | 0 | true | 2 | 0.6 |"), std::string::npos) << md;
  EXPECT_NE(r.out.find("sweep: 5/5"), std::string::npos) << r.out;  // plain lines, not a terminal
}

// Three runs, one at a time, so they finish in order (the bar's labels are known).
std::string three_run_sweep(const fs::path& dir) {
  test::write_file(dir / "s.yaml", kScenario);
  return test::write_file(dir / "sweep.yaml",
      "name: t\nscenarios: [s.yaml]\n"
      "grid:\n  - {name: v0, key: signals.v.init.value, values: [1, 2, 3]}\n"
      "metrics: [peak]\njobs: 1\n");
}

// What `omniexec sweep` writes to its terminal: run under a real
// pseudo-terminal (forkpty), all of its output read from the master side.
struct PtyResult {
  int code = -1;
  std::string out;
};
PtyResult run_in_pty(const std::vector<std::string>& args) {
  PtyResult r;
  int master = -1;
  const pid_t pid = forkpty(&master, nullptr, nullptr, nullptr);
  if (pid < 0) {
    ADD_FAILURE() << "forkpty failed: errno " << errno;
    return r;
  }
  if (pid == 0) {
    std::vector<std::string> a{"omniexec"};
    a.insert(a.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& s : a) argv.push_back(s.data());
    argv.push_back(nullptr);
    execv(test::omniexec_binary().c_str(), argv.data());
    _exit(127);
  }
  // Until the child closes the terminal (read returns 0, or EIO on Linux);
  // bounded so that a hung child fails the test instead of blocking it.
  for (int idle_s = 0; idle_s < 300;) {
    pollfd p{master, POLLIN, 0};
    const int n = poll(&p, 1, 1000);
    if (n == 0) {
      ++idle_s;
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    char buf[4096];
    const ssize_t got = n > 0 ? read(master, buf, sizeof buf) : -1;
    if (got <= 0) break;
    r.out.append(buf, static_cast<std::size_t>(got));
  }
  close(master);
  int status = 0;
  if (waitpid(pid, &status, 0) == pid) r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

TEST(Sweep, ProgressBarOnATerminal) {
  const auto dir = test::temp_dir("sweep_pty");
  const std::string sw = three_run_sweep(dir);
  const PtyResult r = run_in_pty({"sweep", sw, "--out", (dir / "out").string()});
  ASSERT_EQ(r.code, 1) << r.out;  // runs 2 and 3 fail small_x
  // One bar redrawn in place (carriage return, no line feed) after each run:
  // 30 cells, filled 10, 20, 30 of them, the count and the run's label.
  const std::string hashes(30, '#');
  for (int done = 1; done <= 3; ++done) {
    const std::string bar = "\r[" + hashes.substr(0, 10 * done) + std::string(30 - 10 * done, ' ') + "] " +
                            std::to_string(done) + "/3 s " + std::to_string(done);
    EXPECT_NE(r.out.find(bar), std::string::npos) << "no bar '" << bar.substr(1) << "' in:\n" << r.out;
  }
  // Between the bars no new line: the bar stays on one terminal line, and
  // only the finished bar ends it (the terminal shows "\n" as "\r\n").
  const auto first = r.out.find("\r[");
  const auto full = r.out.find("\r[" + hashes + "] 3/3");
  ASSERT_NE(first, std::string::npos);
  ASSERT_NE(full, std::string::npos);
  EXPECT_EQ(r.out.substr(first, full - first).find('\n'), std::string::npos) << r.out;
  const auto end_of_bar = r.out.find('\n', full);
  ASSERT_NE(end_of_bar, std::string::npos);
  EXPECT_EQ(r.out.substr(end_of_bar + 1).rfind("omniexec: sweep t: 3 runs, 2 not ok; wrote ", 0), 0u) << r.out;
  EXPECT_EQ(r.out.find("sweep: 1/3"), std::string::npos) << r.out;  // no plain lines on a terminal
  EXPECT_EQ(test::lines(test::read_file(dir / "out" / "results.csv")).size(), 4u);
}

TEST(Sweep, PlainLinesIntoAPipe) {
  const auto dir = test::temp_dir("sweep_pipe");
  const std::string sw = three_run_sweep(dir);
  const std::string cmd = test::shell_quote(test::omniexec_binary()) + " sweep " + test::shell_quote(sw) +
                          " --out " + test::shell_quote((dir / "out").string()) + " 2>/dev/null </dev/null";
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = fread(buf, 1, sizeof buf, pipe)) > 0;) out.append(buf, n);
  const int status = pclose(pipe);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1) << out;  // runs 2 and 3 fail small_x
  EXPECT_EQ(out.find('\r'), std::string::npos) << out;  // no bar
  EXPECT_EQ(out.find('#'), std::string::npos) << out;
  const auto rows = test::lines(out);
  ASSERT_EQ(rows.size(), 5u) << out;  // the header line, one line per run, the summary line
  EXPECT_EQ(rows[0].rfind("omniexec: sweep t: 3 runs, 1 in parallel, into ", 0), 0u) << rows[0];
  EXPECT_EQ(rows[1], "sweep: 1/3 s 1: ok");
  EXPECT_EQ(rows[2], "sweep: 2/3 s 2: failed (failed: small_x)");  // x = 0.9 > 0.7
  EXPECT_EQ(rows[3], "sweep: 3/3 s 3: failed (failed: small_x)");
  EXPECT_EQ(rows[4].rfind("omniexec: sweep t: 3 runs, 2 not ok; wrote ", 0), 0u) << rows[4];
}

TEST(Sweep, BadSweepFileExitsTwo) {
  const auto dir = test::temp_dir("sweep_bad");
  std::string sw = test::write_file(dir / "a.yaml", "name: t\nscenarios: [none.yaml]\n");
  auto r = test::run_cli({"sweep", sw}, "sweep");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(sw + ":2:"), std::string::npos) << r.err;
  sw = test::write_file(dir / "b.yaml", "name: t\nscenario: x.yaml\ngird: []\n");
  r = test::run_cli({"sweep", sw}, "sweep");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(sw + ":3:1: unknown key 'gird'"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace omniexec
