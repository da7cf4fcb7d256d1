// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// omniexec-joystick: the haptic joystick as its own process on Cyclone DDS.
// It hosts one joystick source plugin through the plugin SDK's harness (the
// real loader, the real parameter validation): `finger` (the simulated
// operator on the simulated stick model, plugins/operator/finger) or
// `serial_joystick` (the real Haptic-OmniQuad device on its serial link,
// plugins/driver/serial_joystick). At a fixed rate, paced on CLOCK_MONOTONIC
// with absolute sleeps, it
//   1. takes the feedback torques that the executive's dds_joystick task
//      writes (topic omniexec/joystick/feedback), checks them (finite, seq
//      increasing per writer), clips them to --torque-limit and, when none
//      arrived for --feedback-timeout, uses zero torque;
//   2. hands them to the source's haptic_feedback input and steps it (the
//      device plugin writes them to the device; the finger plugin applies
//      them to its stick model);
//   3. publishes the source's sticks (topic omniexec/joystick/sticks) with a
//      sequence number and a CLOCK_REALTIME source timestamp.
// SIGINT and SIGTERM end it cleanly (the writer is deleted: the executive
// sees the joystick go and enters its failsafe). docs/dds.md shows the
// two-process set-up.
#include <dds/dds.h>
#include <signal.h>
#include <time.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "dds_bridge.hpp"
#include "omniexec/paths.hpp"  // default_dds_config()
#include "omniexec/dds_pairing.hpp"
#include "omniexec/plugin_harness.hpp"
#include "omniexec_signals.h"

namespace {

std::atomic<int> g_signal{0};

extern "C" void on_signal(int sig) { g_signal.store(sig); }

std::int64_t clock_ns(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

dds_duration_t to_duration(double s) { return static_cast<dds_duration_t>(std::llround(s * 1e9)); }

struct Options {
  std::string source = "finger";
  std::string device;
  std::string params = "{}";
  std::string params_file;
  double rate = 100.0;
  double duration = 0.0;
  int domain = 0;
  std::string config;
  std::string vehicle_id;       // "": omniexec/joystick/...
  std::string sticks_topic;     // "": omniexec/[<vehicle_id>/]joystick/sticks
  std::string feedback_topic;   // "": omniexec/[<vehicle_id>/]joystick/feedback
  double deadline = 0.05;
  std::string liveliness = "automatic";
  double lease = 0.1;
  double feedback_timeout = 0.2;
  double torque_limit = 0.441;
  double wait_for_reader = 0.0;
  bool quiet = false;
};

int fail(const std::string& msg) {
  std::fprintf(stderr, "omniexec-joystick: %s\n", msg.c_str());
  return 2;
}

namespace pairing = omniexec::dds_pairing;

// Which executive this joystick flies (omniexec/dds_pairing.hpp): of the
// executives whose dds_joystick task reads these sticks (the sticks writer's
// matched readers with an omniexec identity), the one that started first;
// its feedback writer (same participant) is the only one whose torques are
// taken. Readers without an identity (omniexec-monitor, a user's program)
// are not executives. With no identified executive, feedback from any
// writer is taken (a plain C-API program may play the executive). Also
// watches for a second joystick on the same sticks topic. Everything here
// runs in the joystick's loop, only when a matched status changed.
class Pairing {
 public:
  Pairing(dds_entity_t sticks_writer, dds_entity_t feedback_reader, dds_entity_t other_joysticks,
          std::string vehicle_id, const pairing::Peer& self)
      : writer_(sticks_writer), reader_(feedback_reader), others_(other_joysticks), vehicle_(std::move(vehicle_id)),
        self_(self) {}

  /// Re-reads discovery when a matched status changed; prints what changed.
  void update() {
    dds_publication_matched_status_t pm{};
    dds_subscription_matched_status_t fm{}, om{};
    const bool a = dds_get_publication_matched_status(writer_, &pm) == DDS_RETCODE_OK &&
                   (pm.total_count_change > 0 || pm.current_count_change != 0);
    const bool b = dds_get_subscription_matched_status(reader_, &fm) == DDS_RETCODE_OK &&
                   (fm.total_count_change > 0 || fm.current_count_change != 0);
    const bool c = dds_get_subscription_matched_status(others_, &om) == DDS_RETCODE_OK &&
                   (om.total_count_change > 0 || om.current_count_change != 0);
    if (a || b) update_executives();
    if (c) update_joysticks();
  }

  /// Feedback from writer `h` may be taken.
  bool from_owner(dds_instance_handle_t h) const { return !have_owner_ || (owner_fb_ != 0 && h == owner_fb_); }
  std::size_t max_executives() const { return max_executives_; }

 private:
  std::string who() const { return "omniexec-joystick: " + pairing::vehicle_text(vehicle_) + ": "; }

  void update_executives() {
    struct Exec {
      pairing::Peer peer;
      dds_guid_t participant;
    };
    std::vector<Exec> now;
    dds_instance_handle_t hs[16];
    const dds_return_t n = dds_get_matched_subscriptions(writer_, hs, 16);
    for (dds_return_t i = 0; i < n && i < 16; ++i) {
      Exec e{};
      if (pairing::matched_peer(writer_, hs[i], true, e.peer, &e.participant) &&
          e.peer.role == pairing::kRoleExecutive)
        now.push_back(e);
    }
    std::sort(now.begin(), now.end(), [](const Exec& x, const Exec& y) { return pairing::earlier(x.peer, y.peer); });
    max_executives_ = std::max(max_executives_, now.size());
    // The owner's feedback writer: the matched feedback publication of its participant.
    owner_fb_ = 0;
    have_owner_ = !now.empty();
    if (have_owner_) {
      const dds_return_t m = dds_get_matched_publications(reader_, hs, 16);
      for (dds_return_t i = 0; i < m && i < 16; ++i) {
        pairing::Peer p;
        dds_guid_t g{};
        if (pairing::matched_peer(reader_, hs[i], false, p, &g) && pairing::same_guid(g, now[0].participant))
          owner_fb_ = hs[i];
      }
    }
    std::string ids;
    for (const auto& e : now) ids += pairing::identity(e.peer) + "\n";
    if (ids == last_ids_) return;
    last_ids_ = ids;
    const std::string owner = now.empty() ? std::string() : pairing::identity(now[0].peer);
    if (!owner_id_.empty() && owner != owner_id_) {
      std::fprintf(stderr, "%sthe executive that flew it (%s) is gone; %s\n", who().c_str(), owner_desc_.c_str(),
                   now.empty() ? "no executive reads these sticks now"
                               : ("now flying " + pairing::describe(now[0].peer)).c_str());
    }
    owner_id_ = owner;
    owner_desc_ = now.empty() ? std::string() : pairing::describe(now[0].peer);
    if (now.size() > 1) {
      std::string list;
      for (std::size_t i = 0; i < now.size(); ++i) {
        list += (i ? ", " : "") + pairing::describe(now[i].peer) +
                (i == 0 ? " (flies it: it started first)" : " (holds in failsafe)");
      }
      std::fprintf(stderr, "%s%zu executives read these sticks: %s; feedback is taken from %s only\n", who().c_str(),
                   now.size(), list.c_str(), owner_desc_.c_str());
    }
  }

  void update_joysticks() {
    dds_instance_handle_t hs[16];
    const dds_return_t n = dds_get_matched_publications(others_, hs, 16);
    std::vector<std::string> now;
    for (dds_return_t i = 0; i < n && i < 16; ++i) {
      pairing::Peer p;
      if (pairing::matched_peer(others_, hs[i], false, p) && p.role == pairing::kRoleJoystick &&
          pairing::identity(p) != pairing::identity(self_)) {
        now.push_back(pairing::identity(p));
        if (std::find(joysticks_.begin(), joysticks_.end(), now.back()) == joysticks_.end()) {
          std::fprintf(stderr,
                       "%sanother joystick writes these sticks too (omniexec-joystick %s): an executive flies from "
                       "one joystick only and does not take the other's samples; stop one of them\n",
                       who().c_str(), pairing::describe(p).c_str());
        }
      }
    }
    joysticks_ = std::move(now);
  }

  dds_entity_t writer_, reader_, others_;
  std::string vehicle_;
  pairing::Peer self_;
  bool have_owner_ = false;
  dds_instance_handle_t owner_fb_ = 0;
  std::string owner_id_, owner_desc_, last_ids_;
  std::size_t max_executives_ = 0;
  std::vector<std::string> joysticks_;
};

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{
      "omniexec-joystick: the haptic joystick as its own process on Cyclone DDS. Publishes the sticks of "
      "a simulated operator (--source finger) or of the real device (--device PATH) at a fixed rate on "
      "omniexec/[<vehicle id>/]joystick/sticks and applies the feedback torques received on "
      "omniexec/[<vehicle id>/]joystick/feedback. The executive reads them with the dds_joystick task "
      "(scenarios/remote_joystick.yaml) of the same vehicle id; of several executives on one id the one that "
      "started first flies (the others hold), and only its torques are applied. With the default "
      "configuration (core/dds/loopback.xml) it sends only on the loopback interface, but Cyclone DDS 0.10 "
      "binds its two receive ports (7410 + 250 domain + 2 i and one more, UDP) to 0.0.0.0, so they accept "
      "packets from any interface: firewall them on a networked host (docs/dds.md). --config or "
      "CYCLONEDDS_URI names a network configuration."};
  app.add_option("--source", o.source, "joystick source plugin: finger (simulated operator) or serial_joystick")
      ->check(CLI::IsMember({"finger", "serial_joystick"}))
      ->capture_default_str();
  app.add_option("--device", o.device, "serial device of the real joystick (implies --source serial_joystick)");
  app.add_option("--params", o.params,
                 "the source plugin's parameters, a YAML map, e.g. \"{profile_ry: step, amplitude: [0, 0, 0, 0.1, "
                 "0, 0], start: [0, 0, 0, 1, 0, 0], duration: [0, 0, 0, 5, 0, 0]}\" (see its README)")
      ->capture_default_str();
  app.add_option("--params-file", o.params_file, "the same from a YAML file holding one map")
      ->check(CLI::ExistingFile);
  app.add_option("--rate", o.rate, "publish (and step) rate, Hz")->check(CLI::Range(1.0, 1000.0))->capture_default_str();
  app.add_option("--duration", o.duration, "s to run; 0 = until SIGINT/SIGTERM")
      ->check(CLI::Range(0.0, 1e9))
      ->capture_default_str();
  app.add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 230))->capture_default_str();
  app.add_option("--config", o.config, "Cyclone DDS XML file (else $CYCLONEDDS_URI, else core/dds/loopback.xml)")
      ->check(CLI::ExistingFile);
  app.add_option("--vehicle-id", o.vehicle_id,
                 "the vehicle to fly (the dds_joystick task's vehicle_id): topics omniexec/<id>/joystick/...; "
                 "empty: omniexec/joystick/...")
      ->check([](const std::string& v) {
        return pairing::valid_vehicle_id(v) ? std::string() : std::string("not a vehicle id: ") + pairing::kVehicleIdRule;
      });
  app.add_option("--sticks-topic", o.sticks_topic,
                 "topic of the sticks written (default omniexec/[<vehicle id>/]joystick/sticks)");
  app.add_option("--feedback-topic", o.feedback_topic,
                 "topic of the feedback torques read (default omniexec/[<vehicle id>/]joystick/feedback)");
  app.add_option("--deadline", o.deadline,
                 "offered DDS deadline of the sticks writer, s (no longer than the reader's requested deadline)")
      ->check(CLI::Range(0.001, 10.0))
      ->capture_default_str();
  app.add_option("--liveliness", o.liveliness, "offered DDS liveliness kind")
      ->check(CLI::IsMember({"automatic", "manual_by_participant"}))
      ->capture_default_str();
  app.add_option("--lease", o.lease, "offered liveliness lease duration, s (no longer than the reader's)")
      ->check(CLI::Range(0.001, 3600.0))
      ->capture_default_str();
  app.add_option("--feedback-timeout", o.feedback_timeout,
                 "no feedback sample for this long: zero torque on every stick axis, s")
      ->check(CLI::Range(0.001, 60.0))
      ->capture_default_str();
  app.add_option("--torque-limit", o.torque_limit, "feedback torques are clipped to +-this, N m (device: 0.441)")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  app.add_option("--wait-for-reader", o.wait_for_reader,
                 "before the first step, wait up to this long for a matched sticks reader, s (0: do not wait)")
      ->check(CLI::Range(0.0, 3600.0))
      ->capture_default_str();
  app.add_flag("-q,--quiet", o.quiet, "print only errors");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // prints the help or the error naming the option
    return rc == 0 ? 0 : 2;      // bad input: 2, as omniexec
  }

  if (!o.device.empty()) {
    o.source = "serial_joystick";
  }
  if (o.sticks_topic.empty()) o.sticks_topic = pairing::sticks_topic(o.vehicle_id);
  if (o.feedback_topic.empty()) o.feedback_topic = pairing::feedback_topic(o.vehicle_id);
  if (o.sticks_topic == o.feedback_topic) return fail("--sticks-topic and --feedback-topic are both '" + o.sticks_topic + "'");
  std::string params = o.params;
  if (!o.params_file.empty()) {
    if (o.params != "{}") return fail("--params and --params-file: give one of them");
    std::ifstream in(o.params_file);
    std::ostringstream s;
    s << in.rdbuf();
    params = s.str();
  }
  if (!o.device.empty()) {
    // The device path joins the source's parameters (a YAML flow map).
    const std::string quoted = "'" + std::string(o.device) + "'";
    std::string p = params;
    while (!p.empty() && std::isspace(static_cast<unsigned char>(p.back()))) p.pop_back();
    if (p.size() < 2 || p.front() != '{' || p.back() != '}')
      return fail("--device with --params/--params-file: give the parameters as a flow map {...}");
    const bool empty = p.find_first_not_of(" \t\n", 1) == p.size() - 1;
    params = p.substr(0, p.size() - 1) + (empty ? "" : ", ") + "device: " + quoted + "}";
  }

  // Same configuration rule as the bridge: --config > $CYCLONEDDS_URI > loopback.xml.
  std::string uri;
  if (!o.config.empty()) {
    uri = "file://" + std::filesystem::absolute(o.config).lexically_normal().string();
    setenv("CYCLONEDDS_URI", uri.c_str(), 1);
  } else if (const char* env = std::getenv("CYCLONEDDS_URI"); env != nullptr && *env != '\0') {
    uri = env;
  } else {
    const std::string def = omniexec::default_dds_config();
    if (def.empty()) return fail("the loopback configuration loopback.xml is not installed; give --config");
    uri = "file://" + def;
    setenv("CYCLONEDDS_URI", uri.c_str(), 1);
  }

  // The source plugin, through the real loader and parameter validation.
  omniexec::HarnessOptions hopt;
  hopt.base_rate_hz = o.rate;
  std::unique_ptr<omniexec::PluginHarness> src;
  try {
    src = std::make_unique<omniexec::PluginHarness>(o.source, params, hopt);
    src->configure();
  } catch (const std::exception& e) {
    return fail(std::string("--source ") + o.source + ": " + e.what());
  }

  const dds_entity_t pp = dds_create_participant(static_cast<dds_domainid_t>(o.domain), nullptr, nullptr);
  if (pp < 0) {
    return fail("cannot create a DDS participant on domain " + std::to_string(o.domain) + " (CYCLONEDDS_URI=" + uri +
                "): " + dds_strretcode(pp));
  }
  const dds_entity_t st = dds_create_topic(pp, &omniexec_dds_Sticks_desc, o.sticks_topic.c_str(), nullptr, nullptr);
  const dds_entity_t ft =
      dds_create_topic(pp, &omniexec_dds_HapticFeedback_desc, o.feedback_topic.c_str(), nullptr, nullptr);
  if (st < 0 || ft < 0) {
    dds_delete(pp);
    return fail("cannot create the topics " + o.sticks_topic + ", " + o.feedback_topic);
  }
  // Sticks: what dds_joystick requests (core/dds/README.md): reliable,
  // keep-last 1, volatile, with the offered deadline and liveliness.
  dds_qos_t* wq = dds_create_qos();
  dds_qset_reliability(wq, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(wq, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_durability(wq, DDS_DURABILITY_VOLATILE);
  dds_qset_deadline(wq, to_duration(o.deadline));
  const bool manual = o.liveliness == "manual_by_participant";
  dds_qset_liveliness(wq, manual ? DDS_LIVELINESS_MANUAL_BY_PARTICIPANT : DDS_LIVELINESS_AUTOMATIC,
                      to_duration(o.lease));
  // Who writes: for the executives' pairing (omniexec/dds_pairing.hpp).
  const pairing::Peer self = pairing::self(pairing::kRoleJoystick, o.vehicle_id, pairing::realtime_now_ns());
  pairing::set_identity(wq, self);
  const dds_entity_t writer = dds_create_writer(pp, st, wq, nullptr);
  dds_delete_qos(wq);
  dds_qos_t* rq = dds_create_qos();
  dds_qset_reliability(rq, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(rq, DDS_HISTORY_KEEP_LAST, 8);
  pairing::set_identity(rq, self);
  const dds_entity_t reader = dds_create_reader(pp, ft, rq, nullptr);
  dds_delete_qos(rq);
  // Other joysticks on these sticks: writers of the same topic in other
  // participants (their samples are never read).
  dds_qos_t* oq = dds_create_qos();
  dds_qset_reliability(oq, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(oq, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_ignorelocal(oq, DDS_IGNORELOCAL_PARTICIPANT);
  const dds_entity_t others = dds_create_reader(pp, st, oq, nullptr);
  dds_delete_qos(oq);
  if (writer < 0 || reader < 0 || others < 0) {
    dds_delete(pp);
    return fail("cannot create the sticks writer or the feedback reader");
  }
  Pairing pair(writer, reader, others, o.vehicle_id, self);

  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  if (o.wait_for_reader > 0) {
    const std::int64_t until = clock_ns(CLOCK_MONOTONIC) + std::llround(o.wait_for_reader * 1e9);
    for (;;) {
      dds_publication_matched_status_t m{};
      if (dds_get_publication_matched_status(writer, &m) == DDS_RETCODE_OK && m.current_count > 0) break;
      if (g_signal.load() != 0 || clock_ns(CLOCK_MONOTONIC) > until) {
        if (!o.quiet && g_signal.load() == 0)
          std::fprintf(stderr, "omniexec-joystick: warning: no sticks reader within %g s; starting anyway\n",
                       o.wait_for_reader);
        break;
      }
      const timespec ts{0, 5'000'000};
      nanosleep(&ts, nullptr);
    }
  }

  if (!o.quiet) {
    std::printf("omniexec-joystick: %s at %g Hz on domain %d (%s), %s -> %s\n", o.source.c_str(), o.rate, o.domain,
                uri.c_str(), o.feedback_topic.c_str(), o.sticks_topic.c_str());
    std::fflush(stdout);
  }

  src->activate(0.0);
  omniexec::HapticFeedback& fb_in = src->input<omniexec::HapticFeedback>("haptic_feedback");
  const omniexec::Sticks& sticks = src->output<omniexec::Sticks>("sticks");
  const std::int64_t period = std::llround(1e9 / o.rate);
  const std::int64_t steps = o.duration > 0 ? std::llround(o.duration * o.rate) : -1;
  const std::int64_t fb_timeout = std::llround(o.feedback_timeout * 1e9);
  std::int64_t release = clock_ns(CLOCK_MONOTONIC);
  std::int64_t fb_arrival = 0;
  bool have_fb = false;
  double tau[omniexec::kStickAxes] = {};
  dds_instance_handle_t fb_writer = 0;
  std::uint64_t fb_seq = 0;
  std::uint64_t written = 0, write_errors = 0, fb_ok = 0, fb_bad = 0, fb_clipped = 0, fb_timeouts = 0,
                fb_unpaired = 0;
  bool fb_timed_out = true;

  for (std::int64_t k = 0; steps < 0 || k < steps; ++k) {
    if (g_signal.load() != 0) break;
    // 1. Feedback torques, from the executive that flies this vehicle id only.
    pair.update();
    omniexec_dds_HapticFeedback buf[8];
    void* ptrs[8];
    dds_sample_info_t info[8];
    for (int i = 0; i < 8; ++i) ptrs[i] = &buf[i];
    for (dds_return_t n; (n = dds_take(reader, ptrs, info, 8, 8)) > 0;) {
      for (int i = 0; i < n; ++i) {
        if (!info[i].valid_data) continue;
        if (!pair.from_owner(info[i].publication_handle)) {
          ++fb_unpaired;
          continue;
        }
        const auto& m = buf[i];
        bool finite = true;
        for (double v : m.tau) finite = finite && std::isfinite(v);
        const bool in_order = info[i].publication_handle != fb_writer || m.seq > fb_seq;
        if (!finite || !in_order) {
          ++fb_bad;
          continue;
        }
        fb_writer = info[i].publication_handle;
        fb_seq = m.seq;
        for (int j = 0; j < omniexec::kStickAxes; ++j) {
          tau[j] = std::clamp(m.tau[j], -o.torque_limit, o.torque_limit);
          if (tau[j] != m.tau[j]) ++fb_clipped;
        }
        fb_arrival = clock_ns(CLOCK_MONOTONIC);
        have_fb = true;
        ++fb_ok;
      }
    }
    const bool fresh = have_fb && clock_ns(CLOCK_MONOTONIC) - fb_arrival <= fb_timeout;
    if (!fresh && !fb_timed_out) ++fb_timeouts;
    fb_timed_out = !fresh;
    for (int j = 0; j < omniexec::kStickAxes; ++j) fb_in.tau[j] = fresh ? tau[j] : 0.0;

    // 2. The source: device or simulated operator.
    src->step();

    // 3. Sticks out.
    omniexec_dds_Sticks s{};
    s.tick = k;
    s.t = static_cast<double>(k) / o.rate;
    for (int j = 0; j < 2; ++j) {
      s.left[j] = sticks.left[j];
      s.right[j] = sticks.right[j];
      s.body[j] = sticks.body[j];
    }
    for (int j = 0; j < 4; ++j) s.rate[j] = sticks.rate[j];
    s.valid = sticks.valid;
    s.seq = static_cast<std::uint64_t>(k) + 1;
    s.stamp_ns = clock_ns(CLOCK_REALTIME);
    if (dds_write(writer, &s) == DDS_RETCODE_OK) ++written;
    else ++write_errors;
    if (manual) dds_assert_liveliness(pp);

    release += period;
    const timespec ts{static_cast<time_t>(release / 1'000'000'000), static_cast<long>(release % 1'000'000'000)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR && g_signal.load() == 0) {
    }
  }

  src.reset();  // deactivate (the device driver sends a neutral frame), unload
  dds_delete(pp);
  if (!o.quiet) {
    std::printf(
        "omniexec-joystick: %llu sticks samples written (%llu errors); feedback: %llu accepted, %llu rejected "
        "(non-finite or out of order), %llu from an executive that does not fly it, %llu torques clipped, %llu "
        "timeouts; at most %zu executives on it at once%s\n",
        static_cast<unsigned long long>(written), static_cast<unsigned long long>(write_errors),
        static_cast<unsigned long long>(fb_ok), static_cast<unsigned long long>(fb_bad),
        static_cast<unsigned long long>(fb_unpaired), static_cast<unsigned long long>(fb_clipped),
        static_cast<unsigned long long>(fb_timeouts), pair.max_executives(),
        g_signal.load() != 0 ? (g_signal.load() == SIGINT ? " (SIGINT)" : " (SIGTERM)") : "");
  }
  return 0;
}
