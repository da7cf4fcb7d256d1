// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// `omniexec timing`: the machine's own periodic-wake-up limit (a bare loop)
// against the scenario's full stack, same rate, priority and pinning.
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "omniexec/format.hpp"
#include "clock.hpp"
#include "commands.hpp"
#include "executive.hpp"
#include "json.hpp"
#include "timing.hpp"

namespace omniexec::cli {
namespace fs = std::filesystem;

namespace {

struct LoopResult {
  Histogram wakeup;
  std::int64_t late = 0;  // wake-ups later than one period
  std::int64_t misses = 0;
  std::int64_t skipped = 0;
};

// The bare loop: wait for each release, do nothing, account.
LoopResult bare_loop(double rate_hz, double duration_s) {
  LoopResult r;
  PacedClock clock;
  clock.start(1.0 / rate_hz);
  const auto n = static_cast<std::int64_t>(std::llround(duration_s * rate_hz)) + 1;
  for (std::int64_t k = 0; k < n; ++k) {
    const std::int64_t latency = clock.wait_release();
    r.wakeup.record(latency);
    if (latency > clock.period_ns()) ++r.late;
    if (clock.finish_tick(monotonic_ns())) ++r.misses;
  }
  r.skipped = clock.skipped();
  return r;
}

struct CyclictestResult {
  bool ran = false;
  std::string line;
  double min_us = 0, avg_us = 0, max_us = 0;
};

CyclictestResult run_cyclictest(double rate_hz, double duration_s, int priority, int cpu) {
  CyclictestResult c;
  if (std::system("command -v cyclictest >/dev/null 2>&1") != 0) {
    c.line = "cyclictest not installed (apt-get install rt-tests)";
    return c;
  }
  const long interval_us = std::lround(1e6 / rate_hz);
  const long loops = std::lround(duration_s * rate_hz);
  std::ostringstream cmd;
  cmd << "cyclictest -q -m -p " << priority << " -i " << interval_us << " -l " << loops;
  if (cpu >= 0) cmd << " -a " << cpu;
  cmd << " 2>&1";
  FILE* p = popen(cmd.str().c_str(), "r");
  if (p == nullptr) {
    c.line = "could not start cyclictest";
    return c;
  }
  char buf[512];
  std::string out;
  while (std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
  pclose(p);
  // "T: 0 ( 1234) P:80 I:1000 C:  60000 Min:  5 Act:  9 Avg:  12 Max:  345"
  const auto pos = out.find("Min:");
  if (pos == std::string::npos) {
    c.line = "cyclictest output not understood: " + out.substr(0, 200);
    return c;
  }
  long mn = 0, act = 0, avg = 0, mx = 0;
  if (std::sscanf(out.c_str() + pos, "Min: %ld Act: %ld Avg: %ld Max: %ld", &mn, &act, &avg, &mx) == 4) {
    c.ran = true;
    c.min_us = static_cast<double>(mn);
    c.avg_us = static_cast<double>(avg);
    c.max_us = static_cast<double>(mx);
  }
  c.line = out.substr(out.rfind('\n', out.size() - 2) + 1);
  return c;
}

double us(std::int64_t ns) { return static_cast<double>(ns) * 1e-3; }

void print_side_by_side(const Histogram& bare, const Histogram& stack) {
  std::printf("\n  wake-up latency [us]      bare loop    full stack     ratio\n");
  auto row = [&](const char* name, std::int64_t a, std::int64_t b) {
    std::printf("    %-22s %10.1f    %10.1f    %6.2f\n", name, us(a), us(b),
                a > 0 ? static_cast<double>(b) / static_cast<double>(a) : 0.0);
  };
  row("p50", bare.quantile(0.5), stack.quantile(0.5));
  row("p99", bare.quantile(0.99), stack.quantile(0.99));
  row("p99.9", bare.quantile(0.999), stack.quantile(0.999));
  row("max", bare.max(), stack.max());
  // Octave histogram, side by side.
  std::printf("\n  latency up to      bare loop   full stack   (wake-ups per power-of-two bin)\n");
  std::int64_t lo = 0;
  for (std::int64_t edge = 1024; edge <= (std::int64_t{1} << 36); edge *= 2) {
    const std::int64_t a = bare.count_between(lo, edge), b = stack.count_between(lo, edge);
    if (a || b) std::printf("    %10.1f us  %10lld   %10lld\n", us(edge), static_cast<long long>(a), static_cast<long long>(b));
    lo = edge;
    if (edge > bare.max() && edge > stack.max()) break;
  }
}

}  // namespace

int timing(const TimingArgs& args) {
  std::vector<std::string> sets{"clock=realtime", "duration=" + format_double(args.duration_s)};
  if (args.rate_hz > 0) sets.push_back("rate=" + format_double(args.rate_hz));
  if (args.priority > 0) sets.push_back("realtime.priority=" + std::to_string(args.priority));
  if (args.cpu >= -1) sets.push_back("realtime.cpu=" + std::to_string(args.cpu));
  PluginLoader loader;
  std::unique_ptr<Executive> exec = build_run(args.scenario, sets, loader);
  if (!exec) return kExitBadInput;
  const Scenario& scenario = exec->scenario();
  const fs::path out = args.out.empty() ? fs::path("out") / "timing" : fs::path(args.out);
  if (!make_output_folder(out)) return kExitBadInput;
  const RealtimeConfig& c = scenario.realtime;
  const RealtimeReport granted = apply_realtime(realtime_options(c));
  for (const auto& why : granted.refusals) std::fprintf(stderr, "omniexec: realtime: %s\n", why.c_str());
  if (scenario.require_realtime && !granted.all_granted()) return kExitBadInput;

  std::printf("omniexec timing: %g Hz, %g s each, SCHED_FIFO %s priority %d, %s, memory %s\n",
              scenario.rate_hz, args.duration_s, granted.fifo ? "granted" : "REFUSED", c.priority,
              c.cpu >= 0 ? ("CPU " + std::to_string(c.cpu)).c_str() : "not pinned",
              granted.locked ? "locked" : "NOT locked");
  std::printf("  1/2 bare periodic loop ...\n");
  std::fflush(stdout);
  const LoopResult bare = bare_loop(scenario.rate_hz, args.duration_s);
  std::printf("  2/2 full stack of %s ...\n", scenario.name.c_str());
  std::fflush(stdout);
  try {
    exec->start("");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "omniexec: %s\n", e.what());
    return kExitBadInput;
  }
  exec->run();
  const RunSummary r = exec->finish();
  const Histogram* stack = nullptr;
  for (const auto& t : r.timing) {
    if (t.name == "wakeup") stack = &t.histogram;
  }
  print_side_by_side(bare.wakeup, *stack);
  std::printf("\n  deadline misses: full stack %lld (%lld releases skipped); bare loop %lld (%lld skipped), "
              "wake-ups later than one period %lld\n",
              static_cast<long long>(r.deadline_misses), static_cast<long long>(r.skipped_releases),
              static_cast<long long>(bare.misses), static_cast<long long>(bare.skipped),
              static_cast<long long>(bare.late));
  std::printf("  compute per tick [us]: p50 %.1f, p99 %.1f, max %.1f (period %.1f)\n",
              us(r.timing[r.timing.size() - 2].histogram.quantile(0.5)),
              us(r.timing[r.timing.size() - 2].histogram.quantile(0.99)),
              us(r.timing[r.timing.size() - 2].histogram.max()), 1e6 / scenario.rate_hz);
  const double p99_ratio = static_cast<double>(stack->quantile(0.99)) / std::max<std::int64_t>(1, bare.wakeup.quantile(0.99));
  const double max_ratio = static_cast<double>(stack->max()) / std::max<std::int64_t>(1, bare.wakeup.max());
  std::printf("  goal p99 <= 1.1x bare: %.2fx; max <= 1.5x bare: %.2fx; misses <= bare late wake-ups: %s\n",
              p99_ratio, max_ratio, r.deadline_misses <= bare.late ? "yes" : "no");
  CyclictestResult ct;
  if (args.cyclictest) {
    ct = run_cyclictest(scenario.rate_hz, args.duration_s, c.priority, c.cpu);
    if (ct.ran) {
      std::printf("  cyclictest: min %.0f us, avg %.0f us, max %.0f us\n", ct.min_us, ct.avg_us, ct.max_us);
    } else {
      std::printf("  cyclictest: %s\n", ct.line.c_str());
    }
  }
  JsonWriter j;
  j.begin_object();
  j.value("scenario", scenario.name);
  j.value("rate_hz", scenario.rate_hz);
  j.value("duration_s", args.duration_s);
  j.value("sched_fifo", granted.fifo);
  j.value("memory_locked", granted.locked);
  j.value("priority", c.priority);
  j.value("cpu", c.cpu);
  auto hist = [&](const char* key, const Histogram& h) {
    j.begin_object(key);
    j.value("count", h.count());
    j.value("p50_ns", h.quantile(0.5));
    j.value("p99_ns", h.quantile(0.99));
    j.value("p999_ns", h.quantile(0.999));
    j.value("max_ns", h.max());
    j.end_object();
  };
  j.begin_object("bare_loop");
  hist("wakeup", bare.wakeup);
  j.value("deadline_misses", bare.misses);
  j.value("late_wakeups", bare.late);
  j.value("skipped_releases", bare.skipped);
  j.end_object();
  j.begin_object("full_stack");
  hist("wakeup", *stack);
  j.value("deadline_misses", r.deadline_misses);
  j.value("skipped_releases", r.skipped_releases);
  j.end_object();
  j.value("p99_ratio", p99_ratio);
  j.value("max_ratio", max_ratio);
  if (ct.ran) {
    j.begin_object("cyclictest");
    j.value("min_us", ct.min_us);
    j.value("avg_us", ct.avg_us);
    j.value("max_us", ct.max_us);
    j.end_object();
  }
  j.end_object();
  std::string error;
  if (!write_file_atomic(out / "timing.json", j.str(), error) ||
      !write_file_atomic(out / "summary.json", summary_json(scenario, r), error)) {
    std::fprintf(stderr, "omniexec: %s\n", error.c_str());
    return kExitFailed;
  }
  std::printf("  wrote %s and %s\n", (out / "timing.json").c_str(), (out / "summary.json").c_str());
  return r.error.empty() ? kExitOk : kExitFailed;
}

}  // namespace omniexec::cli
