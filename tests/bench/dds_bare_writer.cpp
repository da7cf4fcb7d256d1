// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The floor for omniexec's one-way DDS latency on this machine: a writer
// with nothing but the Cyclone C API publishes omniexec/state (the same
// type, QoS and loopback configuration as the bridge) at a fixed rate from a
// thread that sleeps to an absolute time between samples, the way a plain
// 1 kHz publisher would. Its samples carry Cyclone's own source timestamp
// (taken on entry to dds_write), so `omniexec-monitor latency state` in
// another process measures write -> take for it, on the same basis as it
// measures tick -> take for the executive. tools/dds-latency runs it next
// to the executive and ddsperf. Numbers only.
//
// usage: dds_bare_writer [--domain D] [--rate HZ] [--seconds S] [--wait S]
//   waits up to --wait s (default 20) for a reader, then publishes for --seconds.
#include <dds/dds.h>
#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "omniexec/paths.hpp"
#include "dds_bridge.hpp"
#include "omniexec_signals.h"

namespace {

int usage() {
  std::fprintf(stderr, "usage: dds_bare_writer [--domain D] [--rate HZ] [--seconds S] [--wait S]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  long domain = 0;
  double rate = 1000, seconds = 10, wait = 20;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return usage();
    char* end = nullptr;
    const double v = std::strtod(argv[++i], &end);
    if (end == argv[i] || *end != '\0') return usage();
    if (a == "--domain") domain = static_cast<long>(v);
    else if (a == "--rate") rate = v;
    else if (a == "--seconds") seconds = v;
    else if (a == "--wait") wait = v;
    else return usage();
  }
  if (!(rate > 0) || !(seconds > 0) || domain < 0 || domain > 230) return usage();
  if (std::getenv("CYCLONEDDS_URI") == nullptr) {
    setenv("CYCLONEDDS_URI", ("file://" + omniexec::default_dds_config()).c_str(), 1);
  }
  const dds_entity_t pp = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  if (pp < 0) {
    std::fprintf(stderr, "dds_bare_writer: cannot create a participant: %s\n", dds_strretcode(pp));
    return 1;
  }
  const dds_entity_t tp = dds_create_topic(pp, &omniexec_dds_State_desc, "omniexec/state", nullptr, nullptr);
  dds_qos_t* q = dds_create_qos();  // the bridge's data QoS
  dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  const dds_entity_t wr = dds_create_writer(pp, tp, q, nullptr);
  dds_delete_qos(q);
  if (tp < 0 || wr < 0) {
    std::fprintf(stderr, "dds_bare_writer: cannot create the topic or writer\n");
    dds_delete(pp);
    return 1;
  }
  const dds_time_t give_up = dds_time() + static_cast<dds_duration_t>(wait * 1e9);
  dds_publication_matched_status_t st{};
  while (dds_get_publication_matched_status(wr, &st) == DDS_RETCODE_OK && st.current_count < 1) {
    if (dds_time() > give_up) {
      std::fprintf(stderr, "dds_bare_writer: no reader of omniexec/state within %g s\n", wait);
      dds_delete(pp);
      return 1;
    }
    dds_sleepfor(DDS_MSECS(10));
  }
  omniexec_dds_State s;
  std::memset(&s, 0, sizeof s);
  s.q_WB[0] = 1;
  const auto period = static_cast<long long>(1e9 / rate);
  const auto n = static_cast<long long>(seconds * rate);
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  long long errors = 0;
  for (long long k = 0; k < n; ++k) {
    long long ns = next.tv_nsec + period;
    next.tv_sec += static_cast<time_t>(ns / 1'000'000'000);
    next.tv_nsec = static_cast<long>(ns % 1'000'000'000);
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    s.tick = k;
    s.t = static_cast<double>(k) / rate;
    if (dds_write(wr, &s) < 0) ++errors;
  }
  std::printf("dds_bare_writer: %lld samples of omniexec/state at %g Hz, %lld write errors\n", n, rate, errors);
  dds_delete(pp);
  return errors == 0 ? 0 : 1;
}
