// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// What a log row holds: t, then every recorded signal's doubles in column
// order, then the derived values; the column names with their units; the
// record rate. Built from the scenario's `record:` section against the
// signal graph, and checked against its plots. Non-real-time, except
// write_row().
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "signal_graph.hpp"

namespace omniexec {

class LogLayout {
 public:
  /// Throws ScenarioError (a record rate that does not divide the base rate,
  /// an unknown signal, a plot column that is not logged).
  LogLayout(const Scenario& scenario, const SignalGraph& graph);

  /// Column names with units: "t [s]", "state.p_WB.x [m]", "derived.e [m]".
  const std::vector<std::string>& columns() const noexcept { return columns_; }
  /// A row every `divisor` base ticks.
  std::int64_t divisor() const noexcept { return divisor_; }
  /// Real-time: fill `row` (columns().size() doubles).
  void write_row(double* row, double t, const double* bus, const std::vector<double>& derived) const noexcept;

 private:
  struct Span {
    std::size_t offset, n;  // in doubles, into the bus
  };
  std::vector<std::string> columns_;
  std::vector<Span> spans_;
  std::int64_t divisor_ = 1;
};

}  // namespace omniexec
