// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "dds_bridge.hpp"

#include <dds/dds.h>
#include <time.h>
#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <thread>

#include "omniexec_signals.h"
#include "recorder.hpp"
#include "ros2_topics.hpp"
#include "timing.hpp"

namespace omniexec {
namespace {

// A sample is {int64 tick; double t; <the signal's doubles>}: the bus slot
// copied verbatim after the two header words.
template <class Sample, class Signal>
constexpr bool kLayoutMatches = sizeof(Sample) == 2 * sizeof(double) + sizeof(Signal) &&
                                offsetof(Sample, t) == sizeof(double);
static_assert(kLayoutMatches<omniexec_dds_State, State>);
static_assert(kLayoutMatches<omniexec_dds_Reference, Reference>);
static_assert(kLayoutMatches<omniexec_dds_Wrench, Wrench>);
static_assert(kLayoutMatches<omniexec_dds_ActuatorCommand, ActuatorCommand>);
static_assert(kLayoutMatches<omniexec_dds_ActuatorState, ActuatorState>);
static_assert(sizeof(omniexec_dds_Timing) == 5 * sizeof(double));
static_assert(kLayoutMatches<omniexec_dds_ServoLag, ServoLag>);
// Sticks and HapticFeedback: header, the signal verbatim, then seq and
// stamp_ns (filled by the writer thread).
template <class Sample, class Signal>
constexpr bool kStampedLayoutMatches = sizeof(Sample) == 4 * sizeof(double) + sizeof(Signal) &&
                                       offsetof(Sample, t) == sizeof(double) &&
                                       offsetof(Sample, seq) == 2 * sizeof(double) + sizeof(Signal) &&
                                       offsetof(Sample, stamp_ns) == 3 * sizeof(double) + sizeof(Signal);
static_assert(kStampedLayoutMatches<omniexec_dds_Sticks, Sticks>);
static_assert(kStampedLayoutMatches<omniexec_dds_HapticFeedback, HapticFeedback>);
static_assert(omniexec_dds_kMaxActuators == kMaxActuators);

constexpr std::size_t kRingRows = 4096;  // per topic: 4 s at 1 kHz

const dds_topic_descriptor_t* descriptor_for(SignalType type) {
  switch (type) {
    case SignalType::State: return &omniexec_dds_State_desc;
    case SignalType::Reference: return &omniexec_dds_Reference_desc;
    case SignalType::Wrench: return &omniexec_dds_Wrench_desc;
    case SignalType::ActuatorCommand: return &omniexec_dds_ActuatorCommand_desc;
    case SignalType::ActuatorState: return &omniexec_dds_ActuatorState_desc;
    case SignalType::Sticks: return &omniexec_dds_Sticks_desc;
    case SignalType::HapticFeedback: return &omniexec_dds_HapticFeedback_desc;
    case SignalType::ServoLag: return &omniexec_dds_ServoLag_desc;
    default: return nullptr;
  }
}

// Types whose samples end in seq and stamp_ns (see kStampedLayoutMatches).
bool stamped(SignalType type) { return type == SignalType::Sticks || type == SignalType::HapticFeedback; }

std::int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}
// While alive, the calling thread runs SCHED_OTHER and, when it is pinned
// to one CPU (realtime.cpu), on every other online CPU (both restored
// after), so the threads created meanwhile (the writer thread, Cyclone's
// recv/tev/gc/dq threads, which inherit the creator's policy and affinity)
// are neither real-time nor on the tick's core: under a SCHED_FIFO tick
// thread they would otherwise run at its priority and could hold it off its
// CPU, and pinned to its core they would run in its sleeps and leave it cold
// caches (or, on an isolated core, have no other CPU at all).
class ScopedTimeshare {
 public:
  ScopedTimeshare() {
    if (pthread_getschedparam(pthread_self(), &policy_, &param_) == 0 && policy_ != SCHED_OTHER) {
      const sched_param other{};
      changed_ = pthread_setschedparam(pthread_self(), SCHED_OTHER, &other) == 0;
    }
    if (pthread_getaffinity_np(pthread_self(), sizeof affinity_, &affinity_) == 0 &&
        CPU_COUNT(&affinity_) == 1) {
      const long online = sysconf(_SC_NPROCESSORS_ONLN);
      cpu_set_t others;
      CPU_ZERO(&others);
      for (long c = 0; c < online && c < CPU_SETSIZE; ++c) {
        if (!CPU_ISSET(static_cast<int>(c), &affinity_)) CPU_SET(static_cast<int>(c), &others);
      }
      pinned_ = CPU_COUNT(&others) > 0 &&
                pthread_setaffinity_np(pthread_self(), sizeof others, &others) == 0;
    }
  }
  ~ScopedTimeshare() {
    if (pinned_) pthread_setaffinity_np(pthread_self(), sizeof affinity_, &affinity_);
    if (changed_) pthread_setschedparam(pthread_self(), policy_, &param_);
  }
  ScopedTimeshare(const ScopedTimeshare&) = delete;
  ScopedTimeshare& operator=(const ScopedTimeshare&) = delete;

 private:
  int policy_ = SCHED_OTHER;
  sched_param param_{};
  bool changed_ = false;
  cpu_set_t affinity_{};
  bool pinned_ = false;
};

bool readable(const std::string& p) {
  std::error_code ec;
  return !p.empty() && std::filesystem::is_regular_file(p, ec);
}

}  // namespace

std::string dds_default_config_path() {
  if (readable(OMNIEXEC_DDS_LOOPBACK_XML)) return OMNIEXEC_DDS_LOOPBACK_XML;
  if (readable(OMNIEXEC_DDS_INSTALLED_XML)) return OMNIEXEC_DDS_INSTALLED_XML;
  return {};
}

struct DdsBridge::Impl {
  struct Topic {
    std::string name;
    std::string signal;
    const double* source = nullptr;  // bus slot; nullptr for timing
    std::size_t n = 0;               // doubles in the signal
    std::int64_t divisor = 1;
    bool stamped = false;            // sample ends in seq, stamp_ns (sticks, haptic_feedback)
    std::uint64_t seq = 0;           // writer thread's last seq
    dds_entity_t topic = 0;
    dds_entity_t writer = 0;
    std::unique_ptr<RowRing> ring;   // rows: tick, t, data...
    std::vector<double> row;         // writer thread's pop buffer
    std::vector<std::max_align_t> sample;  // writer thread's sample buffer
    // Tick-side counters (one writer: the tick; a plain load + store, no
    // locked read-modify-write) on their own cache line, apart from the writer
    // thread's: sharing one line cost a cache miss and a stall per topic and tick.
    alignas(64) std::atomic<std::uint64_t> pushed{0}, dropped{0};
    alignas(64) std::atomic<std::uint64_t> written{0}, errors{0};
    Ros2Mirror* ros2 = nullptr;      // dds.ros2: the topic's ROS 2 mirror (owned by Impl::ros2), or none
  };
  std::vector<std::unique_ptr<Topic>> topics;
  std::unique_ptr<Ros2Topics> ros2;  // dds.ros2 (ros2_topics.hpp), or null
  Topic events;
  dds_entity_t participant = 0;
  std::thread thread;
  std::atomic<bool> stop{false};
  bool closed = false;

  // Writer thread: one pass over all rings; returns the number written.
  std::size_t drain() {
    std::size_t n = 0;
    for (auto& tp : topics) n += drain(*tp);
    n += drain_events();
    return n;
  }
  std::size_t drain(Topic& tp) {
    std::size_t n = 0;
    auto* bytes = reinterpret_cast<unsigned char*>(tp.sample.data());
    while (tp.ring->pop(tp.row.data())) {
      const std::int64_t tick = static_cast<std::int64_t>(tp.row[0]);
      std::memcpy(bytes, &tick, sizeof tick);
      std::memcpy(bytes + sizeof(double), tp.row.data() + 1, (tp.row.size() - 1) * sizeof(double));
      if (tp.stamped) {
        const std::uint64_t seq = ++tp.seq;
        const std::int64_t stamp = realtime_ns();
        std::memcpy(bytes + tp.row.size() * sizeof(double), &seq, sizeof seq);
        std::memcpy(bytes + (tp.row.size() + 1) * sizeof(double), &stamp, sizeof stamp);
      }
      if (dds_write(tp.writer, bytes) < 0) tp.errors.fetch_add(1, std::memory_order_relaxed);
      else tp.written.fetch_add(1, std::memory_order_relaxed);
      if (tp.ros2 != nullptr) tp.ros2->write(tp.row.data());  // same row, ROS 2 types
      ++n;
    }
    return n;
  }
  std::size_t drain_events() {
    std::size_t n = 0;
    while (events.ring->pop(events.row.data())) {
      omniexec_dds_RunEvent ev{};
      ev.kind = static_cast<int32_t>(events.row[0]);
      ev.tick = static_cast<int64_t>(events.row[1]);
      ev.t = events.row[2];
      ev.wall_ns = static_cast<int64_t>(events.row[3]);
      ev.status = static_cast<int32_t>(events.row[4]);
      if (dds_write(events.writer, &ev) < 0) events.errors.fetch_add(1, std::memory_order_relaxed);
      else events.written.fetch_add(1, std::memory_order_relaxed);
      ++n;
    }
    return n;
  }
  void run() {
    while (true) {
      const bool stopping = stop.load(std::memory_order_acquire);
      const std::size_t n = drain();
      if (stopping && n == 0) break;
      if (n == 0) std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
  }
};

DdsBridge::DdsBridge(const Executive& exec, const DdsConfig& config, const std::string& scenario_file)
    : impl_(std::make_unique<Impl>()) {
  const ScopedTimeshare non_realtime;  // the threads created below are not real-time
  Impl& m = *impl_;
  const std::string where = config.where.empty() ? scenario_file : config.where;
  auto fail = [&](const std::string& at, const std::string& key, const std::string& msg) {
    throw ScenarioError((at.empty() ? where : at) + ": " + key + ": " + msg);
  };

  // Cyclone configuration: dds.config > the user's CYCLONEDDS_URI > loopback.xml.
  if (!config.config.empty()) {
    uri_ = "file://" + config.config;
    setenv("CYCLONEDDS_URI", uri_.c_str(), 1);
  } else if (const char* env = std::getenv("CYCLONEDDS_URI"); env != nullptr && *env != '\0') {
    uri_ = env;
  } else {
    const std::string def = dds_default_config_path();
    if (def.empty()) fail("", "dds", "the loopback configuration loopback.xml is not installed");
    uri_ = "file://" + def;
    setenv("CYCLONEDDS_URI", uri_.c_str(), 1);
  }

  const double base = exec.rate_hz();
  for (const auto& tc : config.topics) {
    auto tp = std::make_unique<Impl::Topic>();
    tp->name = "omniexec/" + tc.name;
    tp->signal = tc.signal;
    const double rate = tc.rate_hz > 0 ? tc.rate_hz : base;
    const double d = base / rate;
    if (rate > base || std::abs(d - std::round(d)) > 1e-9) {
      fail(tc.where, tc.key + ".rate",
           std::to_string(rate) + " Hz does not divide the base rate " + std::to_string(base) + " Hz");
    }
    tp->divisor = static_cast<std::int64_t>(std::round(d));
    if (tc.signal == "timing") {
      tp->n = 3;
    } else {
      SignalType type{};
      if (!exec.signal_type(tc.signal, type)) {
        if (!tc.required) continue;
        fail(tc.where, tc.key + ".signal", "no signal named '" + tc.signal + "' in this run");
      }
      if (descriptor_for(type) == nullptr) {
        fail(tc.where, tc.key + ".signal",
             "signal '" + tc.signal + "' is of type " + signal_type_info(type).name +
                 ", which has no DDS type yet (state, reference, wrench, actuator_command, actuator_state, "
                 "sticks, haptic_feedback, servo_lag)");
      }
      tp->source = exec.signal_data(tc.signal);
      tp->n = signal_type_info(type).doubles;
      tp->stamped = stamped(type);
    }
    tp->ring = std::make_unique<RowRing>(2 + tp->n, kRingRows);
    tp->row.resize(2 + tp->n);
    tp->sample.resize(((4 + tp->n) * sizeof(double) + sizeof(std::max_align_t) - 1) / sizeof(std::max_align_t));
    m.topics.push_back(std::move(tp));
  }

  m.participant = dds_create_participant(static_cast<dds_domainid_t>(config.domain), nullptr, nullptr);
  if (m.participant < 0) {
    fail("", "dds", std::string("cannot create a DDS participant on domain ") + std::to_string(config.domain) +
                        " (CYCLONEDDS_URI=" + uri_ + "): " + dds_strretcode(m.participant));
  }
  auto check = [&](dds_entity_t e, const std::string& what) {
    if (e < 0) {
      dds_delete(m.participant);
      fail("", "dds", "cannot create " + what + ": " + dds_strretcode(e));
    }
    return e;
  };

  // High-rate signals: best-effort, keep-last 1, volatile. A late or slow
  // reader sees the newest sample; nothing ever blocks the writer thread.
  dds_qos_t* data_qos = dds_create_qos();
  dds_qset_reliability(data_qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(data_qos, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_durability(data_qos, DDS_DURABILITY_VOLATILE);
  for (auto& tp : m.topics) {
    const dds_topic_descriptor_t* desc =
        tp->source == nullptr ? &omniexec_dds_Timing_desc
                              : descriptor_for([&] {
                                  SignalType ty{};
                                  exec.signal_type(tp->signal, ty);
                                  return ty;
                                }());
    tp->topic = check(dds_create_topic(m.participant, desc, tp->name.c_str(), nullptr, nullptr),
                      "topic " + tp->name);
    tp->writer = check(dds_create_writer(m.participant, tp->topic, data_qos, nullptr), "writer " + tp->name);
  }
  dds_delete_qos(data_qos);

  // dds.ros2: ROS 2 mirrors of the topics that have a ROS 2 mapping.
  if (config.ros2) {
    try {
      m.ros2 = std::make_unique<Ros2Topics>(m.participant);
      for (auto& tp : m.topics) {
        SignalType ty{};
        if (tp->source != nullptr && exec.signal_type(tp->signal, ty)) {
          tp->ros2 = m.ros2->add(tp->name.substr(std::strlen("omniexec/")), ty, where);
        }
      }
    } catch (...) {
      dds_delete(m.participant);
      throw;
    }
  }

  // Run events: reliable, transient-local, keep-last 16, so a reader that
  // joins after the start still receives it.
  dds_qos_t* ev_qos = dds_create_qos();
  dds_qset_reliability(ev_qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(ev_qos, DDS_HISTORY_KEEP_LAST, 16);
  dds_qset_durability(ev_qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  m.events.name = "omniexec/events";
  m.events.signal = "events";
  m.events.topic = check(dds_create_topic(m.participant, &omniexec_dds_RunEvent_desc, m.events.name.c_str(),
                                          nullptr, nullptr),
                         "topic omniexec/events");
  m.events.writer = check(dds_create_writer(m.participant, m.events.topic, ev_qos, nullptr),
                          "writer omniexec/events");
  dds_delete_qos(ev_qos);
  m.events.ring = std::make_unique<RowRing>(5, 64);
  m.events.row.resize(5);

  m.thread = std::thread([&m] { m.run(); });
}

DdsBridge::~DdsBridge() {
  close();
  if (impl_->participant > 0) dds_delete(impl_->participant);
}

void DdsBridge::on_tick(const TickInfo& info) noexcept {
  for (auto& tp : impl_->topics) {
    Impl::Topic& topic = *tp;
    if (info.tick % topic.divisor != 0) continue;
    double* row = topic.ring->begin_push();
    if (row == nullptr) {
      topic.dropped.store(topic.dropped.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
      continue;
    }
    row[0] = static_cast<double>(info.tick);
    row[1] = info.t;
    if (topic.source != nullptr) {
      std::memcpy(row + 2, topic.source, topic.n * sizeof(double));
    } else {
      row[2] = static_cast<double>(info.prev_tick_ns) * 1e-9;
      row[3] = static_cast<double>(info.wakeup_ns) * 1e-9;
      row[4] = static_cast<double>(info.deadline_misses);
    }
    topic.ring->commit_push();
    topic.pushed.store(topic.pushed.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  }
}

void DdsBridge::publish_event(EventKind kind, std::int64_t tick, double t, std::int32_t status) noexcept {
  const double row[5] = {static_cast<double>(kind), static_cast<double>(tick), t,
                         static_cast<double>(monotonic_ns()), static_cast<double>(status)};
  if (impl_->events.ring->push(row)) impl_->events.pushed.fetch_add(1, std::memory_order_relaxed);
  else impl_->events.dropped.fetch_add(1, std::memory_order_relaxed);
}

bool DdsBridge::wait_for_readers(int readers, double timeout_s) const {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (true) {
    bool all = true;
    auto matched = [&](dds_entity_t w) {
      dds_publication_matched_status_t st{};
      return dds_get_publication_matched_status(w, &st) == DDS_RETCODE_OK &&
             st.current_count >= static_cast<uint32_t>(readers);
    };
    for (const auto& tp : impl_->topics) all = all && matched(tp->writer);
    all = all && matched(impl_->events.writer);
    if (impl_->ros2) all = all && impl_->ros2->matched(readers);
    if (all) return true;
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

void DdsBridge::close() {
  Impl& m = *impl_;
  if (m.closed) return;
  m.closed = true;
  m.stop.store(true, std::memory_order_release);
  if (m.thread.joinable()) m.thread.join();
  m.drain();
  // Give reliable events a moment to be acknowledged before the writer goes.
  if (m.events.written.load() > 0) {
    dds_wait_for_acks(m.events.writer, DDS_MSECS(500));
  }
}

std::vector<DdsTopicStats> DdsBridge::stats() const {
  std::vector<DdsTopicStats> out;
  auto add = [&](const Impl::Topic& tp) {
    out.push_back({tp.name, tp.signal, tp.divisor, tp.pushed.load(), tp.dropped.load(), tp.written.load(),
                   tp.errors.load()});
  };
  for (const auto& tp : impl_->topics) add(*tp);
  add(impl_->events);
  if (impl_->ros2) {
    for (auto& s : impl_->ros2->stats()) out.push_back(std::move(s));
  }
  return out;
}

}  // namespace omniexec
