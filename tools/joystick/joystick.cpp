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

#include "dds_bridge.hpp"  // dds_default_config_path()
#include "omniexec/testing.hpp"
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
  std::string sticks_topic = "omniexec/joystick/sticks";
  std::string feedback_topic = "omniexec/joystick/feedback";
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

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{
      "omniexec-joystick: the haptic joystick as its own process on Cyclone DDS. Publishes the sticks of "
      "a simulated operator (--source finger) or of the real device (--device PATH) at a fixed rate on "
      "omniexec/joystick/sticks and applies the feedback torques received on omniexec/joystick/feedback. "
      "The executive reads them with the dds_joystick task (scenarios/remote_joystick.yaml). Loopback only "
      "unless --config or CYCLONEDDS_URI names a network configuration."};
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
  app.add_option("--sticks-topic", o.sticks_topic, "topic of the sticks written")->capture_default_str();
  app.add_option("--feedback-topic", o.feedback_topic, "topic of the feedback torques read")->capture_default_str();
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
    const std::string def = omniexec::dds_default_config_path();
    if (def.empty()) return fail("the loopback configuration loopback.xml is not installed; give --config");
    uri = "file://" + def;
    setenv("CYCLONEDDS_URI", uri.c_str(), 1);
  }

  // The source plugin, through the real loader and parameter validation.
  omniexec::testing::HarnessOptions hopt;
  hopt.base_rate_hz = o.rate;
  std::unique_ptr<omniexec::testing::PluginHarness> src;
  try {
    src = std::make_unique<omniexec::testing::PluginHarness>(o.source, params, hopt);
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
  const dds_entity_t writer = dds_create_writer(pp, st, wq, nullptr);
  dds_delete_qos(wq);
  dds_qos_t* rq = dds_create_qos();
  dds_qset_reliability(rq, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(rq, DDS_HISTORY_KEEP_LAST, 8);
  const dds_entity_t reader = dds_create_reader(pp, ft, rq, nullptr);
  dds_delete_qos(rq);
  if (writer < 0 || reader < 0) {
    dds_delete(pp);
    return fail("cannot create the sticks writer or the feedback reader");
  }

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
  std::uint64_t written = 0, write_errors = 0, fb_ok = 0, fb_bad = 0, fb_clipped = 0, fb_timeouts = 0;
  bool fb_timed_out = true;

  for (std::int64_t k = 0; steps < 0 || k < steps; ++k) {
    if (g_signal.load() != 0) break;
    // 1. Feedback torques.
    omniexec_dds_HapticFeedback buf[8];
    void* ptrs[8];
    dds_sample_info_t info[8];
    for (int i = 0; i < 8; ++i) ptrs[i] = &buf[i];
    for (dds_return_t n; (n = dds_take(reader, ptrs, info, 8, 8)) > 0;) {
      for (int i = 0; i < n; ++i) {
        if (!info[i].valid_data) continue;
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
        "(non-finite or out of order), %llu torques clipped, %llu timeouts%s\n",
        static_cast<unsigned long long>(written), static_cast<unsigned long long>(write_errors),
        static_cast<unsigned long long>(fb_ok), static_cast<unsigned long long>(fb_bad),
        static_cast<unsigned long long>(fb_clipped), static_cast<unsigned long long>(fb_timeouts),
        g_signal.load() != 0 ? (g_signal.load() == SIGINT ? " (SIGINT)" : " (SIGTERM)") : "");
  }
  return 0;
}
