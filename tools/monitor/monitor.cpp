// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// omniexec-monitor: look at omniexec's DDS topics (core/dds/README.md).
//   omniexec-monitor list [--domain D] [--seconds S]     topics and types seen
//   omniexec-monitor echo TOPIC [--domain D] [--count N] [--seconds S]
//   omniexec-monitor hz TOPIC [--domain D] [--seconds S]  sample rate
// TOPIC is the full DDS name ("omniexec/state") or the key ("state").
// Binds to loopback through core/dds/loopback.xml unless CYCLONEDDS_URI is set.
#include <dds/dds.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <thread>

#include "dds_bridge.hpp"
#include "omniexec/signals.hpp"
#include "omniexec_signals.h"

namespace {

struct TypeEntry {
  const dds_topic_descriptor_t* desc;
  omniexec::SignalType signal;  // field names; kCount for timing/events
  std::size_t size;
};

const std::map<std::string, TypeEntry>& types() {
  using omniexec::SignalType;
  static const std::map<std::string, TypeEntry> t = {
      {"omniexec::dds::State", {&omniexec_dds_State_desc, SignalType::State, sizeof(omniexec_dds_State)}},
      {"omniexec::dds::Reference", {&omniexec_dds_Reference_desc, SignalType::Reference, sizeof(omniexec_dds_Reference)}},
      {"omniexec::dds::Wrench", {&omniexec_dds_Wrench_desc, SignalType::Wrench, sizeof(omniexec_dds_Wrench)}},
      {"omniexec::dds::ActuatorCommand",
       {&omniexec_dds_ActuatorCommand_desc, SignalType::ActuatorCommand, sizeof(omniexec_dds_ActuatorCommand)}},
      {"omniexec::dds::ActuatorState",
       {&omniexec_dds_ActuatorState_desc, SignalType::ActuatorState, sizeof(omniexec_dds_ActuatorState)}},
      {"omniexec::dds::Sticks", {&omniexec_dds_Sticks_desc, SignalType::Sticks, sizeof(omniexec_dds_Sticks)}},
      {"omniexec::dds::HapticFeedback",
       {&omniexec_dds_HapticFeedback_desc, SignalType::HapticFeedback, sizeof(omniexec_dds_HapticFeedback)}},
      {"omniexec::dds::ServoLag", {&omniexec_dds_ServoLag_desc, SignalType::ServoLag, sizeof(omniexec_dds_ServoLag)}},
      {"omniexec::dds::Timing", {&omniexec_dds_Timing_desc, SignalType::kCount, sizeof(omniexec_dds_Timing)}},
      {"omniexec::dds::RunEvent", {&omniexec_dds_RunEvent_desc, SignalType::kCount, sizeof(omniexec_dds_RunEvent)}},
  };
  return t;
}

// Discovered writers: topic name -> type name, for `seconds`.
std::map<std::string, std::string> discover(dds_entity_t pp, double seconds, const std::string& want = {}) {
  std::map<std::string, std::string> found;
  const dds_entity_t rd = dds_create_reader(pp, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    void* samples[16] = {};
    dds_sample_info_t info[16];
    const dds_return_t n = dds_read(rd, samples, info, 16, 16);
    for (int i = 0; i < n; ++i) {
      if (!info[i].valid_data) continue;
      const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
      if (std::strncmp(e->topic_name, "DCPS", 4) != 0) found[e->topic_name] = e->type_name;
    }
    if (n > 0) dds_return_loan(rd, samples, n);
    if (!want.empty() && found.count(want)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  dds_delete(rd);
  return found;
}

const char* event_kind_name(int kind) {
  static const char* const names[] = {"start", "stop", "joystick_failsafe", "joystick_resume"};
  return kind >= 0 && kind < 4 ? names[kind] : "unknown";
}

void print_sample(const TypeEntry& t, const std::string& type_name, const void* s) {
  if (type_name == "omniexec::dds::RunEvent") {
    const auto* e = static_cast<const omniexec_dds_RunEvent*>(s);
    std::printf("event %s tick %lld t %.6f status %d wall_ns %lld\n", event_kind_name(e->kind),
                static_cast<long long>(e->tick), e->t, e->status, static_cast<long long>(e->wall_ns));
    return;
  }
  std::int64_t tick;
  std::memcpy(&tick, s, sizeof tick);
  const double* d = static_cast<const double*>(s) + 1;
  std::printf("tick %lld t %.6f", static_cast<long long>(tick), d[0]);
  if (t.signal == omniexec::SignalType::kCount) {  // Timing
    std::printf(" tick_compute %.3e s wakeup_latency %.3e s deadline_misses %g\n", d[1], d[2], d[3]);
    return;
  }
  for (const auto& f : omniexec::signal_type_info(t.signal).fields) {
    std::printf(" %s [", f.name);
    for (int i = 0; i < f.count; ++i) std::printf("%s%.6g", i ? " " : "", d[1 + f.offset + i]);
    std::printf("] %s", f.unit);
  }
  std::printf("\n");
}

int usage() {
  std::fprintf(stderr,
               "usage: omniexec-monitor list [--domain D] [--seconds S]\n"
               "       omniexec-monitor echo TOPIC [--domain D] [--count N] [--seconds S]\n"
               "       omniexec-monitor hz TOPIC [--domain D] [--seconds S]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  const std::string cmd = argv[1];
  std::string topic;
  int domain = 0;
  long count = -1;
  double seconds = cmd == "list" ? 2.0 : 10.0;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    const char* v = nullptr;
    if (a == "--domain" && (v = next())) domain = std::atoi(v);
    else if (a == "--count" && (v = next())) count = std::atol(v);
    else if (a == "--seconds" && (v = next())) seconds = std::atof(v);
    else if (topic.empty() && a[0] != '-') topic = a;
    else return usage();
  }
  if (cmd != "list" && cmd != "echo" && cmd != "hz") return usage();
  if ((cmd == "echo" || cmd == "hz") && topic.empty()) return usage();
  if (!topic.empty() && topic.find('/') == std::string::npos) topic = "omniexec/" + topic;
  if (const char* env = std::getenv("CYCLONEDDS_URI"); env == nullptr || *env == '\0') {
    const std::string def = omniexec::dds_default_config_path();
    if (!def.empty()) setenv("CYCLONEDDS_URI", ("file://" + def).c_str(), 1);
  }
  const dds_entity_t pp = dds_create_participant(domain, nullptr, nullptr);
  if (pp < 0) {
    std::fprintf(stderr, "omniexec-monitor: cannot create a participant: %s\n", dds_strretcode(pp));
    return 1;
  }
  if (cmd == "list") {
    for (const auto& [name, type] : discover(pp, seconds)) std::printf("%-28s %s\n", name.c_str(), type.c_str());
    dds_delete(pp);
    return 0;
  }
  const auto found = discover(pp, seconds, topic);
  const auto it = found.find(topic);
  if (it == found.end() || !types().count(it->second)) {
    std::fprintf(stderr, "omniexec-monitor: no omniexec writer for topic %s seen in %g s\n", topic.c_str(), seconds);
    dds_delete(pp);
    return 1;
  }
  const TypeEntry& te = types().at(it->second);
  const dds_entity_t tp = dds_create_topic(pp, te.desc, topic.c_str(), nullptr, nullptr);
  dds_qos_t* q = dds_create_qos();
  const bool events = it->second == "omniexec::dds::RunEvent";
  dds_qset_reliability(q, events ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT, DDS_SECS(1));
  if (events) dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  const dds_entity_t rd = dds_create_reader(pp, tp, q, nullptr);
  dds_delete_qos(q);
  alignas(8) unsigned char buf[512];
  void* p = buf;
  dds_sample_info_t info;
  long n = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const auto end = t0 + std::chrono::duration<double>(seconds);
  auto first = t0, last = t0;
  while (std::chrono::steady_clock::now() < end && (count < 0 || n < count)) {
    if (dds_take(rd, &p, &info, 1, 1) > 0) {
      if (!info.valid_data) continue;
      last = std::chrono::steady_clock::now();
      if (n == 0) first = last;
      ++n;
      if (cmd == "echo") print_sample(te, it->second, buf);
      continue;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  if (cmd == "hz") {
    const double span = std::chrono::duration<double>(last - first).count();
    std::printf("%s: %ld samples, %.1f Hz\n", topic.c_str(), n, n > 1 && span > 0 ? (n - 1) / span : 0.0);
  }
  dds_delete(pp);
  return 0;
}
