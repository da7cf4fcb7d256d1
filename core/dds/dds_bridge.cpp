// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "dds_bridge.hpp"

#include <dds/dds.h>
#include <time.h>
#include <pthread.h>
#include <sched.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <cerrno>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <thread>

#include "omniexec/dds_domain.hpp"
#include "omniexec/format.hpp"
#include "omniexec/paths.hpp"
#include "omniexec/dds_pairing.hpp"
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
static_assert(kLayoutMatches<omniexec_dds_AllocationStatus, AllocationStatus>);
static_assert(kLayoutMatches<omniexec_dds_SupervisorStatus, SupervisorStatus>);
static_assert(kLayoutMatches<omniexec_dds_Imu, Imu>);
static_assert(kLayoutMatches<omniexec_dds_PoseMeasurement, PoseMeasurement>);
static_assert(kLayoutMatches<omniexec_dds_EstimatorStatus, EstimatorStatus>);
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

constexpr std::size_t kRingRows = 4096;  // 4 s at 1 kHz (fewer when rows are wide: kRingBytes)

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
    case SignalType::AllocationStatus: return &omniexec_dds_AllocationStatus_desc;
    case SignalType::SupervisorStatus: return &omniexec_dds_SupervisorStatus_desc;
    case SignalType::Imu: return &omniexec_dds_Imu_desc;
    case SignalType::PoseMeasurement: return &omniexec_dds_PoseMeasurement_desc;
    case SignalType::EstimatorStatus: return &omniexec_dds_EstimatorStatus_desc;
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

}  // namespace


namespace {

// One ring carries every topic: a row per tick on which at least one topic
// is due, {tick, t, due mask, sampled_ns, then each topic's doubles at its
// fixed offset}. The tick writes one contiguous row and moves one index,
// however many topics there are (six rings cost six indices' and six slots'
// cache misses after each paced sleep).
constexpr std::size_t kRowHeader = 4;
constexpr std::size_t kMaxTopics = 64;  // bits of the due mask
constexpr std::size_t kRingBytes = std::size_t{8} << 20;  // cap of the ring's memory

std::uint64_t bits_of(double d) {
  std::uint64_t u;
  std::memcpy(&u, &d, sizeof u);
  return u;
}
double as_double(std::uint64_t u) {
  double d;
  std::memcpy(&d, &u, sizeof d);
  return d;
}

}  // namespace

struct DdsBridge::Impl {
  // Tick side: what on_tick reads, contiguous (one or two cache lines for
  // the usual six topics).
  struct Lane {
    const double* source = nullptr;  // bus slot; nullptr for timing
    std::uint32_t n = 0;             // doubles in the signal
    std::uint32_t offset = 0;        // where they start in the row
    std::int64_t divisor = 1;
  };
  // Writer-thread side, one per topic (its size, offset and divisor are its lane's).
  struct Topic {
    std::string name;
    std::string key;                 // dds.topics key
    std::string signal;
    const dds_topic_descriptor_t* desc = nullptr;
    SignalType type{};               // (not for timing)
    bool stamped = false;            // sample ends in seq, stamp_ns (sticks, haptic_feedback)
    std::uint64_t seq = 0;           // writer thread's last seq
    dds_entity_t topic = 0;
    dds_entity_t writer = 0;
    std::vector<std::max_align_t> sample;  // writer thread's sample buffer
    std::atomic<std::uint64_t> written{0}, errors{0};
    Ros2Mirror* ros2 = nullptr;      // dds.ros2: the topic's ROS 2 mirror (owned by Impl::ros2), or none
  };
  std::vector<Lane> lanes;                       // tick side
  std::vector<std::unique_ptr<Topic>> topics;    // same order as lanes
  std::unique_ptr<RowRing> ring;                 // all topics' rows
  // Tick-side counters, per topic, written by the tick only (a plain load and
  // store), on cache lines of their own, apart from everything the writer
  // thread writes (the usual six topics' counts share one line).
  struct alignas(64) TickCounts {
    std::atomic<std::uint64_t> n[kMaxTopics] = {};
  };
  std::unique_ptr<TickCounts> pushed_counts = std::make_unique<TickCounts>();
  std::unique_ptr<TickCounts> dropped_counts = std::make_unique<TickCounts>();
  std::atomic<std::uint64_t>* pushed = pushed_counts->n;
  std::atomic<std::uint64_t>* dropped = dropped_counts->n;
  std::unique_ptr<Ros2Topics> ros2;  // dds.ros2 (ros2_topics.hpp), or null
  // Run events: a ring of their own (written off the tick).
  struct Events {
    dds_entity_t topic = 0, writer = 0;
    std::unique_ptr<RowRing> ring;
    std::atomic<std::uint64_t> pushed{0}, dropped{0}, written{0}, errors{0};
  } events;
  dds_entity_t participant = 0;
  std::thread thread;
  std::atomic<bool> stop{false};
  bool closed = false;

  // Writer thread's wake-up plan (see run()).
  std::int64_t wall_period_ns = 0;  // paced clocks: wall time of one base tick; 0 for clock: sim
  std::int64_t last_sampled_ns = -1;
  std::int64_t last_tick = 0;       // the last row's tick
  std::vector<double> row;          // writer thread's pop buffer
  Histogram queue_delay;            // tick's sampled_ns -> dds_write, ns (writer thread; read after close)

  // Writer thread: everything queued; returns the number of rows written.
  std::size_t drain() {
    std::size_t n = 0;
    const std::int64_t to_realtime = realtime_ns() - monotonic_ns();
    while (ring->pop(row.data())) {
      const auto tick = static_cast<std::int64_t>(row[0]);
      const double t = row[1];
      std::uint64_t due = bits_of(row[2]);
      const auto sampled = static_cast<std::int64_t>(bits_of(row[3]));
      // The sample's DDS source timestamp is when the tick sampled the bus
      // (on this host's CLOCK_REALTIME), so a reader's latency includes the
      // ring and this thread's wake-up as well as the network path.
      const dds_time_t source = sampled + to_realtime;
      queue_delay.record(monotonic_ns() - sampled);
      last_sampled_ns = sampled;
      last_tick = tick;
      while (due != 0) {
        const int i = __builtin_ctzll(due);
        due &= due - 1;
        write(static_cast<std::size_t>(i), tick, t, source);
      }
      if (ros2) ros2->write_clock(t, source);  // dds.ros2.clock: rt/clock once per row
      ++n;
    }
    return n + drain_events();
  }
  // Writer thread: topic i's sample from the row just popped.
  void write(std::size_t i, std::int64_t tick, double t, dds_time_t source) {
    Topic& tp = *topics[i];
    const std::size_t n = lanes[i].n;
    auto* bytes = reinterpret_cast<unsigned char*>(tp.sample.data());
    const double* data = row.data() + kRowHeader + lanes[i].offset;
    std::memcpy(bytes, &tick, sizeof tick);
    std::memcpy(bytes + sizeof(double), &t, sizeof t);
    std::memcpy(bytes + 2 * sizeof(double), data, n * sizeof(double));
    if (tp.stamped) {
      const std::uint64_t seq = ++tp.seq;
      const std::int64_t stamp = source;
      std::memcpy(bytes + (2 + n) * sizeof(double), &seq, sizeof seq);
      std::memcpy(bytes + (3 + n) * sizeof(double), &stamp, sizeof stamp);
    }
    if (dds_write_ts(tp.writer, bytes, source) < 0) tp.errors.fetch_add(1, std::memory_order_relaxed);
    else tp.written.fetch_add(1, std::memory_order_relaxed);
    if (tp.ros2 != nullptr) tp.ros2->write(t, data, source);  // same row, ROS 2 types
  }
  std::size_t drain_events() {
    std::size_t n = 0;
    double ev_row[5];
    while (events.ring->pop(ev_row)) {
      omniexec_dds_RunEvent ev{};
      ev.kind = static_cast<int32_t>(ev_row[0]);
      ev.tick = static_cast<int64_t>(ev_row[1]);
      ev.t = ev_row[2];
      ev.wall_ns = static_cast<int64_t>(ev_row[3]);
      ev.status = static_cast<int32_t>(ev_row[4]);
      if (dds_write(events.writer, &ev) < 0) events.errors.fetch_add(1, std::memory_order_relaxed);
      else events.written.fetch_add(1, std::memory_order_relaxed);
      ++n;
    }
    return n;
  }
  // The writer thread. The tick cannot wake it (that would be a system call
  // on the tick), so it plans its own wake-ups. With a paced clock the next
  // row comes on the first tick after the last row's on which some topic is
  // due, that many wall periods after the last row's sample time: it sleeps
  // (in steps of at most kIdle, so close() is never held up by a slow
  // topic's long gap) until shortly before then (early by its own measured wake-up
  // lateness, which on a VM is tens of microseconds), then spins (reading
  // the ring's index, no system call) until the row arrives or kSpin after
  // it was due; a later row is polled for every kPoll, and when none has
  // come for half a period (a stalled or finished tick) every kIdle. With
  // clock: sim ticks are not paced: rows are drained every kIdle in batches.
  static constexpr std::int64_t kLead = 3'000;     // ns after the expected sample time
  static constexpr std::int64_t kMargin = 5'000;   // ns woken before that, beyond the lateness
  static constexpr std::int64_t kSpin = 30'000;    // ns spun past the due time at most
  static constexpr std::int64_t kPoll = 20'000;    // ns
  static constexpr std::int64_t kIdle = 500'000;   // ns
  std::int64_t wake_late_ns = 20'000;  // estimate of this thread's wake-up lateness (EWMA, writer thread)
  std::atomic<std::uint64_t> spin_ns{0};  // total time spent spinning (writer thread; for the docs' CPU figure)
  static void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#else
    std::this_thread::yield();
#endif
  }
  void run() {
    // Sleeps end when asked: the default timer slack of a SCHED_OTHER thread
    // (50 us) would be added to every wake-up.
    prctl(PR_SET_TIMERSLACK, 1000UL, 0UL, 0UL, 0UL);
    while (true) {
      const bool stopping = stop.load(std::memory_order_acquire);
      const std::size_t n = drain();
      if (stopping && n == 0) break;
      if (n > 0) continue;
      const std::int64_t now = monotonic_ns();
      if (wall_period_ns == 0 || last_sampled_ns < 0) {
        sleep_until(now + kIdle);
        continue;
      }
      // The next row's tick: the first tick after the last row's on which
      // some topic is due (topics at rates that do not divide each other
      // give unevenly spaced rows).
      std::int64_t next = lanes.empty() ? last_tick + 1 : std::numeric_limits<std::int64_t>::max();
      for (const Lane& l : lanes) next = std::min(next, (last_tick / l.divisor + 1) * l.divisor);
      const std::int64_t gap = (next - last_tick) * wall_period_ns;
      const std::int64_t due = last_sampled_ns + gap + kLead;
      if (now + wake_late_ns + kMargin < due) {
        const std::int64_t at = due - wake_late_ns - kMargin;
        if (at - now > kIdle) {  // a slow topic's long gap: sleep in steps, so close() is not held up
          sleep_until(now + kIdle);
          continue;
        }
        sleep_until(at);
        const std::int64_t woke = monotonic_ns();
        wake_late_ns += ((woke - at) - wake_late_ns) / 8;
        wake_late_ns = std::clamp<std::int64_t>(wake_late_ns, 0, gap / 2);
        std::int64_t t = woke;
        while (ring->size() == 0 && t < due + kSpin && !stop.load(std::memory_order_relaxed)) {
          cpu_relax();
          t = monotonic_ns();
        }
        spin_ns.fetch_add(static_cast<std::uint64_t>(t - woke), std::memory_order_relaxed);
      } else if (now < due + gap / 2) {
        sleep_until(now + kPoll);
      } else {
        sleep_until(now + kIdle);
      }
    }
  }
  static void sleep_until(std::int64_t mono_ns) {
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(mono_ns / 1'000'000'000);
    ts.tv_nsec = static_cast<long>(mono_ns % 1'000'000'000);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
  }
};

namespace {

// What the dds: section resolves to against a run: every load-time check of
// the section, in one place, for the bridge's constructor and for
// dds_check() (`omniexec check`). Creates no DDS entity; selects the Cyclone
// configuration (dds_domain::select sets CYCLONEDDS_URI).
struct PlannedTopic {
  std::string name;    // DDS topic name: omniexec/[<vehicle id>/]<key>
  std::string key;     // dds.topics key
  std::string signal;  // bus signal or "timing"
  SignalType type{};   // (not for timing)
  bool timing = false;
  const dds_topic_descriptor_t* desc = nullptr;
  std::int64_t divisor = 1;
  std::size_t doubles = 3;
  double rate_hz = 0;
  std::vector<Ros2TopicName> ros2;  // its ROS 2 mirrors (dds.ros2)
};
struct DdsPlan {
  std::string where;
  dds_domain::Selection selection;
  std::string vehicle_id;
  bool vehicle_followed = false;  // taken from the run's dds_joystick task (dds.vehicle_id empty)
  std::vector<PlannedTopic> topics;
};

DdsPlan plan_dds(const Executive& exec, const DdsConfig& config, const std::string& scenario_file) {
  DdsPlan plan;
  plan.where = config.where.empty() ? scenario_file : config.where;
  auto fail = [&](const std::string& at, const std::string& key, const std::string& msg) {
    throw ScenarioError((at.empty() ? plan.where : at) + ": " + key + ": " + msg);
  };

  // Cyclone configuration: dds.config > the configuration the domain already
  // runs with in this process (a dds_joystick task's) > the user's
  // CYCLONEDDS_URI > loopback.xml. Cyclone reads it once per domain and
  // process (omniexec/dds_domain.hpp): a dds.config other than the one in
  // force would be ignored, so it is refused.
  const std::string fallback = default_dds_config();
  plan.selection = dds_domain::select(config.domain, config.config.empty() ? std::string() : "file://" + config.config,
                                      fallback.empty() ? std::string() : "file://" + fallback);
  if (!plan.selection.conflict.empty()) {
    fail("", "dds.config",
         "'" + config.config + "' cannot apply: DDS domain " + std::to_string(config.domain) +
             " already runs in this process with CYCLONEDDS_URI=" + plan.selection.conflict +
             " (a dds_joystick task's; Cyclone takes one configuration per domain and process): give both "
             "the same file, or the bridge another dds.domain");
  }
  if (plan.selection.uri.empty()) fail("", "dds", "the loopback configuration loopback.xml is not installed");

  // Vehicle id (omniexec/dds_pairing.hpp): the bridge's topics live under
  // omniexec/<id>/ with the joystick's and its events; a dds_joystick task of
  // the run on the same domain runs on one id, which the bridge follows when
  // dds.vehicle_id is not given, and must equal when it is.
  plan.vehicle_id = config.vehicle_id;
  if (!dds_pairing::valid_vehicle_id(plan.vehicle_id)) {
    fail("", "dds.vehicle_id", "'" + plan.vehicle_id + "' is not a vehicle id: " + dds_pairing::kVehicleIdRule);
  }
  std::string task_vehicle;
  if (dds_pairing::recorded_vehicle(config.domain, task_vehicle) && plan.selection.was_running) {
    if (plan.vehicle_id.empty()) {
      plan.vehicle_id = task_vehicle;
      plan.vehicle_followed = !task_vehicle.empty();
    } else if (plan.vehicle_id != task_vehicle) {
      fail("", "dds.vehicle_id",
           "'" + plan.vehicle_id + "' differs from the vehicle_id '" + task_vehicle +
               "' of this run's dds_joystick task on DDS domain " + std::to_string(config.domain) +
               " (its joystick topics and events would live apart from the bridge's): give both the same id, "
               "or leave dds.vehicle_id out (the bridge then takes the task's)");
    }
  }
  const std::string root = dds_pairing::topic_root(plan.vehicle_id);

  const double base = exec.rate_hz();
  Ros2Names ros2_names;
  for (const auto& tc : config.topics) {
    PlannedTopic tp;
    tp.name = root + tc.name;
    tp.key = tc.name;
    tp.signal = tc.signal;
    tp.rate_hz = tc.rate_hz > 0 ? tc.rate_hz : base;
    tp.divisor = rate_divisor(base, tp.rate_hz);
    if (tp.divisor == 0) {
      fail(tc.where, tc.key + ".rate",
           format_double(tp.rate_hz) + " Hz does not divide the base rate " + format_double(base) + " Hz");
    }
    if (tc.signal == "timing") {
      tp.timing = true;
      tp.desc = &omniexec_dds_Timing_desc;
    } else {
      if (!exec.signal_type(tc.signal, tp.type)) {
        if (!tc.required) continue;
        fail(tc.where, tc.key + ".signal", "no signal named '" + tc.signal + "' in this run");
      }
      tp.desc = descriptor_for(tp.type);
      if (tp.desc == nullptr) {
        fail(tc.where, tc.key + ".signal",
             "signal '" + tc.signal + "' is of type " + signal_type_info(tp.type).name +
                 ", which has no DDS type yet (state, reference, wrench, actuator_command, actuator_state, "
                 "sticks, haptic_feedback, servo_lag)");
      }
      tp.doubles = signal_type_info(tp.type).doubles;
      if (config.ros2.enabled) tp.ros2 = ros2_names.claim(tc.name, tp.type, config.ros2.prefix, plan.where);
    }
    if (plan.topics.size() == kMaxTopics) {
      fail(tc.where, tc.key, "more than " + std::to_string(kMaxTopics) + " DDS topics in one run");
    }
    plan.topics.push_back(std::move(tp));
  }
  return plan;
}

std::string format_rate(double hz) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", hz);
  return b;
}

}  // namespace

std::string dds_check(const Executive& exec, const DdsConfig& config, const std::string& scenario_file) {
  const DdsPlan plan = plan_dds(exec, config, scenario_file);
  // The Cyclone configuration itself (a malformed file, an interface that
  // does not exist) shows only when a participant is created on it: create
  // one and delete it again, as the bridge's constructor would fail.
  if (!plan.selection.was_running) {
    const dds_entity_t pp = dds_create_participant(static_cast<dds_domainid_t>(config.domain), nullptr, nullptr);
    if (pp < 0) {
      throw ScenarioError(plan.where + ": dds: cannot create a DDS participant on domain " +
                          std::to_string(config.domain) + " (CYCLONEDDS_URI=" + plan.selection.uri +
                          "): " + dds_strretcode(pp));
    }
    dds_delete(pp);
  }
  std::string d = "dds: domain " + std::to_string(config.domain) + ", " +
                  dds_pairing::vehicle_text(plan.vehicle_id) + (plan.vehicle_followed ? " (the dds_joystick task's)" : "") +
                  ", CYCLONEDDS_URI=" + plan.selection.uri + "\n";
  for (const auto& tp : plan.topics) {
    d += "  dds " + tp.name + " <- " + tp.signal + " at " + format_rate(tp.rate_hz) + " Hz";
    for (const auto& r : tp.ros2) d += ", " + r.topic;
    d += "\n";
  }
  d += "  dds " + dds_pairing::events_topic(plan.vehicle_id) + " (run events)";
  if (config.ros2.enabled && config.ros2.clock) d += ", rt/clock";
  d += "\n";
  return d;
}

DdsBridge::DdsBridge(const Executive& exec, const DdsConfig& config, const std::string& scenario_file)
    : impl_(std::make_unique<Impl>()) {
  const ScopedTimeshare non_realtime;  // the threads created below are not real-time
  Impl& m = *impl_;
  const DdsPlan plan = plan_dds(exec, config, scenario_file);  // every load-time check
  const std::string& where = plan.where;
  auto fail = [&](const std::string& key, const std::string& msg) {
    throw ScenarioError(where + ": " + key + ": " + msg);
  };
  uri_ = plan.selection.uri;
  vehicle_id_ = plan.vehicle_id;

  const double base = exec.rate_hz();
  std::size_t width = kRowHeader;
  for (const auto& pt : plan.topics) {
    auto tp = std::make_unique<Impl::Topic>();
    tp->name = pt.name;
    tp->key = pt.key;
    tp->signal = pt.signal;
    tp->desc = pt.desc;
    tp->type = pt.type;
    tp->stamped = !pt.timing && stamped(pt.type);
    const double* source = pt.timing ? nullptr : exec.signal_data(pt.signal);
    const std::size_t n = pt.doubles;
    tp->sample.resize(((4 + n) * sizeof(double) + sizeof(std::max_align_t) - 1) / sizeof(std::max_align_t));
    m.lanes.push_back({source, static_cast<std::uint32_t>(n), static_cast<std::uint32_t>(width - kRowHeader), pt.divisor});
    width += n;
    m.topics.push_back(std::move(tp));
  }
  const std::size_t rows = std::max<std::size_t>(64, std::min(kRingRows, kRingBytes / (width * sizeof(double))));
  m.ring = std::make_unique<RowRing>(width, rows);
  m.row.resize(width);
  if (exec.scenario().clock != ClockKind::kSim) {
    const double scale = exec.scenario().clock == ClockKind::kScaled ? exec.scenario().realtime.scale : 1.0;
    m.wall_period_ns = static_cast<std::int64_t>(std::llround(1e9 / base / scale));
  }

  m.participant = dds_create_participant(static_cast<dds_domainid_t>(config.domain), nullptr, nullptr);
  if (m.participant < 0) {
    fail("dds", std::string("cannot create a DDS participant on domain ") + std::to_string(config.domain) +
                    " (CYCLONEDDS_URI=" + uri_ + "): " + dds_strretcode(m.participant));
  }
  dds_domain::record(config.domain, plan.selection);
  auto check = [&](dds_entity_t e, const std::string& what) {
    if (e < 0) {
      dds_delete(m.participant);
      fail("dds", "cannot create " + what + ": " + dds_strretcode(e));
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
    tp->topic = check(dds_create_topic(m.participant, tp->desc, tp->name.c_str(), nullptr, nullptr),
                      "topic " + tp->name);
    tp->writer = check(dds_create_writer(m.participant, tp->topic, data_qos, nullptr), "writer " + tp->name);
  }
  dds_delete_qos(data_qos);

  // dds.ros2: ROS 2 mirrors of the topics that have a ROS 2 mapping.
  if (config.ros2.enabled) {
    try {
      m.ros2 = std::make_unique<Ros2Topics>(m.participant, config.ros2);
      if (config.ros2.clock) m.ros2->add_clock(where);
      for (auto& tp : m.topics) {
        if (tp->signal != "timing") tp->ros2 = m.ros2->add(tp->key, tp->type, where);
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
  const std::string events_topic = dds_pairing::events_topic(vehicle_id_);
  m.events.topic = check(dds_create_topic(m.participant, &omniexec_dds_RunEvent_desc, events_topic.c_str(),
                                          nullptr, nullptr),
                         "topic " + events_topic);
  m.events.writer = check(dds_create_writer(m.participant, m.events.topic, ev_qos, nullptr),
                          "writer " + events_topic);
  dds_delete_qos(ev_qos);
  m.events.ring = std::make_unique<RowRing>(5, 64);

  m.thread = std::thread([&m] { m.run(); });
}

DdsBridge::~DdsBridge() {
  close();
  if (impl_->participant > 0) dds_delete(impl_->participant);
}

void DdsBridge::on_tick(const TickInfo& info) noexcept {
  Impl& m = *impl_;
  const std::size_t nt = m.lanes.size();
  std::uint64_t due = 0;
  for (std::size_t i = 0; i < nt; ++i) {
    const std::int64_t d = m.lanes[i].divisor;
    if (d == 1 || info.tick % d == 0) due |= std::uint64_t{1} << i;
  }
  if (due == 0) return;
  double* row = m.ring->begin_push();
  if (row == nullptr) {
    for (std::size_t i = 0; i < nt; ++i) {
      if ((due >> i) & 1U) m.dropped[i].store(m.dropped[i].load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    }
    return;
  }
  row[0] = static_cast<double>(info.tick);
  row[1] = info.t;
  row[2] = as_double(due);
  row[3] = as_double(static_cast<std::uint64_t>(info.sampled_ns));
  double* data = row + kRowHeader;
  for (std::size_t i = 0; i < nt; ++i) {
    if (((due >> i) & 1U) == 0) continue;
    const Impl::Lane& l = m.lanes[i];
    if (l.source != nullptr) {
      std::memcpy(data + l.offset, l.source, l.n * sizeof(double));
    } else {
      data[l.offset] = static_cast<double>(info.prev_tick_ns) * 1e-9;
      data[l.offset + 1] = static_cast<double>(info.wakeup_ns) * 1e-9;
      data[l.offset + 2] = static_cast<double>(info.deadline_misses);
    }
    m.pushed[i].store(m.pushed[i].load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  }
  m.ring->commit_push();
}

bool DdsBridge::backlogged() const noexcept {
  const RowRing& r = *impl_->ring;
  return r.size() * 4 >= r.capacity() * 3;
}

void DdsBridge::publish_event(EventKind kind, std::int64_t tick, double t, std::int32_t status) noexcept {
  const double row[5] = {static_cast<double>(kind), static_cast<double>(tick), t,
                         static_cast<double>(monotonic_ns()), static_cast<double>(status)};
  if (impl_->events.ring->push(row)) impl_->events.pushed.fetch_add(1, std::memory_order_relaxed);
  else impl_->events.dropped.fetch_add(1, std::memory_order_relaxed);
}

void DdsBridge::publish_task_event(const EventText& e) noexcept {
  omniexec_dds_RunEvent ev{};
  ev.kind = omniexec_dds_kEventTask;
  ev.tick = e.tick;
  ev.t = e.t;
  ev.wall_ns = monotonic_ns();
  ev.status = e.code;
  auto copy = [](char* to, std::size_t size, const std::string& from) {
    const std::size_t n = std::min(size - 1, from.size());
    std::memcpy(to, from.data(), n);
    to[n] = '\0';
  };
  copy(ev.source, sizeof ev.source, e.source);
  copy(ev.what, sizeof ev.what, e.kind + " " + e.from + " -> " + e.to);
  copy(ev.reason, sizeof ev.reason, e.reason);
  ev.value = e.value;
  if (dds_write(impl_->events.writer, &ev) < 0) impl_->events.errors.fetch_add(1, std::memory_order_relaxed);
  else impl_->events.written.fetch_add(1, std::memory_order_relaxed);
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
  const Impl& m = *impl_;
  std::vector<DdsTopicStats> out;
  for (std::size_t i = 0; i < m.topics.size(); ++i) {
    const Impl::Topic& tp = *m.topics[i];
    out.push_back({tp.name, tp.signal, m.lanes[i].divisor, m.pushed[i].load(), m.dropped[i].load(), tp.written.load(),
                   tp.errors.load()});
  }
  out.push_back({dds_pairing::events_topic(vehicle_id_), "events", 1, m.events.pushed.load(), m.events.dropped.load(),
                 m.events.written.load(), m.events.errors.load()});
  if (m.ros2) {
    for (auto& s : m.ros2->stats()) out.push_back(std::move(s));
  }
  return out;
}

DdsQueueDelay DdsBridge::queue_delay() const {
  if (!impl_->closed) return {};  // the writer thread's; complete once it has stopped
  const Histogram& h = impl_->queue_delay;
  return {h.count(), h.quantile(0.5), h.quantile(0.99), h.max(),
          static_cast<std::int64_t>(impl_->spin_ns.load())};
}

}  // namespace omniexec
