// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The scheduler's own cost per tick with N near-empty tasks (the "source"
// test plugin writes one double), the trivial "integrator" plant and no log:
// what the executive adds around the plugins' work. Goal: below 50 ns per
// task per tick. Run: build/bin/scheduler_bench (the per_task counter is
// ns per task per tick, from the N-task tick minus the 0-task tick).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>

#include "executive.hpp"

namespace omniexec {
namespace {

std::string scenario_with(int n) {
  const auto dir = std::filesystem::temp_directory_path() / "omniexec_bench";
  std::filesystem::create_directories(dir);
  const auto path = dir / ("tasks_" + std::to_string(n) + ".yaml");
  std::ofstream out(path);
  out << "name: bench\nduration: 100000\nrate: 1000\nplant: {plugin: integrator}\n";
  out << "record: {enabled: false}\n";
  if (n > 0) out << "tasks:\n";
  for (int i = 0; i < n; ++i) {
    out << "  t" << (i < 10 ? "0" : "") << i << ": {plugin: source, remap: {out: s" << i << "}}\n";
  }
  return path.string();
}

void BM_SchedulerTick(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  PluginLoader loader;
  Executive exec(load_scenario(scenario_with(n)), loader);
  exec.start("");
  for (auto _ : state) {
    if (!exec.tick()) state.SkipWithError("run ended");
  }
  state.counters["tasks"] = n;
  state.counters["ns_per_tick"] =
      benchmark::Counter(static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  exec.finish();
}
BENCHMARK(BM_SchedulerTick)->Arg(0)->Arg(1)->Arg(4)->Arg(16)->Arg(64);

// The whole hover_step stack (CVODE plant, observer, impedance controller,
// allocator, servo-lag monitor, 14 expressions), no log, with and without
// the non-finite check of every output (docs/timing.md, "Non-finite
// values"): the difference of the two is what the check costs per tick.
void BM_HoverStepTick(benchmark::State& state) {
  PluginLoader loader;
  ExecutiveOptions options;
  options.check_finite = state.range(0) != 0;
  Executive exec(load_scenario(OMNIEXEC_SOURCE_DIR "/scenarios/hover_step.yaml",
                               {"duration=100000", "record.enabled=false"}),
                 loader, options);
  exec.start("");
  for (auto _ : state) {
    if (!exec.tick()) state.SkipWithError("run ended");
  }
  state.counters["ns_per_tick"] =
      benchmark::Counter(static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  exec.finish();
}
BENCHMARK(BM_HoverStepTick)->ArgName("check")->Arg(0)->Arg(1)->Arg(0)->Arg(1)->Iterations(200000);

}  // namespace
}  // namespace omniexec

int main(int argc, char** argv) {
  if (std::getenv("OMNIEXEC_PLUGIN_PATH") == nullptr) {
    ::setenv("OMNIEXEC_PLUGIN_PATH", OMNIEXEC_TEST_PLUGIN_DIR, 1);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
