// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The cost of one allocation step (Google Benchmark, numbers only): the
// static allocation (split + to_actuators) and the prioritised one
// (PrioritizedAllocation::solve) inside the envelope and far beyond it.
// Run: $B/bin/allocation_bench   (goal of the prioritised step: under 2 us)
#include <benchmark/benchmark.h>

#include <cmath>

#include "omniquad/prioritized_allocation.hpp"

namespace {

using omniquad::kRotors;
using omniquad::Vec4;
using omniquad::Vec6;

const Eigen::Vector3d kShares(0.0, 0.0, 1.0);

Vec6 request(double fx) {
  Vec6 w;
  w << fx, 1.0, omniquad::VehicleParams{}.total_mass() * 9.81, 0.1, -0.1, 0.2;
  return w;
}

void BM_StaticAllocation(benchmark::State& state) {
  omniquad::StaticAllocation a;
  a.configure(omniquad::VehicleParams{}, omniquad::StaticAllocation::Mode::kDamped);
  const Vec6 w = request(2.0);
  double prev[kRotors] = {};
  double omega[kRotors];
  double alpha[kRotors];
  for (auto _ : state) {
    Vec4 fv;
    Vec4 fl;
    a.split(w, kShares, fv, fl);
    benchmark::DoNotOptimize(a.to_actuators(fv, fl, prev, omega, alpha));
    benchmark::DoNotOptimize(omega);
  }
}
BENCHMARK(BM_StaticAllocation);

// arg 0: a request inside the envelope, from its own actuators (nothing
// limits: one active-set iteration); arg 1: 60 N lateral (far beyond it,
// rotors and tilts at their limits).
void BM_PrioritizedAllocation(benchmark::State& state) {
  omniquad::PrioritizedAllocation a;
  a.configure(omniquad::VehicleParams{}, {});
  const Vec6 w = request(state.range(0) == 0 ? 2.0 : 60.0);
  Vec4 fv;
  Vec4 fl;
  a.preferred().split(request(2.0), kShares, fv, fl);
  double f[kRotors];
  double alpha[kRotors];
  for (int i = 0; i < kRotors; ++i) {
    f[i] = std::hypot(fv[i], fl[i]);
    alpha[i] = std::atan2(fl[i], fv[i]);
  }
  omniquad::PrioritizedAllocation::Result r;
  long iterations = 0;
  for (auto _ : state) {
    a.solve(w, kShares, alpha, f, 0.036, r);
    iterations += r.iterations;
    benchmark::DoNotOptimize(r);
  }
  state.counters["iterations"] = benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_PrioritizedAllocation)->ArgName("beyond")->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
