// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Task "dds_joystick" (driver): the haptic joystick as a remote process
// (omniexec-joystick, tools/joystick) over Cyclone DDS. A non-real-time I/O
// thread owns the DDS entities: it takes the samples of the sticks topic,
// validates each one, hands the latest accepted one to step() through a
// triple buffer, watches the reader's liveliness and deadline statuses, and
// writes the feedback torques (from step(), through a second triple buffer)
// and the failsafe events (through an SPSC ring). step() does no I/O, takes
// no lock and allocates nothing:
//
//   accept  = all fields finite, |left|, |right| <= stick_limit, |body| <= body_limit,
//             |rate| <= rate_limit, valid in {0, 1}, seq > the writer's last seq,
//             (max_age > 0) |now_realtime - stamp_ns| <= max_age
//   live    = an accepted sample, now - t_arrival <= failsafe_timeout, no deadline
//             missed since it, a live writer (liveliness), and its valid = 1
//   sticks  = the latest accepted sample when live, else centred, level, rates 0, valid 0
//
// t_arrival is the I/O thread's CLOCK_MONOTONIC when it took the sample; the
// failsafe is measured on the wall clock, so this task is for `clock:
// realtime` runs (README.md).

#include <dds/dds.h>
#include <time.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>
#include <thread>

#include "omniexec/dds_domain.hpp"
#include "omniexec/plugin.hpp"
#include "omniexec_signals.h"
#include "realtime/spsc_ring.hpp"
#include "realtime/triple_buffer.hpp"
#include "sample_check.hpp"

namespace omniexec::plugins {
namespace {

constexpr double kPi = 3.14159265358979323846;
// The serial driver's full range: +-1000 counts from centre at its default
// 2 pi / 4096 rad per count (STS3032 12-bit encoder) for the sticks, and
// +-1000 counts at pi / 2000 rad per count (the firmware's +-90 deg) for the body.
constexpr double kDefaultStickLimit = 1000.0 * 2.0 * kPi / 4096.0;
constexpr double kDefaultBodyLimit = kPi / 2.0;
// A stick crossing its whole +-1.53 rad range in 30 ms; faster is not a hand.
constexpr double kDefaultRateLimit = 100.0;
constexpr int kTakeBatch = 16;

static_assert(sizeof(omniexec_dds_Sticks) == 4 * sizeof(double) + sizeof(Sticks));
static_assert(sizeof(omniexec_dds_HapticFeedback) == 4 * sizeof(double) + sizeof(HapticFeedback));

std::string text(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

std::int64_t clock_ns(clockid_t clock) noexcept {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

dds_duration_t to_duration(double s) { return static_cast<dds_duration_t>(std::llround(s * 1e9)); }

// What the I/O thread hands to step(): the latest accepted sample.
struct StickFrame {
  double left[2] = {}, right[2] = {}, body[2] = {}, rate[4] = {};
  double valid = 0;
  std::int64_t arrival_ns = 0;  // CLOCK_MONOTONIC when taken
  std::uint64_t n = 0;          // accepted samples so far, this one included (0: none yet)
  double latency = 0;           // CLOCK_REALTIME at take minus the sample's stamp_ns, s
};

// What step() hands to the I/O thread.
struct FeedbackFrame {
  double tau[kStickAxes] = {};
  std::int64_t tick = 0;
  double t = 0;
};

struct EventRow {
  std::int32_t kind = 0;
  std::int32_t status = 0;
  std::int64_t tick = 0;
  double t = 0;
  std::int64_t wall_ns = 0;
};

class DdsJoystick final : public Task {
 public:
  /// Non-real-time: parameters and ports.
  static void describe(PluginSpec& spec) {
    spec.description(
        "remote haptic joystick over Cyclone DDS (omniexec-joystick): sticks in, feedback "
        "torques out; validation, deadline/liveliness/timeout failsafe, failsafe events; "
        "I/O thread, lock-free hand-over");
    spec.param_int("domain", 0).range(0, 230).doc("DDS domain id (the omniexec-joystick's --domain)");
    spec.param_string("config", "")
        .doc("Cyclone DDS XML file (relative to the scenario file); empty: $CYCLONEDDS_URI, "
             "else the shipped loopback-only core/dds/loopback.xml");
    spec.param_string("sticks_topic", "omniexec/joystick/sticks").doc("topic of the sticks (type Sticks)");
    spec.param_string("feedback_topic", "omniexec/joystick/feedback")
        .doc("topic of the feedback torques written back (type HapticFeedback)");
    spec.param_double("failsafe_timeout", 0.1).unit("s").range(0.001, 10.0)
        .doc("no valid sample accepted for longer than this: failsafe (sticks.valid = 0)");
    spec.param_double("deadline", 0.1).unit("s").range(0.001, 10.0)
        .doc("requested DDS deadline of the sticks reader; a miss is a failsafe until the next sample "
             "(the writer must offer a deadline no longer than this)");
    spec.param_string("liveliness", "automatic")
        .doc("requested DDS liveliness kind: automatic or manual_by_participant");
    spec.param_double("lease", 0.2).unit("s").range(0.001, 3600.0)
        .doc("requested liveliness lease duration; a writer not asserted within it is lost: failsafe");
    spec.param_double("stick_limit", kDefaultStickLimit).unit("rad").range(0.0, kPi)
        .doc("largest |left|, |right| accepted; default the serial driver's +-1000 counts at 2 pi / 4096");
    spec.param_double("body_limit", kDefaultBodyLimit).unit("rad").range(0.0, kPi)
        .doc("largest |body roll|, |body pitch| accepted; default pi/2 (the firmware's +-90 deg)");
    spec.param_double("rate_limit", kDefaultRateLimit).unit("rad/s").range(0.0, 1e4)
        .doc("largest |rate| accepted on each stick axis");
    spec.param_double("max_age", 0.0).unit("s").range(0.0, 3600.0)
        .doc("reject a sample whose stamp_ns differs from this host's CLOCK_REALTIME by more than "
             "this (needs synchronised clocks across hosts); 0 = off");
    spec.param_double("feedback_rate", 100.0).unit("Hz").range(1.0, 1000.0)
        .doc("rate at which the I/O thread writes the latest feedback torques");
    spec.input<HapticFeedback>("haptic_feedback",
                               "feedback torque on lx, ly, rx, ry [N m], written back; unconnected: none",
                               true);
    spec.output<Sticks>("sticks", "left/right x,y [rad], body roll,pitch [rad], rate [rad/s], valid");
    spec.output<Scalar>("link_lost", "1 while in failsafe (sticks.valid = 0), else 0");
    spec.output<Scalar>("failsafe_reason",
                        "bits: 1 no sample yet, 2 timeout, 4 deadline missed, 8 liveliness lost, "
                        "16 source says invalid; 0 when live");
    spec.output<Scalar>("failsafe_entries", "live -> failsafe transitions since activate()");
    spec.output<Scalar>("resumes", "failsafe -> live transitions since activate() (the first sample too)");
    spec.output<Scalar>("samples_ok", "samples accepted since activate()");
    spec.output<Scalar>("samples_non_finite", "samples rejected: a NaN or infinite field");
    spec.output<Scalar>("samples_out_of_range", "samples rejected: beyond a limit, or valid not 0 or 1");
    spec.output<Scalar>("samples_out_of_order", "samples rejected: seq not above the writer's last");
    spec.output<Scalar>("samples_stale", "samples rejected: older than max_age by their stamp");
    spec.output<Scalar>("deadline_missed", "DDS requested-deadline misses since activate()");
    spec.output<Scalar>("liveliness_lost", "times the last live writer was lost since activate()");
    spec.output<Scalar>("writers", "matched writers on the sticks topic now");
    spec.output<Scalar>("sample_age", "s since the latest accepted sample was taken (CLOCK_MONOTONIC); "
                                      "-1 before the first");
    spec.output<Scalar>("sample_latency", "s: receive CLOCK_REALTIME minus the sample's stamp_ns "
                                          "(meaningful with synchronised clocks)");
    spec.output<Scalar>("feedback_sent", "feedback samples written since activate()");
    spec.output<Scalar>("feedback_non_finite", "steps with a non-finite feedback torque (sent as 0)");
  }

  DdsJoystick() = default;
  DdsJoystick(const DdsJoystick&) = delete;
  DdsJoystick& operator=(const DdsJoystick&) = delete;
  ~DdsJoystick() override { shutdown(); }

  /// Non-real-time: validates the parameters, creates the DDS entities,
  /// starts the I/O thread. Throws ConfigError with the offending values.
  void configure(const Params& params, const Ports& ports, const ConfigContext& ctx) override {
    shutdown();
    const std::int64_t domain = params.get_int("domain");
    if (domain < 0 || domain > 230) throw ConfigError("domain = " + std::to_string(domain) + " is outside [0, 230]");
    timeout_ns_ = std::llround(positive(params, "failsafe_timeout", "s") * 1e9);
    const double deadline = positive(params, "deadline", "s");
    const double lease = positive(params, "lease", "s");
    const std::string& live = params.get_string("liveliness");
    dds_liveliness_kind_t kind = DDS_LIVELINESS_AUTOMATIC;
    if (live == "manual_by_participant") {
      kind = DDS_LIVELINESS_MANUAL_BY_PARTICIPANT;
    } else if (live != "automatic") {
      throw ConfigError("liveliness = '" + live + "' must be automatic or manual_by_participant");
    }
    stick_limit_ = nonneg(params, "stick_limit", "rad");
    body_limit_ = nonneg(params, "body_limit", "rad");
    rate_limit_ = nonneg(params, "rate_limit", "rad/s");
    max_age_ns_ = std::llround(nonneg(params, "max_age", "s") * 1e9);
    const double fb_rate = positive(params, "feedback_rate", "Hz");
    send_period_ns_ = std::llround(1e9 / fb_rate);
    const std::string& sticks_topic = params.get_string("sticks_topic");
    const std::string& feedback_topic = params.get_string("feedback_topic");
    if (sticks_topic.empty()) throw ConfigError("sticks_topic is empty");
    if (feedback_topic.empty()) throw ConfigError("feedback_topic is empty");
    if (sticks_topic == feedback_topic)
      throw ConfigError("sticks_topic and feedback_topic are both '" + sticks_topic + "'");

    feedback_in_ = ports.connected("haptic_feedback") ? &ports.input<HapticFeedback>("haptic_feedback") : nullptr;
    sticks_ = &ports.output<Sticks>("sticks");
    out_link_lost_ = &ports.output<Scalar>("link_lost");
    out_reason_ = &ports.output<Scalar>("failsafe_reason");
    out_entries_ = &ports.output<Scalar>("failsafe_entries");
    out_resumes_ = &ports.output<Scalar>("resumes");
    out_ok_ = &ports.output<Scalar>("samples_ok");
    out_non_finite_ = &ports.output<Scalar>("samples_non_finite");
    out_range_ = &ports.output<Scalar>("samples_out_of_range");
    out_order_ = &ports.output<Scalar>("samples_out_of_order");
    out_stale_ = &ports.output<Scalar>("samples_stale");
    out_deadline_ = &ports.output<Scalar>("deadline_missed");
    out_liveliness_ = &ports.output<Scalar>("liveliness_lost");
    out_writers_ = &ports.output<Scalar>("writers");
    out_age_ = &ports.output<Scalar>("sample_age");
    out_latency_ = &ports.output<Scalar>("sample_latency");
    out_sent_ = &ports.output<Scalar>("feedback_sent");
    out_fb_non_finite_ = &ports.output<Scalar>("feedback_non_finite");

    const dds_domain::Selection sel = select_config(params, ctx, domain);
    participant_ = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
    if (participant_ < 0) {
      const std::string why = dds_strretcode(participant_);
      participant_ = 0;
      throw ConfigError("cannot create a DDS participant on domain " + std::to_string(domain) +
                        " (CYCLONEDDS_URI=" + uri_ + "): " + why);
    }
    dds_domain::record(domain, sel);
    auto check = [&](dds_entity_t e, const std::string& what) {
      if (e < 0) {
        const std::string why = dds_strretcode(e);
        shutdown();
        throw ConfigError("cannot create " + what + ": " + why);
      }
      return e;
    };
    const dds_entity_t st = check(
        dds_create_topic(participant_, &omniexec_dds_Sticks_desc, sticks_topic.c_str(), nullptr, nullptr),
        "topic " + sticks_topic);
    // Sticks: reliable (exact rejection counts; the writer keeps only its last
    // sample, so a repair never carries an old position), volatile, keep-last
    // 16 (a burst is taken whole, each sample validated), deadline, liveliness.
    dds_qos_t* rq = dds_create_qos();
    dds_qset_reliability(rq, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_durability(rq, DDS_DURABILITY_VOLATILE);
    dds_qset_history(rq, DDS_HISTORY_KEEP_LAST, 16);
    dds_qset_deadline(rq, to_duration(deadline));
    dds_qset_liveliness(rq, kind, to_duration(lease));
    reader_ = check(dds_create_reader(participant_, st, rq, nullptr), "reader " + sticks_topic);
    dds_delete_qos(rq);
    dds_set_status_mask(reader_, DDS_DATA_AVAILABLE_STATUS | DDS_LIVELINESS_CHANGED_STATUS |
                                     DDS_REQUESTED_DEADLINE_MISSED_STATUS | DDS_SUBSCRIPTION_MATCHED_STATUS |
                                     DDS_REQUESTED_INCOMPATIBLE_QOS_STATUS);
    // Feedback: best-effort, keep-last 1, volatile (a late torque is useless).
    const dds_entity_t ft = check(dds_create_topic(participant_, &omniexec_dds_HapticFeedback_desc,
                                                   feedback_topic.c_str(), nullptr, nullptr),
                                  "topic " + feedback_topic);
    dds_qos_t* fq = dds_create_qos();
    dds_qset_reliability(fq, DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_history(fq, DDS_HISTORY_KEEP_LAST, 1);
    dds_qset_durability(fq, DDS_DURABILITY_VOLATILE);
    feedback_writer_ = check(dds_create_writer(participant_, ft, fq, nullptr), "writer " + feedback_topic);
    dds_delete_qos(fq);
    // Failsafe events: the run-events topic with the bridge's QoS (reliable,
    // transient-local, keep-last 16).
    const dds_entity_t et = check(
        dds_create_topic(participant_, &omniexec_dds_RunEvent_desc, "omniexec/events", nullptr, nullptr),
        "topic omniexec/events");
    dds_qos_t* eq = dds_create_qos();
    dds_qset_reliability(eq, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_history(eq, DDS_HISTORY_KEEP_LAST, 16);
    dds_qset_durability(eq, DDS_DURABILITY_TRANSIENT_LOCAL);
    event_writer_ = check(dds_create_writer(participant_, et, eq, nullptr), "writer omniexec/events");
    dds_delete_qos(eq);

    waitset_ = check(dds_create_waitset(participant_), "waitset");
    guard_ = check(dds_create_guardcondition(participant_), "guard condition");
    dds_waitset_attach(waitset_, reader_, reader_);
    dds_waitset_attach(waitset_, guard_, guard_);
    stop_.store(false, std::memory_order_relaxed);
    thread_ = std::thread([this] { io_loop(); });
  }

  /// Non-real-time: counters restart from zero, the outputs from "no sample
  /// yet" (failsafe), the feedback from none; the I/O thread starts sending.
  void activate(const StepContext&) override {
    base_ok_ = ok_.load();
    base_non_finite_ = non_finite_.load();
    base_range_ = out_of_range_.load();
    base_order_ = out_of_order_.load();
    base_stale_ = stale_.load();
    base_deadline_ = deadline_missed_.load();
    base_liveliness_ = liveliness_lost_.load();
    base_sent_ = sent_.load();
    // Only samples taken from now on count as live.
    frames_.update();
    activation_n_ = frames_.front().n;
    was_live_ = false;
    entries_ = resumes_ = fb_non_finite_ = 0;
    FeedbackFrame& f = feedback_.back();
    f = FeedbackFrame{};
    feedback_.publish();
    write_outputs(frames_.front(), kNoSample, clock_ns(CLOCK_MONOTONIC));
    active_.store(true, std::memory_order_release);
  }

  /// Real-time: no I/O, no lock, no allocation.
  void step(const StepContext& ctx) noexcept override {
    // Feedback torques to the I/O thread (non-finite: none on that axis).
    FeedbackFrame& f = feedback_.back();
    bool bad = false;
    for (int j = 0; j < kStickAxes; ++j) {
      const double tau = feedback_in_ != nullptr ? feedback_in_->tau[j] : 0.0;
      const bool finite = std::isfinite(tau);
      bad = bad || !finite;
      f.tau[j] = finite ? tau : 0.0;
    }
    f.tick = ctx.tick;
    f.t = ctx.t;
    feedback_.publish();
    if (bad) ++fb_non_finite_;

    // Latest accepted sample, and the failsafe conditions.
    frames_.update();
    const StickFrame& s = frames_.front();
    const std::int64_t now = clock_ns(CLOCK_MONOTONIC);  // after update(): now >= s.arrival_ns
    int reason = 0;
    if (s.n <= activation_n_) {
      reason |= kNoSample;
    } else {
      if (now - s.arrival_ns > timeout_ns_) reason |= kTimeout;
      if (s.n < deadline_mark_.load(std::memory_order_acquire)) reason |= kDeadline;
      if (!alive_.load(std::memory_order_acquire)) reason |= kLiveliness;
      if (s.valid != 1.0) reason |= kSourceInvalid;
    }
    const bool live = reason == 0;
    if (live != was_live_) {
      if (live) ++resumes_;
      else ++entries_;
      EventRow ev;
      ev.kind = live ? omniexec_dds_kEventJoystickResume : omniexec_dds_kEventJoystickFailsafe;
      ev.status = live ? 0 : reason;
      ev.tick = ctx.tick;
      ev.t = ctx.t;
      ev.wall_ns = now;
      if (!events_.push(ev)) events_dropped_.fetch_add(1, std::memory_order_relaxed);
      was_live_ = live;
    }
    write_outputs(s, reason, now);
  }

  /// Non-real-time: the I/O thread writes one "no torque" sample and stops
  /// sending; it keeps reading until the task is destroyed.
  void deactivate() noexcept override {
    active_.store(false, std::memory_order_release);
    if (guard_ > 0) dds_set_guardcondition(guard_, true);
  }

 private:
  static constexpr int kNoSample = omniexec_dds_kFailsafeNoSample;
  static constexpr int kTimeout = omniexec_dds_kFailsafeTimeout;
  static constexpr int kDeadline = omniexec_dds_kFailsafeDeadline;
  static constexpr int kLiveliness = omniexec_dds_kFailsafeLiveliness;
  static constexpr int kSourceInvalid = omniexec_dds_kFailsafeSourceInvalid;

  // --- configure() helpers (non-real-time) ---
  static double positive(const Params& params, const char* name, const char* unit) {
    const double v = params.get_double(name);
    if (!(std::isfinite(v) && v > 0.0))
      throw ConfigError(std::string(name) + " = " + text(v) + " " + unit + " must be finite and > 0");
    return v;
  }
  static double nonneg(const Params& params, const char* name, const char* unit) {
    const double v = params.get_double(name);
    if (!(std::isfinite(v) && v >= 0.0))
      throw ConfigError(std::string(name) + " = " + text(v) + " " + unit + " must be finite and >= 0");
    return v;
  }

  // config > the configuration the domain already runs with in this process
  // (the DDS bridge's, another dds_joystick's) > $CYCLONEDDS_URI > the shipped
  // loopback.xml, as the bridge does. Cyclone reads it once per domain and
  // process (omniexec/dds_domain.hpp): a config other than the one in force
  // would be ignored, so it is refused. Sets CYCLONEDDS_URI when it chooses.
  dds_domain::Selection select_config(const Params& params, const ConfigContext& ctx, std::int64_t domain) {
    namespace fs = std::filesystem;
    const std::string file = params.get_string("config");
    std::string wanted;
    if (!file.empty()) {
      fs::path p(file);
      if (p.is_relative() && !ctx.scenario_file.empty()) p = fs::path(ctx.scenario_file).parent_path() / p;
      std::error_code ec;
      if (!fs::is_regular_file(p, ec))
        throw ConfigError("config = '" + file + "': no such file (" + p.lexically_normal().string() + ")");
      wanted = "file://" + fs::absolute(p, ec).lexically_normal().string();
    }
    std::string fallback;
    std::error_code ec;
    for (const char* def : {OMNIEXEC_DDS_LOOPBACK_XML, OMNIEXEC_DDS_INSTALLED_XML}) {
      if (fallback.empty() && fs::is_regular_file(def, ec)) fallback = std::string("file://") + def;
    }
    dds_domain::Selection sel = dds_domain::select(domain, wanted, fallback);
    if (!sel.conflict.empty()) {
      throw ConfigError("config = '" + file + "' cannot apply: DDS domain " + std::to_string(domain) +
                        " already runs in this process with CYCLONEDDS_URI=" + sel.conflict +
                        " (Cyclone takes one configuration per domain and process): give the same file, or "
                        "another domain");
    }
    if (sel.uri.empty()) {
      throw ConfigError("config: the loopback configuration loopback.xml is not installed (" +
                        std::string(OMNIEXEC_DDS_INSTALLED_XML) + "); give config or CYCLONEDDS_URI");
    }
    uri_ = sel.uri;
    return sel;
  }

  void shutdown() noexcept {
    if (thread_.joinable()) {
      stop_.store(true, std::memory_order_release);
      dds_set_guardcondition(guard_, true);
      thread_.join();
    }
    if (participant_ > 0) {
      if (event_writer_ > 0) dds_wait_for_acks(event_writer_, DDS_MSECS(500));
      dds_delete(participant_);
    }
    participant_ = reader_ = feedback_writer_ = event_writer_ = waitset_ = guard_ = 0;
  }

  // --- real-time side ---
  void write_outputs(const StickFrame& s, int reason, std::int64_t now) noexcept {
    Sticks& out = *sticks_;
    if (reason == 0) {
      for (int j = 0; j < 2; ++j) {
        out.left[j] = s.left[j];
        out.right[j] = s.right[j];
        out.body[j] = s.body[j];
      }
      for (int j = 0; j < 4; ++j) out.rate[j] = s.rate[j];
      out.valid = 1.0;
    } else {
      out = Sticks{};  // failsafe: centred sticks, level body, zero rates, valid = 0
    }
    out_link_lost_->value = reason == 0 ? 0.0 : 1.0;
    out_reason_->value = static_cast<double>(reason);
    out_entries_->value = static_cast<double>(entries_);
    out_resumes_->value = static_cast<double>(resumes_);
    out_ok_->value = since(ok_, base_ok_);
    out_non_finite_->value = since(non_finite_, base_non_finite_);
    out_range_->value = since(out_of_range_, base_range_);
    out_order_->value = since(out_of_order_, base_order_);
    out_stale_->value = since(stale_, base_stale_);
    out_deadline_->value = since(deadline_missed_, base_deadline_);
    out_liveliness_->value = since(liveliness_lost_, base_liveliness_);
    out_writers_->value = static_cast<double>(writers_.load(std::memory_order_relaxed));
    out_age_->value = s.n > activation_n_ ? static_cast<double>(now - s.arrival_ns) * 1e-9 : -1.0;
    out_latency_->value = s.latency;
    out_sent_->value = since(sent_, base_sent_);
    out_fb_non_finite_->value = static_cast<double>(fb_non_finite_);
  }

  static double since(const std::atomic<std::uint64_t>& c, std::uint64_t base) noexcept {
    return static_cast<double>(c.load(std::memory_order_relaxed) - base);
  }

  // --- I/O thread (non-real-time) ---
  void io_loop() noexcept {
    std::int64_t next_send = clock_ns(CLOCK_MONOTONIC);
    bool sent_neutral = true;
    while (!stop_.load(std::memory_order_acquire)) {
      const std::int64_t wait = std::max<std::int64_t>(0, next_send - clock_ns(CLOCK_MONOTONIC));
      dds_attach_t fired[2];
      dds_waitset_wait(waitset_, fired, 2, wait);
      dds_set_guardcondition(guard_, false);
      poll_status();
      take_samples();
      write_events();
      const std::int64_t now = clock_ns(CLOCK_MONOTONIC);
      if (now >= next_send) {
        next_send += send_period_ns_;
        if (next_send <= now) next_send = now + send_period_ns_;  // no catch-up burst
        if (active_.load(std::memory_order_acquire)) {
          feedback_.update();
          const FeedbackFrame& f = feedback_.front();
          write_feedback(f.tau, f.tick, f.t);
          sent_neutral = false;
        } else if (!sent_neutral) {
          const double zero[kStickAxes] = {};
          write_feedback(zero, 0, 0.0);
          sent_neutral = true;
        }
      }
    }
    write_events();
  }

  void write_feedback(const double (&tau)[kStickAxes], std::int64_t tick, double t) noexcept {
    omniexec_dds_HapticFeedback m{};
    m.tick = tick;
    m.t = t;
    for (int j = 0; j < kStickAxes; ++j) m.tau[j] = tau[j];
    m.seq = ++feedback_seq_;
    m.stamp_ns = clock_ns(CLOCK_REALTIME);
    if (dds_write(feedback_writer_, &m) == DDS_RETCODE_OK) sent_.fetch_add(1, std::memory_order_relaxed);
  }

  void write_events() noexcept {
    EventRow ev;
    while (events_.pop(ev)) {
      omniexec_dds_RunEvent m{};
      m.kind = ev.kind;
      m.tick = ev.tick;
      m.t = ev.t;
      m.wall_ns = ev.wall_ns;
      m.status = ev.status;
      dds_write(event_writer_, &m);
      if (ev.kind == omniexec_dds_kEventJoystickFailsafe) {
        std::fprintf(stderr, "dds_joystick: failsafe at t = %.3f s (tick %lld): %s%s%s%s%s\n", ev.t,
                     static_cast<long long>(ev.tick), ev.status & kNoSample ? "no sample yet " : "",
                     ev.status & kTimeout ? "timeout " : "", ev.status & kDeadline ? "deadline missed " : "",
                     ev.status & kLiveliness ? "liveliness lost " : "",
                     ev.status & kSourceInvalid ? "source invalid" : "");
      } else {
        std::fprintf(stderr, "dds_joystick: resumed at t = %.3f s (tick %lld)\n", ev.t,
                     static_cast<long long>(ev.tick));
      }
    }
  }

  void poll_status() noexcept {
    dds_liveliness_changed_status_t lc{};
    if (dds_get_liveliness_changed_status(reader_, &lc) == DDS_RETCODE_OK) {
      const bool alive = lc.alive_count > 0;
      if (was_alive_ && !alive) liveliness_lost_.fetch_add(1, std::memory_order_relaxed);
      was_alive_ = alive;
      alive_.store(alive, std::memory_order_release);
    }
    dds_requested_deadline_missed_status_t dm{};
    if (dds_get_requested_deadline_missed_status(reader_, &dm) == DDS_RETCODE_OK && dm.total_count_change > 0) {
      deadline_missed_.fetch_add(static_cast<std::uint64_t>(dm.total_count_change), std::memory_order_relaxed);
      // A failsafe until a sample newer than the last accepted one arrives.
      deadline_mark_.store(accepted_ + 1, std::memory_order_release);
    }
    dds_requested_incompatible_qos_status_t iq{};
    if (dds_get_requested_incompatible_qos_status(reader_, &iq) == DDS_RETCODE_OK && iq.total_count_change > 0) {
      // A writer that cannot match (e.g. it offers a longer deadline or lease
      // than requested here): never connected, so say why, once per change.
      std::fprintf(stderr,
                   "dds_joystick: a sticks writer offers incompatible QoS (policy id %u: %s); it is ignored\n",
                   iq.last_policy_id,
                   iq.last_policy_id == DDS_DEADLINE_QOS_POLICY_ID       ? "deadline longer than requested"
                   : iq.last_policy_id == DDS_LIVELINESS_QOS_POLICY_ID   ? "liveliness kind or lease weaker than requested"
                   : iq.last_policy_id == DDS_RELIABILITY_QOS_POLICY_ID  ? "best-effort, reliable requested"
                                                                         : "see the DDS QoS policy ids");
    }
    dds_subscription_matched_status_t sm{};
    if (dds_get_subscription_matched_status(reader_, &sm) == DDS_RETCODE_OK) {
      writers_.store(sm.current_count, std::memory_order_relaxed);
    }
  }

  void take_samples() noexcept {
    omniexec_dds_Sticks buf[kTakeBatch];
    void* ptrs[kTakeBatch];
    dds_sample_info_t info[kTakeBatch];
    for (int i = 0; i < kTakeBatch; ++i) ptrs[i] = &buf[i];
    for (;;) {
      const dds_return_t n = dds_take(reader_, ptrs, info, kTakeBatch, kTakeBatch);
      if (n <= 0) return;
      const std::int64_t arrival = clock_ns(CLOCK_MONOTONIC);
      const std::int64_t wall = clock_ns(CLOCK_REALTIME);
      for (int i = 0; i < n; ++i) {
        if (!info[i].valid_data) continue;  // an unregister/dispose notification
        accept(buf[i], info[i], arrival, wall);
      }
    }
  }

  void accept(const omniexec_dds_Sticks& s, const dds_sample_info_t& info, std::int64_t arrival,
              std::int64_t wall) noexcept {
    namespace dj = dds_joystick;
    const dj::SampleLimits limits{stick_limit_, body_limit_, rate_limit_, max_age_ns_};
    switch (dj::check_sample(s, info.publication_handle, dj::SampleOrder{last_writer_, last_seq_}, limits, wall)) {
      case dj::SampleVerdict::kNonFinite: non_finite_.fetch_add(1, std::memory_order_relaxed); return;
      case dj::SampleVerdict::kOutOfRange: out_of_range_.fetch_add(1, std::memory_order_relaxed); return;
      case dj::SampleVerdict::kOutOfOrder: out_of_order_.fetch_add(1, std::memory_order_relaxed); return;
      case dj::SampleVerdict::kStale: stale_.fetch_add(1, std::memory_order_relaxed); return;
      case dj::SampleVerdict::kAccept: break;
    }
    const double age = dj::sample_latency(s, wall);
    last_writer_ = info.publication_handle;
    last_seq_ = s.seq;
    StickFrame& f = frames_.back();
    for (int j = 0; j < 2; ++j) {
      f.left[j] = s.left[j];
      f.right[j] = s.right[j];
      f.body[j] = s.body[j];
    }
    for (int j = 0; j < 4; ++j) f.rate[j] = s.rate[j];
    f.valid = s.valid;
    f.arrival_ns = arrival;
    f.n = ++accepted_;
    f.latency = age;
    // A sample comes from a live writer, whatever the status says yet.
    if (!was_alive_) {
      was_alive_ = true;
      alive_.store(true, std::memory_order_release);
    }
    frames_.publish();
    ok_.fetch_add(1, std::memory_order_relaxed);
  }

  // Parameters (written in configure(), before the thread starts).
  std::int64_t timeout_ns_ = 100'000'000;
  std::int64_t max_age_ns_ = 0;
  std::int64_t send_period_ns_ = 10'000'000;
  double stick_limit_ = kDefaultStickLimit;
  double body_limit_ = kDefaultBodyLimit;
  double rate_limit_ = kDefaultRateLimit;
  std::string uri_;

  // Ports.
  const HapticFeedback* feedback_in_ = nullptr;
  Sticks* sticks_ = nullptr;
  Scalar *out_link_lost_ = nullptr, *out_reason_ = nullptr, *out_entries_ = nullptr, *out_resumes_ = nullptr,
         *out_ok_ = nullptr, *out_non_finite_ = nullptr, *out_range_ = nullptr, *out_order_ = nullptr,
         *out_stale_ = nullptr, *out_deadline_ = nullptr, *out_liveliness_ = nullptr, *out_writers_ = nullptr,
         *out_age_ = nullptr, *out_latency_ = nullptr, *out_sent_ = nullptr, *out_fb_non_finite_ = nullptr;

  // DDS entities (I/O thread after configure()).
  dds_entity_t participant_ = 0, reader_ = 0, feedback_writer_ = 0, event_writer_ = 0, waitset_ = 0, guard_ = 0;

  // Hand-over between the threads.
  realtime::TripleBuffer<StickFrame> frames_;       // I/O thread -> step()
  realtime::TripleBuffer<FeedbackFrame> feedback_;  // step() -> I/O thread
  realtime::SpscRing<EventRow, 64> events_;         // step() -> I/O thread
  alignas(64) std::atomic<std::uint64_t> ok_{0};
  std::atomic<std::uint64_t> non_finite_{0}, out_of_range_{0}, out_of_order_{0}, stale_{0};
  std::atomic<std::uint64_t> deadline_missed_{0}, liveliness_lost_{0}, sent_{0}, events_dropped_{0};
  std::atomic<std::uint64_t> deadline_mark_{0};  // accepted count + 1 at the last deadline miss
  std::atomic<std::uint32_t> writers_{0};
  std::atomic<bool> alive_{false};
  std::atomic<bool> active_{false};
  std::atomic<bool> stop_{false};
  std::thread thread_;

  // step() side.
  std::uint64_t base_ok_ = 0, base_non_finite_ = 0, base_range_ = 0, base_order_ = 0, base_stale_ = 0,
                base_deadline_ = 0, base_liveliness_ = 0, base_sent_ = 0;
  std::uint64_t activation_n_ = 0;
  std::uint64_t entries_ = 0, resumes_ = 0, fb_non_finite_ = 0;
  bool was_live_ = false;

  // I/O thread side.
  alignas(64) std::uint64_t accepted_ = 0;
  dds_instance_handle_t last_writer_ = 0;
  std::uint64_t last_seq_ = 0;
  std::uint64_t feedback_seq_ = 0;
  bool was_alive_ = false;
};

}  // namespace
}  // namespace omniexec::plugins

OMNIEXEC_REGISTER_TASK(omniexec::plugins::DdsJoystick, "dds_joystick", "driver", "1.0.0")
