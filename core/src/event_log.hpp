// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The run's event store: the discrete events tasks report from step()
// (omniexec::Event, plugin.hpp) and the executive's own (a contained
// non-finite output). Append-only and preallocated: the tick thread records
// (real-time: one copy and a release store), one consumer off the tick
// reads what was published so far (events.csv, stderr, DDS, summary.json).
// When full, further events are counted as dropped.
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "omniexec/plugin.hpp"

namespace omniexec {

struct EventRecord {
  std::int64_t tick = 0;
  double t = 0;
  std::uint32_t source = 0;  ///< EventLog::source_name()
  Event event;
};

/// An event with its strings copied (safe after the plugins are unloaded).
struct EventText {
  std::int64_t tick = 0;
  double t = 0;
  std::string source, kind, from, to, reason;
  double value = 0;
  std::int32_t code = 0;
  /// "controller: fault task -> wrench_cmd (non_finite_output, nan)" style:
  /// "<source> <kind> <from> -> <to> (<reason>[, value])".
  std::string describe() const;
};

class EventLog {
 public:
  /// `tick` and `t`: the executive's current tick and time (read when an
  /// event is recorded).
  EventLog(std::size_t capacity, const std::int64_t* tick, const double* t);
  ~EventLog();
  EventLog(const EventLog&) = delete;
  EventLog& operator=(const EventLog&) = delete;

  /// Non-real-time: the sink of one source (a task's name, or "executive");
  /// the same pointer for the same name, valid as long as the log.
  EventSink* sink_for(const std::string& source);
  /// Real-time (the tick thread only).
  bool record(std::uint32_t source, const Event& event) noexcept;
  /// Any thread: the number of events recorded so far (acquire).
  std::size_t published() const noexcept { return count_.load(std::memory_order_acquire); }
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }
  /// i < published().
  const EventRecord& at(std::size_t i) const { return records_[i]; }
  EventText text(std::size_t i) const;
  const std::string& source_name(std::uint32_t source) const { return names_[source]; }
  /// events.csv: the header line and one line per event (each with '\n').
  static const char* csv_header();
  static std::string csv_line(const EventText& e);

 private:
  class Sink;
  std::vector<EventRecord> records_;
  std::atomic<std::size_t> count_{0};
  std::atomic<std::uint64_t> dropped_{0};
  const std::int64_t* tick_;
  const double* t_;
  std::vector<std::string> names_;
  std::deque<std::unique_ptr<Sink>> sinks_;
};

}  // namespace omniexec
