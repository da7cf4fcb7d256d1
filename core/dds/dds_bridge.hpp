// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// The Cyclone DDS bridge: publishes the executive's signals (README.md in this
// folder lists topics, types and QoS). It is a TickObserver: on the tick it
// copies each due topic's signal into that topic's preallocated SPSC ring
// (RowRing, as the recorder does): no allocation, lock, I/O or system call.
// A writer thread pops the rows and calls dds_write. Decimation per topic:
// a topic at rate r publishes on ticks k with k % (base / r) == 0.
//
// Lifecycle: construct after Executive::start() (configure side: checks the
// dds: section as dds_check() does, allocates, creates the DDS entities,
// throws ScenarioError), install with
// Executive::set_tick_observer(), publish_start(), run, publish_stop(),
// close() (drains the rings, stops the thread), then uninstall.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "executive.hpp"
#include "scenario.hpp"

namespace omniexec {

/// Per-topic counters (read after close(), or any time as a snapshot).
struct DdsTopicStats {
  std::string topic;       ///< DDS topic name, e.g. "omniexec/state"
  std::string signal;      ///< bus signal or "timing"
  std::int64_t divisor = 1;
  std::uint64_t pushed = 0;   ///< rows queued by the tick
  std::uint64_t dropped = 0;  ///< rows the tick could not queue (ring full)
  std::uint64_t written = 0;  ///< samples handed to dds_write
  std::uint64_t write_errors = 0;
};

/// Tick -> dds_write delay over the run: from the tick's sampled_ns to the
/// writer thread taking the row (the ring and the writer thread's wake-up).
struct DdsQueueDelay {
  std::int64_t rows = 0;
  std::int64_t p50_ns = 0, p99_ns = 0, max_ns = 0;
  std::int64_t spin_ns = 0;  ///< total time the writer thread spun waiting for a due row
};

class DdsBridge final : public TickObserver {
 public:
  /// Run events (topic omniexec/events).
  enum class EventKind : std::int32_t { kStart = 0, kStop = 1 };

  /// Resolve the topics of `config` against `exec`'s bus, select the Cyclone
  /// configuration (dds.config, else the user's CYCLONEDDS_URI, else the
  /// shipped loopback.xml), create participant, topics and writers, start the
  /// writer thread. Throws ScenarioError naming the scenario key.
  DdsBridge(const Executive& exec, const DdsConfig& config, const std::string& scenario_file);
  ~DdsBridge() override;
  DdsBridge(const DdsBridge&) = delete;
  DdsBridge& operator=(const DdsBridge&) = delete;

  /// Real-time side: queue the due topics' rows. noexcept, allocation-free.
  void on_tick(const TickInfo& info) noexcept override;
  /// The ring is three quarters full: in simulated time the executive waits
  /// for the writer thread rather than let the tick drop rows.
  bool backlogged() const noexcept override;

  /// Queue a run event (reliable, transient-local). Not on the tick.
  void publish_event(EventKind kind, std::int64_t tick, double t, std::int32_t status) noexcept;
  /// Write a task's event (kind kEventTask; strings cut to the IDL bounds).
  /// Not on the tick: e.g. from ExecutiveOptions::on_event.
  void publish_task_event(const EventText& event) noexcept;

  /// Wait until every topic's writer has at least `readers` matched readers,
  /// or `timeout_s` passes; true when matched. For tests and tools.
  bool wait_for_readers(int readers, double timeout_s) const;

  /// Drain the rings, write everything, stop the thread. Idempotent.
  void close();

  std::vector<DdsTopicStats> stats() const;
  /// After close() (before: all zero).
  DdsQueueDelay queue_delay() const;
  /// The CYCLONEDDS_URI the participant was created with ("" = Cyclone's own default).
  const std::string& cyclone_uri() const { return uri_; }
  /// The vehicle id its topics live under (dds.vehicle_id, or the run's
  /// dds_joystick task's; "" = the default names omniexec/<key>).
  const std::string& vehicle_id() const { return vehicle_id_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string uri_;
  std::string vehicle_id_;
};

/// Every load-time check the bridge's constructor makes of `config` against
/// `exec` (topics, signals, rates, types, their number, the ROS 2 mirrors'
/// names, the vehicle id against the run's dds_joystick task, the Cyclone
/// configuration the domain can take), without the bridge: for `omniexec
/// check`. It throws the same ScenarioError as the constructor would. To
/// check the Cyclone configuration file itself it creates a participant and
/// deletes it again (unless the domain already runs in this process). Returns
/// what would be published, one topic a line. Configure side only; `exec`
/// need not be started.
std::string dds_check(const Executive& exec, const DdsConfig& config, const std::string& scenario_file);

}  // namespace omniexec
