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
//   paired  = no other executive on this vehicle id started before this one
//             (omniexec/dds_pairing.hpp), and the sample's writer is the joystick of
//             the last accepted sample, or that one is gone (unmatched, liveliness
//             lost) or has been silent for failsafe_timeout (else the sample is not
//             taken: samples_unpaired)
//   live    = an accepted sample, now - t_arrival <= failsafe_timeout, no deadline
//             missed since it, a live writer (liveliness), its valid = 1, and no other
//             executive owns this vehicle id's joystick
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
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "omniexec/format.hpp"
#include "omniexec/dds_domain.hpp"
#include "omniexec/paths.hpp"
#include "omniexec/dds_pairing.hpp"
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

using omniexec::format_double;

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
             "else the shipped core/dds/loopback.xml (sends on lo only; receive ports on 0.0.0.0: docs/dds.md)");
    spec.param_string("vehicle_id", "")
        .doc("the vehicle this joystick link belongs to (omniexec-joystick's --vehicle-id): topics "
             "omniexec/<id>/joystick/sticks, .../feedback, omniexec/<id>/events; empty: omniexec/joystick/..., "
             "omniexec/events. 1 to 32 letters, digits or '_'");
    spec.param_string("sticks_topic", "")
        .doc("topic of the sticks (type Sticks); empty: omniexec/[<vehicle_id>/]joystick/sticks");
    spec.param_string("feedback_topic", "")
        .doc("topic of the feedback torques written back (type HapticFeedback); empty: "
             "omniexec/[<vehicle_id>/]joystick/feedback");
    spec.param_double("pairing_wait", 0.25).unit("s").range(0.0, 10.0)
        .doc("configure() waits this long for discovery to show an executive that already flies this "
             "vehicle id's joystick (then this one holds), before the first step");
    spec.param_double("failsafe_timeout", 0.1).unit("s").range(0.001, 10.0)
        .doc("no valid sample accepted for longer than this: failsafe (sticks.valid = 0)");
    spec.param_double("deadline", 0.1).unit("s").range(0.001, 10.0)
        .doc("requested DDS deadline of the sticks reader; a miss is a failsafe until the next sample "
             "(the writer must offer a deadline no longer than this)");
    spec.param_string("liveliness", "automatic").one_of({"automatic", "manual_by_participant"})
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
    spec.output<Scalar>("other_executives",
                        "other executives on this vehicle id's joystick topics now (seen in discovery)");
    spec.output<Scalar>("samples_unpaired",
                        "samples not taken: from a joystick other than the paired one, or while another "
                        "executive owns this vehicle id's joystick");
  }

  DdsJoystick() = default;
  DdsJoystick(const DdsJoystick&) = delete;
  DdsJoystick& operator=(const DdsJoystick&) = delete;
  ~DdsJoystick() override { shutdown(); }

  /// Non-real-time: validates the parameters, creates the DDS entities,
  /// starts the I/O thread. Throws ConfigError with the offending values.
  void configure(const Params& params, const Ports& ports, const ConfigContext& ctx) override {
    shutdown();
    // Each value meets its declaration (ranges, choices): nothing to check again.
    const std::int64_t domain = params.get_int("domain");
    timeout_ns_ = std::llround(params.get_double("failsafe_timeout") * 1e9);
    const double deadline = params.get_double("deadline");
    const double lease = params.get_double("lease");
    const dds_liveliness_kind_t kind =
        params.get_choice("liveliness") == 0 ? DDS_LIVELINESS_AUTOMATIC : DDS_LIVELINESS_MANUAL_BY_PARTICIPANT;
    stick_limit_ = params.get_double("stick_limit");
    body_limit_ = params.get_double("body_limit");
    rate_limit_ = params.get_double("rate_limit");
    max_age_ns_ = std::llround(params.get_double("max_age") * 1e9);
    const double fb_rate = params.get_double("feedback_rate");
    send_period_ns_ = std::llround(1e9 / fb_rate);
    vehicle_ = params.get_string("vehicle_id");
    if (!dds_pairing::valid_vehicle_id(vehicle_))
      throw ConfigError("vehicle_id = '" + vehicle_ + "' is not a vehicle id: " + dds_pairing::kVehicleIdRule);
    const std::string sticks_topic = params.get_string("sticks_topic").empty() ? dds_pairing::sticks_topic(vehicle_)
                                                                              : params.get_string("sticks_topic");
    const std::string feedback_topic = params.get_string("feedback_topic").empty()
                                           ? dds_pairing::feedback_topic(vehicle_)
                                           : params.get_string("feedback_topic");
    const double pairing_wait = params.get_double("pairing_wait");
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
    out_others_ = &ports.output<Scalar>("other_executives");
    out_unpaired_ = &ports.output<Scalar>("samples_unpaired");

    const dds_domain::Selection sel = select_config(params, ctx, domain);
    participant_ = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
    if (participant_ < 0) {
      const std::string why = dds_strretcode(participant_);
      participant_ = 0;
      throw ConfigError("cannot create a DDS participant on domain " + std::to_string(domain) +
                        " (CYCLONEDDS_URI=" + uri_ + "): " + why);
    }
    dds_domain::record(domain, sel);
    dds_pairing::record_vehicle(domain, vehicle_);
    self_ = dds_pairing::self(dds_pairing::kRoleExecutive, vehicle_, dds_pairing::realtime_now_ns());
    sticks_topic_ = sticks_topic;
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
    dds_pairing::set_identity(rq, self_);  // who reads: for omniexec-joystick's pairing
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
    dds_pairing::set_identity(fq, self_);
    feedback_writer_ = check(dds_create_writer(participant_, ft, fq, nullptr), "writer " + feedback_topic);
    dds_delete_qos(fq);
    // Other executives on this vehicle id: the writers of the same feedback
    // topic in other participants, with their identities (owner rule:
    // omniexec/dds_pairing.hpp). Their samples are never read.
    dds_qos_t* oq = dds_create_qos();
    dds_qset_reliability(oq, DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_history(oq, DDS_HISTORY_KEEP_LAST, 1);
    dds_qset_ignorelocal(oq, DDS_IGNORELOCAL_PARTICIPANT);
    rivals_ = check(dds_create_reader(participant_, ft, oq, nullptr), "reader " + feedback_topic);
    dds_delete_qos(oq);
    dds_set_status_mask(rivals_, DDS_SUBSCRIPTION_MATCHED_STATUS);
    // Failsafe events: the run-events topic with the bridge's QoS (reliable,
    // transient-local, keep-last 16).
    const std::string events_topic = dds_pairing::events_topic(vehicle_);
    const dds_entity_t et = check(
        dds_create_topic(participant_, &omniexec_dds_RunEvent_desc, events_topic.c_str(), nullptr, nullptr),
        "topic " + events_topic);
    dds_qos_t* eq = dds_create_qos();
    dds_qset_reliability(eq, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_history(eq, DDS_HISTORY_KEEP_LAST, 16);
    dds_qset_durability(eq, DDS_DURABILITY_TRANSIENT_LOCAL);
    event_writer_ = check(dds_create_writer(participant_, et, eq, nullptr), "writer " + events_topic);
    dds_delete_qos(eq);

    waitset_ = check(dds_create_waitset(participant_), "waitset");
    guard_ = check(dds_create_guardcondition(participant_), "guard condition");
    dds_waitset_attach(waitset_, reader_, reader_);
    dds_waitset_attach(waitset_, rivals_, rivals_);
    dds_waitset_attach(waitset_, guard_, guard_);
    stop_.store(false, std::memory_order_relaxed);
    owner_.store(true, std::memory_order_relaxed);
    thread_ = std::thread([this] { io_loop(); });
    // Discovery of an executive that already flies this vehicle id (the I/O
    // thread sees its feedback writer): before the first step, so that this
    // one never flies a joystick that another executive owns.
    if (pairing_wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(pairing_wait));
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
    base_unpaired_ = unpaired_.load();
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
    if (!owner_.load(std::memory_order_acquire)) reason |= kNotOwner;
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
  static constexpr int kNotOwner = omniexec_dds_kFailsafeNotOwner;

  // --- configure() helpers (non-real-time) ---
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
    // The shipped loopback.xml, beside the libomniexec in use (build or install tree).
    const std::string shipped = omniexec::default_dds_config();
    const std::string fallback = shipped.empty() ? std::string() : "file://" + shipped;
    dds_domain::Selection sel = dds_domain::select(domain, wanted, fallback);
    if (!sel.conflict.empty()) {
      throw ConfigError("config = '" + file + "' cannot apply: DDS domain " + std::to_string(domain) +
                        " already runs in this process with CYCLONEDDS_URI=" + sel.conflict +
                        " (Cyclone takes one configuration per domain and process): give the same file, or "
                        "another domain");
    }
    if (sel.uri.empty()) {
      throw ConfigError("config: the loopback configuration is not installed (no share/omniexec/dds/loopback.xml "
                        "beside libomniexec); give config or CYCLONEDDS_URI");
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
    participant_ = reader_ = feedback_writer_ = event_writer_ = waitset_ = guard_ = rivals_ = 0;
    rivals_seen_.clear();
    others_reported_n_ = 0;
    other_executives_.store(0, std::memory_order_relaxed);
    owner_.store(true, std::memory_order_relaxed);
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
    out_others_->value = static_cast<double>(other_executives_.load(std::memory_order_relaxed));
    out_unpaired_->value = since(unpaired_, base_unpaired_);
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
      dds_attach_t fired[3];
      dds_waitset_wait(waitset_, fired, 3, wait);
      dds_set_guardcondition(guard_, false);
      poll_status();
      take_samples();
      write_events();
      const std::int64_t now = clock_ns(CLOCK_MONOTONIC);
      if (now >= next_send) {
        next_send += send_period_ns_;
        if (next_send <= now) next_send = now + send_period_ns_;  // no catch-up burst
        if (active_.load(std::memory_order_acquire) && owner_.load(std::memory_order_relaxed)) {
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
      // The paired joystick lost its liveliness (or none is left): another may pair.
      if (!alive || (lc.not_alive_count_change > 0 && lc.last_publication_handle == last_writer_)) release_pairing();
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
      // Any change of the matched writers (a writer gone and another come
      // between two polls leaves current_count_change at 0, but counts in
      // total_count_change): is the paired joystick's writer still there?
      if ((sm.current_count_change != 0 || sm.total_count_change != 0) && last_writer_ != 0) {
        // The paired joystick's writer is gone (a joystick process that exits): another may pair.
        dds_instance_handle_t hs[16];
        const dds_return_t n = dds_get_matched_publications(reader_, hs, 16);
        bool present = false;
        for (dds_return_t i = 0; i < n && i < 16; ++i) present = present || hs[i] == last_writer_;
        if (!present && n <= 16) {
          release_pairing();
          gone_writer_ = last_writer_;  // its samples still queued must not pair it again
        }
      }
    }
    dds_subscription_matched_status_t rm{};
    if (dds_get_subscription_matched_status(rivals_, &rm) == DDS_RETCODE_OK && (rm.total_count_change > 0 ||
                                                                                rm.current_count_change != 0)) {
      update_rivals();
    }
  }

  // I/O thread: the other executives on this vehicle id (the writers of the
  // feedback topic in other participants that carry an omniexec identity),
  // whether one of them owns the joystick (started first), and what changed,
  // on stderr.
  void update_rivals() noexcept {
    try {
      dds_instance_handle_t handles[16];
      const dds_return_t n = dds_get_matched_publications(rivals_, handles, 16);
      std::vector<dds_pairing::Peer> now;
      for (dds_return_t i = 0; i < n && i < 16; ++i) {
        dds_pairing::Peer p;
        if (dds_pairing::matched_peer(rivals_, handles[i], false, p) && p.role == dds_pairing::kRoleExecutive &&
            dds_pairing::identity(p) != dds_pairing::identity(self_)) {
          now.push_back(p);
        }
      }
      const dds_pairing::Peer* first = nullptr;
      for (const auto& p : now) {
        if (dds_pairing::earlier(p, self_) && (first == nullptr || dds_pairing::earlier(p, *first))) first = &p;
      }
      const bool owner = first == nullptr;
      const std::string who = "dds_joystick: " + dds_pairing::vehicle_text(vehicle_) + " (" + sticks_topic_ + "): ";
      for (const auto& p : now) {
        bool known = false;
        for (const auto& q : rivals_seen_) known = known || dds_pairing::identity(q) == dds_pairing::identity(p);
        if (known) continue;
        const double dt = static_cast<double>(p.since_ns - self_.since_ns) * 1e-9;
        if (dds_pairing::earlier(p, self_)) {
          std::fprintf(stderr,
                       "%sanother executive already reads this joystick: omniexec %s, started %.3f s before this "
                       "one; it keeps the joystick, this executive holds in failsafe (reason 32) while it is there\n",
                       who.c_str(), dds_pairing::describe(p).c_str(), -dt);
        } else {
          std::fprintf(stderr,
                       "%sa second executive reads this joystick: omniexec %s, started %.3f s after this one; it "
                       "holds in failsafe, this executive keeps the joystick\n",
                       who.c_str(), dds_pairing::describe(p).c_str(), dt);
        }
      }
      for (const auto& q : rivals_seen_) {
        bool still = false;
        for (const auto& p : now) still = still || dds_pairing::identity(q) == dds_pairing::identity(p);
        if (!still) {
          std::fprintf(stderr, "%sthe other executive (omniexec %s) is gone%s\n", who.c_str(),
                       dds_pairing::describe(q).c_str(),
                       owner && !owner_.load(std::memory_order_relaxed) ? "; this executive takes the joystick" : "");
        }
      }
      rivals_seen_ = std::move(now);
      other_executives_.store(static_cast<std::uint32_t>(rivals_seen_.size()), std::memory_order_relaxed);
      owner_.store(owner, std::memory_order_release);
    } catch (...) {
      // (allocation failure on the I/O thread: keep the last view)
    }
  }

  // I/O thread: the next accepted sample, from any joystick, pairs.
  void release_pairing() noexcept { paired_arrival_ns_ = std::numeric_limits<std::int64_t>::min() / 2; }

  // I/O thread: a sticks sample of writer `writer` that is not this
  // executive's to fly (another executive owns the joystick, or it comes from
  // a joystick other than the paired one while that one is live): counted,
  // and a new such joystick reported once.
  void unpaired(dds_instance_handle_t writer) noexcept {
    unpaired_.fetch_add(1, std::memory_order_relaxed);
    if (!owner_.load(std::memory_order_relaxed) || writer == last_writer_) return;
    for (std::size_t i = 0; i < others_reported_n_; ++i)
      if (others_reported_[i] == writer) return;
    if (others_reported_n_ < others_reported_.size()) others_reported_[others_reported_n_++] = writer;
    dds_pairing::Peer other, paired;
    const bool o = dds_pairing::matched_peer(reader_, writer, false, other);
    const bool p = dds_pairing::matched_peer(reader_, last_writer_, false, paired);
    std::fprintf(stderr,
                 "dds_joystick: %s (%s): a second joystick writes the sticks (%s); its samples are not taken "
                 "(samples_unpaired) while the paired joystick (%s) is live\n",
                 dds_pairing::vehicle_text(vehicle_).c_str(), sticks_topic_.c_str(),
                 o ? ("omniexec-joystick " + dds_pairing::describe(other)).c_str() : "a writer without an omniexec identity",
                 p ? ("omniexec-joystick " + dds_pairing::describe(paired)).c_str() : "a writer without an omniexec identity");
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
        // Pairing: only this executive's joystick flies it: none while another
        // executive owns this vehicle id's joystick, and only the joystick of
        // the last accepted sample until it is gone or has been silent for
        // failsafe_timeout (release_pairing()).
        const dds_instance_handle_t w = info[i].publication_handle;
        if (w == gone_writer_) {  // a writer that is gone: not taken, not paired again
          unpaired_.fetch_add(1, std::memory_order_relaxed);
          continue;
        }
        if (!owner_.load(std::memory_order_relaxed) ||
            (last_writer_ != 0 && w != last_writer_ && arrival - paired_arrival_ns_ <= timeout_ns_)) {
          unpaired(w);
          continue;
        }
        const std::uint64_t before = ok_.load(std::memory_order_relaxed);
        accept(buf[i], info[i], arrival, wall);
        if (ok_.load(std::memory_order_relaxed) != before) paired_arrival_ns_ = arrival;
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
  std::string vehicle_;       // vehicle_id
  std::string sticks_topic_;
  dds_pairing::Peer self_;    // this executive's identity (USER_DATA)

  // Ports.
  const HapticFeedback* feedback_in_ = nullptr;
  Sticks* sticks_ = nullptr;
  Scalar *out_link_lost_ = nullptr, *out_reason_ = nullptr, *out_entries_ = nullptr, *out_resumes_ = nullptr,
         *out_ok_ = nullptr, *out_non_finite_ = nullptr, *out_range_ = nullptr, *out_order_ = nullptr,
         *out_stale_ = nullptr, *out_deadline_ = nullptr, *out_liveliness_ = nullptr, *out_writers_ = nullptr,
         *out_age_ = nullptr, *out_latency_ = nullptr, *out_sent_ = nullptr, *out_fb_non_finite_ = nullptr,
         *out_others_ = nullptr, *out_unpaired_ = nullptr;

  // DDS entities (I/O thread after configure()).
  dds_entity_t participant_ = 0, reader_ = 0, feedback_writer_ = 0, event_writer_ = 0, waitset_ = 0, guard_ = 0,
               rivals_ = 0;

  // Hand-over between the threads.
  realtime::TripleBuffer<StickFrame> frames_;       // I/O thread -> step()
  realtime::TripleBuffer<FeedbackFrame> feedback_;  // step() -> I/O thread
  realtime::SpscRing<EventRow, 64> events_;         // step() -> I/O thread
  alignas(64) std::atomic<std::uint64_t> ok_{0};
  std::atomic<std::uint64_t> non_finite_{0}, out_of_range_{0}, out_of_order_{0}, stale_{0};
  std::atomic<std::uint64_t> deadline_missed_{0}, liveliness_lost_{0}, sent_{0}, events_dropped_{0};
  std::atomic<std::uint64_t> deadline_mark_{0};  // accepted count + 1 at the last deadline miss
  std::atomic<std::uint32_t> writers_{0};
  std::atomic<std::uint32_t> other_executives_{0};
  std::atomic<bool> owner_{true};  // no other executive on this vehicle id started first
  std::atomic<std::uint64_t> unpaired_{0};
  std::atomic<bool> alive_{false};
  std::atomic<bool> active_{false};
  std::atomic<bool> stop_{false};
  std::thread thread_;

  // step() side.
  std::uint64_t base_ok_ = 0, base_non_finite_ = 0, base_range_ = 0, base_order_ = 0, base_stale_ = 0,
                base_deadline_ = 0, base_liveliness_ = 0, base_sent_ = 0, base_unpaired_ = 0;
  std::uint64_t activation_n_ = 0;
  std::uint64_t entries_ = 0, resumes_ = 0, fb_non_finite_ = 0;
  bool was_live_ = false;

  // I/O thread side.
  alignas(64) std::uint64_t accepted_ = 0;
  dds_instance_handle_t last_writer_ = 0;
  std::uint64_t last_seq_ = 0;
  std::uint64_t feedback_seq_ = 0;
  bool was_alive_ = false;
  dds_instance_handle_t gone_writer_ = 0;          // the paired writer seen gone (its late samples are dropped)
  std::int64_t paired_arrival_ns_ = 0;             // the last accepted sample's arrival (of last_writer_)
  std::vector<dds_pairing::Peer> rivals_seen_;     // other executives on this vehicle id, last view
  std::array<dds_instance_handle_t, 16> others_reported_{};  // second joysticks already reported
  std::size_t others_reported_n_ = 0;
};

}  // namespace
}  // namespace omniexec::plugins

OMNIEXEC_REGISTER_TASK(omniexec::plugins::DdsJoystick, "dds_joystick", "driver", "1.0.0")
