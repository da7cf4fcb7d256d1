// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The scenario's timeline compiled against the signal graph: signal sets
// and pulses (values preallocated, with the save buffers of pulses), tunable
// parameter changes (checked at load), plugin swaps; applied on the tick in
// time order (docs/timing.md, "Timeline event times").
#pragma once

#include <cstdint>
#include <vector>

#include "signal_graph.hpp"

namespace omniexec {

/// The base tick of time `t` (the first tick at or after it): ceil(t * rate),
/// within 1e-6 of a period; a time past any run maps to INT64_MAX.
std::int64_t tick_at(double t, double rate);

class Timeline {
 public:
  /// Compile `scenario`'s timeline against `graph`. Throws ScenarioError
  /// (a parameter that is not tunable, or out of its range).
  Timeline(const Scenario& scenario, SignalGraph& graph);

  /// Real-time: apply every event due at or before tick k (pulse restores
  /// before new sets of the same tick, else in scenario order).
  void apply(std::int64_t k, double t) noexcept;
  /// Timeline `param` events whose set_param() returned false.
  std::int64_t param_refused() const noexcept { return param_refused_; }
  std::size_t size() const noexcept { return events_.size(); }

 private:
  struct SetOp {
    double* dest;
    std::vector<double> values;  // preallocated
    std::vector<double> saved;   // pulses: values before the event
  };
  struct Event {
    std::int64_t tick = 0;
    int phase = 1;  // 0 = pulse restore (before new sets at the same tick), 1 = set/param
    std::size_t order = 0;
    enum class Kind { kSet, kRestore, kParam, kSwap } kind = Kind::kSet;
    SwapSlot* swap = nullptr;   // kSwap
    std::size_t set_index = 0;  // into set_groups_ (kSet, kRestore)
    Instance* target = nullptr;
    std::string param;
    double value = 0;
  };
  std::vector<std::vector<SetOp>> set_groups_;
  std::vector<Event> events_;
  std::size_t next_ = 0;
  std::int64_t param_refused_ = 0;
};

}  // namespace omniexec
