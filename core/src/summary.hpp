// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// What a finished run reports (RunSummary, filled by Executive::finish()
// and the program that writes the outputs) and its summary.json text
// (docs/architecture.md, "summary.json"). Non-real-time.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "clock.hpp"
#include "event_log.hpp"
#include "scenario.hpp"
#include "timing.hpp"

namespace omniexec {

struct TimingReport {
  std::string name;
  std::string plugin;
  double rate_hz = 0;
  Histogram histogram;
};

struct ExpectationResult {
  ExpectationConfig config;
  double measured = 0;
  std::int64_t samples = 0;
  bool pass = false;
};

struct SwapReport {
  std::string task;
  std::string plugin;
  double at = 0;          ///< s
  bool done = false;      ///< the plugin took over
  std::string refused;    ///< why not ("" when done or the run ended first)
};

/// The stop condition that ended a run (scenario stop_if).
struct StopReport {
  std::string name;
  std::string condition;  ///< its expression
  std::string subject;    ///< the left side of the first of its comparisons that held ("" without one)
  double value = 0;       ///< the subject's value at the tick it held (NaN without one)
  double t = 0;           ///< s
  std::int64_t tick = 0;
  std::string where;      ///< its place in the scenario, "file:line:col"
};

struct RunSummary {
  bool ok = false;
  bool interrupted = false;
  int signal = 0;
  std::string error;  ///< why the run failed ("" when it did not)
  /// Outputs that could not be written after the run (tables, plots, the
  /// summary, the report): one line each, "<path>: <reason>". Any makes ok
  /// false. Filled by the program that writes them (the CLI).
  std::vector<std::string> output_errors;
  std::int64_t ticks = 0;
  double sim_time_s = 0;
  double wall_time_s = 0;
  std::int64_t deadline_misses = 0;   ///< paced clocks: ticks that ended after the next release
  std::int64_t skipped_releases = 0;  ///< releases skipped after misses (the phase is kept)
  std::string clock;                  ///< the clock that ran
  bool paced = false;
  RealtimeReport realtime;            ///< paced clocks: what the system granted
  std::uint64_t log_rows = 0;
  std::uint64_t log_rows_dropped = 0;
  /// operator new calls inside tick() on the tick thread: from the heap (a
  /// real-time path should show 0), and served by scratch arenas
  /// (omniexec/scratch.hpp). Counted by libomniexec's operator new; zero in
  /// a program that replaces operator new itself. malloc() is not seen.
  std::uint64_t tick_heap_allocations = 0;
  std::uint64_t tick_scratch_allocations = 0;
  std::int64_t param_events_refused = 0;
  std::optional<StopReport> stopped_by;  ///< set when a stop condition ended the run
  /// The run's events (tasks' and the executive's), in order, and those the
  /// event store had no room for; events.csv beside the log ("" without one).
  std::vector<EventText> events;
  std::uint64_t events_dropped = 0;
  std::string events_path;
  /// A supervisor task ran: task steps whose non-finite outputs it was
  /// handed (set back to the last good values), and the first of them.
  bool supervised = false;
  std::int64_t contained_faults = 0;
  std::string first_contained_fault;
  std::vector<SwapReport> swaps;  ///< timeline swap events, in scenario order  ///< timeline param events whose set_param() said no
  std::string log_path;
  std::vector<ExpectationResult> expectations;
  std::vector<ExpectationResult> metrics;
  /// Tasks in execution order, then "plant", "tick" and, for paced
  /// clocks, "wakeup" (wake-up latency).
  std::vector<TimingReport> timing;
};

/// The outcome in one word, as the console and the report show it: OK,
/// INTERRUPTED, STOPPED (a stop condition held), FAILED (expectations), or
/// ERROR (the run or an output failed).
const char* outcome_word(const RunSummary& summary) noexcept;

/// summary.json text for a finished run (one key per line). In simulated
/// time every wall-clock dependent value has a key ending in "_ns", or is
/// "wall_time_s" or "realtime_factor", so runs can be compared with those
/// lines removed; with a paced clock the deadline and real-time fields and
/// timing expectations' measured values depend on the machine too.
std::string summary_json(const Scenario& scenario, const RunSummary& summary);

}  // namespace omniexec
