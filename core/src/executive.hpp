// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// The executive: builds a run from a scenario (the layers below: the signal
// graph, the timeline, the measurements, the log layout; docs/architecture.md),
// then starts, ticks, runs and finishes it.
//
// One base tick k at t_k = k / rate (see docs/timing.md):
//   1. timeline events due at t_k are applied (scenario signals, parameters);
//   2. the tasks due at k (k % divisor == 0) step, in dataflow order; then
//      delayed inputs copy their signals (read at k+1: a unit delay);
//   3. derived values, expectations and metrics sample at t_k; a log row is recorded when
//      k % record_divisor == 0; then the TickObserver, if one is installed,
//      sees the bus (read-only; e.g. the DDS bridge, core/dds);
//   4. the plant advances from t_k to t_{k+1} with the actuator command of
//      step 2 held constant (zero-order hold): a command computed from the
//      state at t_k shows its first effect in the state at t_{k+1}.
// The run has N = duration * rate advancing ticks plus a final tick at
// t_N = duration that does steps 1-3 only, so the log covers [0, duration].
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "clock.hpp"
#include "event_log.hpp"
#include "loader.hpp"
#include "scenario.hpp"
#include "summary.hpp"
#include "timing.hpp"

namespace omniexec {

/// What a TickObserver sees at the end of each tick (after the log row, before
/// the plant advances). Wall-clock values never feed back into the run.
struct TickInfo {
  std::int64_t tick = 0;             ///< base tick k
  double t = 0;                      ///< simulated time t_k, s
  std::int64_t prev_tick_ns = 0;     ///< compute time of tick k - 1, ns (0 at k = 0)
  std::int64_t wakeup_ns = 0;        ///< paced clocks: wake-up latency of tick k, ns; else 0
  std::int64_t deadline_misses = 0;  ///< paced clocks: misses since start
  std::int64_t sampled_ns = 0;       ///< CLOCK_MONOTONIC ns when tick k's last task had stepped:
                                     ///< the bus as on_tick() sees it (every clock)
};

/// A read-only hook called at the end of every tick on the tick thread
/// (e.g. the DDS bridge in core/dds). Real-time side: on_tick() must not
/// allocate, lock, do I/O or throw; it reads signals through pointers it
/// took from Executive::signal_data() before the run.
class TickObserver {
 public:
  virtual ~TickObserver() = default;
  virtual void on_tick(const TickInfo& info) noexcept = 0;
  /// Simulated time only: while true, Executive::run() waits between ticks
  /// (off the tick, as it does for a full recorder), so an observer that
  /// queues what the tick hands it loses nothing. Paced clocks never wait.
  virtual bool backlogged() const noexcept { return false; }
};

/// What the scenario's `realtime:` section asks of the operating system
/// (apply_realtime(), clock.hpp).
RealtimeOptions realtime_options(const RealtimeConfig& config);

/// Choices of the program that builds the executive, not of the scenario.
struct ExecutiveOptions {
  /// Stop the run at the first non-finite task output, plant input or plant
  /// output (docs/timing.md, "Non-finite values"). Off only to measure what
  /// the check costs (tests/bench/scheduler_bench.cpp).
  bool check_finite = true;
};

/// Events kept per run (EventLog); further ones are counted as dropped.
inline constexpr std::size_t kEventCapacity = 4096;

class Executive {
 public:
  /// Build and configure everything; throws ScenarioError (bad scenario,
  /// plugin, parameter or wiring: the message names file:line and key).
  Executive(Scenario scenario, PluginLoader& loader, ExecutiveOptions options = {});
  ~Executive();
  Executive(const Executive&) = delete;
  Executive& operator=(const Executive&) = delete;

  /// Activate at t = 0 and open the log (`log_path` empty: no log). For a
  /// paced clock, the calling thread becomes the tick thread: memory locking,
  /// prefaulting, SCHED_FIFO and pinning are applied to it (what the system
  /// refuses is in realtime_report()). Throws std::runtime_error when the log
  /// cannot be opened, ScenarioError when require_realtime is set and
  /// something was refused (before the first tick).
  void start(const std::string& log_path);
  const RealtimeReport& realtime_report() const;
  /// One line per timeline swap whose plugin refused its configuration (the
  /// swap will not happen; the old plugin keeps running).
  std::vector<std::string> swap_refusals() const;
  /// Real-time: one base tick. False once the run is over (finished or
  /// failed). No allocation, lock, I/O or exception.
  bool tick() noexcept;
  /// Run ticks until the end, or until *stop becomes non-zero (a signal
  /// number), each at its clock's release. In simulated time it waits for the
  /// recorder between ticks rather than dropping rows. With a paced clock it
  /// accounts wake-up latency and deadline misses and applies the overrun
  /// policy (skip, or abort after N consecutive misses).
  void run(const std::atomic<int>* stop = nullptr);
  /// Deactivate, close the log, evaluate expectations.
  RunSummary finish();
  /// Install (or with nullptr remove) the tick observer; not while ticking.
  /// The observer is not owned and must outlive the ticks it observes.
  void set_tick_observer(TickObserver* observer) noexcept;
  /// Install the handler of events (plugin.hpp, Event: tasks' and the
  /// executive's own, a contained fault); before start(). It is called in
  /// order, off the tick: between ticks in simulated time, from an event
  /// thread with a paced clock (at most ~20 ms late), at finish() for the
  /// rest. E.g. the CLI prints them on stderr in real-time runs and
  /// publishes them on DDS. Every event is also in events.csv beside the log
  /// and in RunSummary::events.
  void set_event_handler(std::function<void(const EventText&)> handler);
  /// Type of a (non-internal) signal; false when unknown.
  bool signal_type(const std::string& name, SignalType& type) const;
  /// Base rate, Hz.
  double rate_hz() const;

  const Scenario& scenario() const;
  /// Task names in execution order.
  std::vector<std::string> task_order() const;
  /// Human-readable wiring: signals, producers, consumers, rates.
  std::string describe_wiring() const;
  /// Log column names (with units).
  std::vector<std::string> log_columns() const;
  /// Read access to a signal's storage (nullptr when unknown).
  const double* signal_data(const std::string& name) const;
  std::int64_t current_tick() const;
  std::int64_t total_ticks() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace omniexec
