// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The DDS bridge's cost on the tick: DdsBridge::on_tick timed alone, inside
// the executive's real tick (scenarios/hover_step.yaml on the CVODE plant,
// paced at 1 kHz so the writer thread keeps up as in a real run), for
//   1. the six native topics, all at 1 kHz,
//   2. the same with the ROS 2 mirrors on (dds.ros2: true; their work is on
//      the writer thread, so the tick side should not change),
// next to an empty observer (the cost of the two clock reads around the call).
// Each case twice: paced (the real tick at 1 kHz) and hot (on_tick back to
// back, warm caches). Prints p50, p99, max, mean in ns and the bridge's
// counters. Numbers only.
// Run: <build>/bin/dds_tick_bench [--ticks N] [--cpu C]   (default 20000 per case, 20 s each;
//      --cpu pins the tick thread, as realtime.cpu does)
#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "omniexec/paths.hpp"
#include "dds_bridge.hpp"
#include "executive.hpp"
#include "timing.hpp"

namespace omniexec {
namespace {

struct Timed final : TickObserver {
  TickObserver* inner = nullptr;  // nullptr: the empty observer
  std::vector<std::int64_t> ns;
  std::size_t n = 0;
  void on_tick(const TickInfo& info) noexcept override {
    const std::int64_t t0 = monotonic_ns();
    if (inner != nullptr) inner->on_tick(info);
    const std::int64_t t1 = monotonic_ns();
    if (n < ns.size()) ns[n++] = t1 - t0;
  }
};

void report(const char* name, std::vector<std::int64_t> v) {
  std::sort(v.begin(), v.end());
  auto pct = [&](double p) { return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5)]; };
  const double mean = static_cast<double>(std::accumulate(v.begin(), v.end(), std::int64_t{0})) /
                      static_cast<double>(v.size());
  std::printf("%-44s %7zu %8lld %8lld %9lld %8.0f\n", name, v.size(), static_cast<long long>(pct(0.5)),
              static_cast<long long>(pct(0.99)), static_cast<long long>(v.back()), mean);
}

// paced: the executive's real tick at 1 kHz (caches as cold as a real run
// leaves them between ticks on a shared machine). hot: on_tick alone, 500
// calls back to back per burst (tick numbers advancing, the bus unchanged),
// then 0.2 s for the writer thread to drain: the code's own warm-cache cost.
void run_case(const char* name, bool dds, bool ros2, int ticks, int domain, bool hot = false) {
  const std::string all =
      "dds.topics={state: {rate: 1000}, reference: {rate: 1000}, wrench_est: {rate: 1000}, "
      "actuator_command: {signal: actuator_cmd, rate: 1000}, actuator_state: {rate: 1000}, timing: {rate: 1000}}";
  // clock: realtime, as a real paced run (the bridge's writer thread plans
  // its wake-ups from the wall period); the bench paces the ticks itself.
  std::vector<std::string> sets = {"duration=" + std::to_string(ticks / 1000.0 + 1), "expect=[]", "record.enabled=false",
                                   "clock=realtime", "realtime.lock_memory=false",
                                   "dds.domain=" + std::to_string(domain), all,
                                   std::string("dds.ros2=") + (ros2 ? "true" : "false")};
  PluginLoader loader;
  Scenario sc = load_scenario(std::string(OMNIEXEC_SOURCE_DIR) + "/scenarios/hover_step.yaml", sets);
  Executive exec(sc, loader);
  exec.start("");
  std::unique_ptr<DdsBridge> bridge;
  if (dds) bridge = std::make_unique<DdsBridge>(exec, sc.dds, sc.file);
  Timed timed;
  timed.inner = bridge.get();
  timed.ns.resize(static_cast<std::size_t>(ticks));
  exec.set_tick_observer(&timed);
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  if (hot) {
    exec.set_tick_observer(nullptr);
    exec.tick();
    TickInfo info;
    for (int i = 0; i < ticks; ++i) {
      info.tick = i;
      info.t = i / 1000.0;
      timed.on_tick(info);
      if (i % 500 == 499) {
        timespec pause{0, 200000000};
        nanosleep(&pause, nullptr);
      }
    }
  }
  for (int i = 0; i < (hot ? 0 : ticks); ++i) {
    if (!exec.tick()) break;
    next.tv_nsec += 1000000;
    if (next.tv_nsec >= 1000000000) {
      next.tv_nsec -= 1000000000;
      ++next.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
  }
  exec.set_tick_observer(nullptr);
  exec.finish();
  timed.ns.resize(timed.n);
  report(name, timed.ns);
  if (bridge) {
    bridge->close();
    std::uint64_t pushed = 0, dropped = 0, written = 0, errors = 0, mirrors = 0, topics = 0;
    for (const auto& st : bridge->stats()) {
      if (st.topic == "omniexec/events") continue;
      const bool mirror = st.topic.rfind("rt/", 0) == 0;
      (mirror ? mirrors : topics) += 1;
      if (!mirror) pushed += st.pushed, dropped += st.dropped;
      written += st.written;
      errors += st.write_errors;
    }
    std::printf("    %llu native topics + %llu ROS 2 writers: %llu rows queued, %llu dropped, %llu samples written, "
                "%llu write errors\n",
                static_cast<unsigned long long>(topics), static_cast<unsigned long long>(mirrors),
                static_cast<unsigned long long>(pushed), static_cast<unsigned long long>(dropped),
                static_cast<unsigned long long>(written), static_cast<unsigned long long>(errors));
  }
}

}  // namespace
}  // namespace omniexec

int main(int argc, char** argv) {
  int ticks = 20000;
  int cpu = -1;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--ticks") == 0 && i + 1 < argc) {
      ticks = std::atoi(argv[++i]);
    } else if (std::strcmp(argv[i], "--cpu") == 0 && i + 1 < argc) {
      cpu = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: dds_tick_bench [--ticks N] [--cpu C]\n");
      return 2;
    }
  }
  if (cpu >= 0) {
    // The tick thread on CPU C, as realtime.cpu does; the bridge's threads
    // then run on the other CPUs (DdsBridge moves them off a pinned core).
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    if (pthread_setaffinity_np(pthread_self(), sizeof set, &set) != 0) {
      std::fprintf(stderr, "dds_tick_bench: cannot pin to CPU %d\n", cpu);
      return 2;
    }
    std::printf("dds_tick_bench: tick thread pinned to CPU %d\n", cpu);
  }
  if (ticks < 100) {
    std::fprintf(stderr, "dds_tick_bench: --ticks must be >= 100\n");
    return 2;
  }
  if (std::getenv("CYCLONEDDS_URI") == nullptr) {
    setenv("CYCLONEDDS_URI", ("file://" + omniexec::default_dds_config()).c_str(), 1);
  }
  std::printf("dds_tick_bench: DdsBridge::on_tick per tick, hover_step paced at 1 kHz, %d ticks per case, ns\n", ticks);
  std::printf("%-44s %7s %8s %8s %9s %8s\n", "case", "ticks", "p50", "p99", "max", "mean");
  omniexec::run_case("empty observer (clock reads only)", false, false, ticks, 95);
  omniexec::run_case("6 native topics at 1 kHz", true, false, ticks, 95);
  omniexec::run_case("6 native topics at 1 kHz + ROS 2 mirrors", true, true, ticks, 96);
  omniexec::run_case("hot: empty observer", false, false, ticks, 95, true);
  omniexec::run_case("hot: 6 native topics", true, false, ticks, 95, true);
  omniexec::run_case("hot: 6 native topics + ROS 2 mirrors", true, true, ticks, 96, true);
  return 0;
}
