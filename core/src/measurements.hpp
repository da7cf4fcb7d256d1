// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// What a run measures about itself: the scenario's derived values (logged
// as columns), expectations and metrics, compiled against the signal graph
// (expressions resolved to pointers into the bus), sampled on the tick, and
// evaluated at the end, timing expectations from the run's timing accounts.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "expr.hpp"
#include "signal_graph.hpp"
#include "summary.hpp"

namespace omniexec {

/// The run's own timing accounts, kept by the executive.
struct TimingAccounts {
  Histogram tick;    ///< compute time of each tick
  Histogram wakeup;  ///< paced clocks: wake-up latency of each tick
  std::int64_t deadline_misses = 0;
  std::int64_t skipped_releases = 0;
};

class Measurements {
 public:
  /// Compile derived values, expectations and metrics; `t` is where the
  /// executive keeps the current time (the name `t` in expressions).
  /// Throws ScenarioError (an expression that does not compile, an unknown
  /// timing source).
  Measurements(const Scenario& scenario, const SignalGraph& graph, const double* t);

  /// Real-time: evaluate the derived values, then sample every expectation
  /// and metric whose window holds tick k.
  void sample(std::int64_t k) noexcept;
  /// Real-time, after sample(k): the index of the first stop condition
  /// (scenario.stop_if) that holds at tick k, or -1.
  int stop_condition(std::int64_t k) noexcept;
  /// Real-time, at the tick stop condition i held: keep which of its
  /// comparisons (Expression::comparisons()) hold and their subjects' values.
  void capture_stop(int i) noexcept;
  /// Non-real-time, after capture_stop(i): "subject = value" of each
  /// comparison of condition i that held, joined by ", " ("" without any).
  std::string stop_values(int i) const;
  /// The first of them (subject, value); {"", NaN} without one.
  std::pair<std::string, double> stop_subject(int i) const;
  /// The derived values as sampled last (log columns "derived.<name>").
  const std::vector<double>& derived_values() const noexcept { return derived_values_; }
  std::size_t derived_count() const noexcept { return derived_.size(); }

  /// The results at the end of a run that ran `ticks_run` ticks; when it did
  /// not complete, an expectation whose window it did not reach fails.
  std::vector<ExpectationResult> expectations(bool complete, std::int64_t ticks_run, const SignalGraph& graph,
                                              const TimingAccounts& timing) const;
  std::vector<ExpectationResult> metrics(bool complete, std::int64_t ticks_run, const SignalGraph& graph,
                                         const TimingAccounts& timing) const;

 private:
  struct Accumulator {
    Expression expr;
    const ExpectationConfig* config = nullptr;
    const Instance* task = nullptr;  // a task's timing expectation
    std::int64_t first_tick = 0, last_tick = 0;  // inclusive window in ticks
    std::int64_t n = 0;
    double sum = 0, sumsq = 0, max = 0, min = 0, max_abs = 0, last = 0;
    bool nonfinite = false;
    double rate = 1;  // base rate, Hz: tick k is at t = k / rate
    SettlingTime settle;

    void sample(std::int64_t k) noexcept;
    double result() const noexcept;
  };
  struct Stop {
    Expression when;
    std::vector<Expression> tests;     // each comparison of `when`
    std::vector<Expression> subjects;  // and its left side
    std::vector<double> held;          // captured: 1 when the comparison held
    std::vector<double> values;        // captured: its subject's value
    std::int64_t first_tick = 0;
  };
  Accumulator compile(const ExpectationConfig& e, const SignalGraph& graph);
  /// `text` compiled against the signals, t and (with `derived`) the derived
  /// values; a compile error fails at `where`.
  Expression compile_expression(const std::string& text, const Source& where, const SignalGraph& graph,
                                bool derived) const;
  std::vector<ExpectationResult> results(const std::vector<Accumulator>& accs, bool complete, std::int64_t ticks_run,
                                         const SignalGraph& graph, const TimingAccounts& timing) const;

  const Scenario& scenario_;
  const double* t_;
  std::vector<Expression> derived_;
  std::vector<double> derived_values_;  // sized once: expressions bind to it
  std::vector<Accumulator> expectations_;
  std::vector<Accumulator> metrics_;
  std::vector<Stop> stops_;
};

}  // namespace omniexec
