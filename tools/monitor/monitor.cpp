// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// omniexec-monitor: look at omniexec's DDS topics (core/dds/README.md).
//   list                       topics and types with a writer
//   echo TOPIC                 print samples
//   hz TOPIC...                received sample rate
//   record TOPIC... --out DIR  received samples to one CSV per topic (complete on SIGINT)
//   latency TOPIC...           source timestamp -> reception: p50, p99, max per topic
// TOPIC is the full DDS name ("omniexec/state", "rt/omniexec/pose") or a key
// ("state" = "omniexec/state", with --vehicle-id V "omniexec/V/state"). Uses
// core/dds/loopback.xml unless CYCLONEDDS_URI is set: it then sends only on
// the loopback interface, but Cyclone DDS 0.10 binds its two receive ports to
// 0.0.0.0 (docs/dds.md, "What is bound"). `omniexec-monitor --help` and
// `... CMD --help`.
#include <dds/dds.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "dds_bridge.hpp"
#include "omniexec/paths.hpp"
#include "monitor_types.hpp"
#include "omniexec/dds_pairing.hpp"

namespace {

using omniexec::monitor::MonitorType;

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) { g_stop = 1; }

struct Options {
  int domain = 0;
  double wait = 10;      // s: discovery of the topics' writers
  double seconds = -1;   // s: receiving; < 0 = the command's default, 0 = until SIGINT / --count
  long count = -1;       // samples per topic, < 0 unlimited
  std::vector<std::string> topics;
  std::string vehicle_id;  // a key expands to omniexec/<vehicle_id>/<key>
  std::string out;       // record: directory
  bool quiet = false;
  bool intervals = false;  // latency: also the median over 1 s intervals of p50 and p99 (ddsperf's basis)
};

std::string full_name(const std::string& t, const std::string& vehicle_id) {
  return t.find('/') == std::string::npos ? omniexec::dds_pairing::topic_root(vehicle_id) + t : t;
}

// Writers seen in discovery: topic name -> type name. Stops early once every
// name in `want` is present, else after `seconds`.
std::map<std::string, std::string> discover(dds_entity_t pp, double seconds, const std::vector<std::string>& want) {
  std::map<std::string, std::string> found;
  const dds_entity_t rd = dds_create_reader(pp, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!g_stop) {
    void* samples[16] = {};
    dds_sample_info_t info[16];
    const dds_return_t n = dds_read(rd, samples, info, 16, 16);
    for (int i = 0; i < n; ++i) {
      if (!info[i].valid_data) continue;
      const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
      if (std::strncmp(e->topic_name, "DCPS", 4) != 0) found[e->topic_name] = e->type_name;
    }
    if (n > 0) dds_return_loan(rd, samples, n);
    if (!want.empty() && std::all_of(want.begin(), want.end(), [&](const auto& w) { return found.count(w); })) break;
    if (std::chrono::steady_clock::now() >= end) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  dds_delete(rd);
  return found;
}

// "omniexec-monitor: topic 'x': <why>. Topics with a writer on domain D: ..."
void unknown_topic(const std::string& topic, const std::string& why, const std::map<std::string, std::string>& found,
                   const Options& o) {
  std::string valid;
  for (const auto& [name, type] : found) {
    if (omniexec::monitor::find_type(type) == nullptr) continue;
    valid += "\n  " + name + "  (" + type + ")";
  }
  if (valid.empty()) {
    valid = " none (is omniexec running with dds enabled on domain " + std::to_string(o.domain) +
            "? it publishes omniexec/state, omniexec/reference, omniexec/wrench_est, omniexec/actuator_command, "
            "omniexec/actuator_state, omniexec/timing, omniexec/events and with dds.ros2 rt/omniexec/pose, "
            "rt/omniexec/twist, rt/omniexec/reference, rt/omniexec/wrench_est)";
  }
  std::fprintf(stderr, "omniexec-monitor: topic '%s': %s. Topics with a writer on domain %d:%s\n", topic.c_str(),
               why.c_str(), o.domain, valid.c_str());
}

// One subscribed topic.
struct Sub {
  std::string topic;
  const MonitorType* type = nullptr;
  dds_entity_t reader = 0;
  long n = 0;
  std::chrono::steady_clock::time_point first{}, last{};
  std::vector<std::int64_t> latency_ns;  // latency: reception - source timestamp
  std::vector<std::int64_t> received_ns; // latency: reception time of each (for --intervals)
  std::FILE* csv = nullptr;              // record
  std::string path;
  std::string line;
};

std::string csv_file_name(const std::string& topic) {
  std::string s = topic;
  std::replace(s.begin(), s.end(), '/', '_');
  return s + ".csv";
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

double percentile_us(std::vector<std::int64_t>& v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  std::size_t i = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5);  // nearest rank
  return static_cast<double>(v[std::min(i, v.size() - 1)]) * 1e-3;
}

int run(const std::string& cmd, Options& o) {
  if (const char* env = std::getenv("CYCLONEDDS_URI"); env == nullptr || *env == '\0') {
    const std::string def = omniexec::default_dds_config();
    if (!def.empty()) setenv("CYCLONEDDS_URI", ("file://" + def).c_str(), 1);
  }
  const dds_entity_t pp = dds_create_participant(o.domain, nullptr, nullptr);
  if (pp < 0) {
    std::fprintf(stderr, "omniexec-monitor: cannot create a participant on domain %d (CYCLONEDDS_URI=%s): %s\n",
                 o.domain, std::getenv("CYCLONEDDS_URI") ? std::getenv("CYCLONEDDS_URI") : "", dds_strretcode(pp));
    return 1;
  }
  struct Guard {
    dds_entity_t pp;
    ~Guard() { dds_delete(pp); }
  } guard{pp};

  if (cmd == "list") {
    for (const auto& [name, type] : discover(pp, o.seconds < 0 ? 2.0 : o.seconds, {})) {
      std::printf("%-28s %s\n", name.c_str(), type.c_str());
    }
    return 0;
  }

  std::vector<std::string> want;
  for (const auto& t : o.topics) want.push_back(full_name(t, o.vehicle_id));
  const auto found = discover(pp, o.wait, want);
  if (g_stop) return 130;
  std::vector<std::unique_ptr<Sub>> subs;
  for (const auto& name : want) {
    const auto it = found.find(name);
    if (it == found.end()) {
      char why[96];
      std::snprintf(why, sizeof why, "no writer seen within %g s (--wait)", o.wait);
      unknown_topic(name, why, found, o);
      return 1;
    }
    const MonitorType* mt = omniexec::monitor::find_type(it->second);
    if (mt == nullptr) {
      unknown_topic(name, "its type " + it->second + " is not one omniexec-monitor reads", found, o);
      return 1;
    }
    auto s = std::make_unique<Sub>();
    s->topic = name;
    s->type = mt;
    const dds_entity_t tp = dds_create_topic(pp, mt->desc, name.c_str(), nullptr, nullptr);
    if (tp < 0) {
      std::fprintf(stderr, "omniexec-monitor: topic '%s': cannot create it: %s\n", name.c_str(), dds_strretcode(tp));
      return 1;
    }
    // Request what the writer offers: best-effort for omniexec's data topics,
    // reliable for the ROS 2 mirrors, reliable + transient-local for events.
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, mt->reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT, DDS_SECS(1));
    if (mt->events) dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
    s->reader = dds_create_reader(pp, tp, q, nullptr);
    dds_delete_qos(q);
    if (s->reader < 0) {
      std::fprintf(stderr, "omniexec-monitor: topic '%s': cannot create a reader: %s\n", name.c_str(),
                   dds_strretcode(s->reader));
      return 1;
    }
    subs.push_back(std::move(s));
  }

  if (cmd == "record") {
    std::error_code ec;
    std::filesystem::create_directories(o.out, ec);
    if (ec) {
      std::fprintf(stderr, "omniexec-monitor: record --out %s: %s\n", o.out.c_str(), ec.message().c_str());
      return 1;
    }
    for (auto& s : subs) {
      s->path = (std::filesystem::path(o.out) / csv_file_name(s->topic)).string();
      s->csv = std::fopen(s->path.c_str(), "w");
      if (s->csv == nullptr) {
        std::fprintf(stderr, "omniexec-monitor: record: cannot write %s: %s\n", s->path.c_str(), std::strerror(errno));
        return 1;
      }
      std::string h = "source_timestamp_ns,reception_ns";
      for (const auto& c : s->type->columns) h += "," + c;
      std::fprintf(s->csv, "%s\n", h.c_str());
    }
  }
  if (cmd == "latency") {
    for (auto& s : subs) s->latency_ns.reserve(1 << 16);
  }

  const dds_entity_t ws = dds_create_waitset(pp);
  for (auto& s : subs) {
    const dds_entity_t rc = dds_create_readcondition(s->reader, DDS_ANY_STATE);
    dds_waitset_attach(ws, rc, 0);
  }
  double seconds = o.seconds;
  if (seconds < 0) seconds = (cmd == "echo" || cmd == "hz") ? 10.0 : 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  const auto end = t0 + std::chrono::duration<double>(seconds);
  auto all_counted = [&] {
    return o.count >= 0 && std::all_of(subs.begin(), subs.end(), [&](const auto& s) { return s->n >= o.count; });
  };
  while (!g_stop && !all_counted()) {
    const auto now = std::chrono::steady_clock::now();
    if (seconds > 0 && now >= end) break;
    dds_duration_t timeout = DDS_MSECS(100);  // re-check SIGINT and the deadline
    if (seconds > 0) timeout = std::min<dds_duration_t>(timeout, std::chrono::duration_cast<std::chrono::nanoseconds>(end - now).count());
    dds_waitset_wait(ws, nullptr, 0, timeout);
    for (auto& s : subs) {
      while (o.count < 0 || s->n < o.count) {
        void* p = nullptr;
        dds_sample_info_t info;
        if (dds_take(s->reader, &p, &info, 1, 1) <= 0) break;
        const dds_time_t received = dds_time();
        if (info.valid_data) {
          s->last = std::chrono::steady_clock::now();
          if (s->n == 0) s->first = s->last;
          ++s->n;
          if (cmd == "echo") {
            s->line.clear();
            s->type->echo(p, s->line);
            std::printf("%s\n", s->line.c_str());
            std::fflush(stdout);
          } else if (cmd == "record") {
            s->line = std::to_string(info.source_timestamp) + "," + std::to_string(received) + ",";
            s->type->csv(p, s->line);
            s->line.back() = '\n';  // the last cell's comma
            std::fputs(s->line.c_str(), s->csv);
          } else if (cmd == "latency") {
            s->latency_ns.push_back(received - info.source_timestamp);
            s->received_ns.push_back(received);
          }
        }
        dds_return_loan(s->reader, &p, 1);
      }
    }
  }

  for (auto& s : subs) {
    if (cmd == "hz") {
      const double span = std::chrono::duration<double>(s->last - s->first).count();
      std::printf("%s: %ld samples, %.1f Hz\n", s->topic.c_str(), s->n, s->n > 1 && span > 0 ? (s->n - 1) / span : 0.0);
    } else if (cmd == "record") {
      std::fclose(s->csv);
      if (!o.quiet) std::printf("recorded %ld samples of %s to %s\n", s->n, s->topic.c_str(), s->path.c_str());
    }
  }
  if (cmd == "latency") {
    std::printf("# one-way latency, source timestamp (omniexec: the tick) -> this reader's take, us\n");
    std::printf("%-26s %8s %9s %9s %9s %9s\n", "topic", "samples", "min", "p50", "p99", "max");
    for (auto& s : subs) {
      std::vector<std::int64_t> v = s->latency_ns;  // a copy: sorting keeps received_ns in step
      const double mn = v.empty() ? 0 : static_cast<double>(*std::min_element(v.begin(), v.end())) * 1e-3;
      const double mx = v.empty() ? 0 : static_cast<double>(*std::max_element(v.begin(), v.end())) * 1e-3;
      const double p50 = percentile_us(v, 0.50), p99 = percentile_us(v, 0.99);
      std::printf("%-26s %8zu %9.1f %9.1f %9.1f %9.1f\n", s->topic.c_str(), v.size(), mn, p50, p99, mx);
    }
    // ddsperf prints p50/p99 per 1 s interval; the same basis for comparing.
    for (auto& s : subs) {
      if (!o.intervals || s->received_ns.empty()) continue;
      std::vector<double> p50s, p99s;
      const std::int64_t t0 = s->received_ns.front();
      std::size_t i = 0;
      while (i < s->received_ns.size()) {
        const std::int64_t bucket = (s->received_ns[i] - t0) / 1000000000;
        std::vector<std::int64_t> b;
        for (; i < s->received_ns.size() && (s->received_ns[i] - t0) / 1000000000 == bucket; ++i) {
          b.push_back(s->latency_ns[i]);
        }
        p50s.push_back(percentile_us(b, 0.50));
        p99s.push_back(percentile_us(b, 0.99));
      }
      std::printf("# %s 1-s intervals: %zu, median p50 %.1f us, median p99 %.1f us\n", s->topic.c_str(),
                  p50s.size(), median(p50s), median(p99s));
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "omniexec-monitor: list, echo, count, record and time omniexec's DDS topics (core/dds/README.md).\n"
      "TOPIC is a full DDS topic name (omniexec/state, rt/omniexec/pose) or an omniexec key (state =\n"
      "omniexec/state; with --vehicle-id V: omniexec/V/state).\n"
      "Without CYCLONEDDS_URI it uses core/dds/loopback.xml: it sends on the loopback interface only and\n"
      "discovers only this host, but Cyclone DDS 0.10 binds its two receive sockets to 0.0.0.0 (UDP\n"
      "7410 + 250 domain + 2 i and the next port, i = 0, 1, ... per process on the domain), so they take\n"
      "packets from any interface: on a networked host firewall them (docs/dds.md, \"What is bound\")."};
  app.footer(
      "Examples:\n"
      "  omniexec-monitor list --domain 0\n"
      "  omniexec-monitor echo state --count 5\n"
      "  omniexec-monitor hz state rt/omniexec/pose --seconds 5\n"
      "  omniexec-monitor record state reference --out rec/      (Ctrl-C to stop)\n"
      "  omniexec-monitor latency state --seconds 10\n"
      "Each command has its own --help. Exit status: 0 ok, 1 unknown topic or DDS error, 2 usage.");
  app.require_subcommand(1);
  Options o;
  auto common = [&](CLI::App* c, bool topics, bool many) {
    c->add_option("--domain", o.domain, "DDS domain id (the scenario's dds.domain)")->default_val(0)->check(
        CLI::Range(0, 230));
    c->add_option("--vehicle-id", o.vehicle_id,
                  "the scenario's dds.vehicle_id: a key TOPIC names omniexec/<id>/TOPIC")
        ->check([](const std::string& v) {
          return omniexec::dds_pairing::valid_vehicle_id(v)
                     ? std::string()
                     : std::string("not a vehicle id: ") + omniexec::dds_pairing::kVehicleIdRule;
        });
    if (!topics) return;
    c->add_option("topics", o.topics, many ? "topics to read (one or more)" : "topic to read")
        ->required()
        ->expected(1, many ? -1 : 1);
    c->add_option("--wait", o.wait, "s to wait for the topics' writers to appear in discovery")->default_val(10)->check(
        CLI::PositiveNumber);
    c->add_option("--count", o.count, "stop after N samples of every topic")->check(CLI::NonNegativeNumber);
  };
  CLI::App* list = app.add_subcommand("list", "print the topics that have a writer, with their DDS type names");
  common(list, false, false);
  // --seconds: one variable for every command, so no default_val (CLI11 would
  // assign the last one declared); run() applies each command's default.
  list->add_option("--seconds", o.seconds, "s to listen to discovery (default 2)")->check(CLI::PositiveNumber);
  CLI::App* echo = app.add_subcommand("echo", "print each received sample of TOPIC on one line");
  common(echo, true, false);
  echo->add_option("--seconds", o.seconds, "s to receive after discovery (0 = until SIGINT or --count; default 10)")
      ->check(CLI::NonNegativeNumber);
  CLI::App* hz = app.add_subcommand("hz", "print the received sample rate of each TOPIC");
  common(hz, true, true);
  hz->add_option("--seconds", o.seconds, "s to receive after discovery (0 = until SIGINT or --count; default 10)")
      ->check(CLI::NonNegativeNumber);
  CLI::App* record = app.add_subcommand("record", "write the received samples of each TOPIC to CSV files");
  record->footer(
      "One file per topic: DIR/<topic with / as _>.csv (omniexec/state -> omniexec_state.csv). Columns:\n"
      "source_timestamp_ns (omniexec: when the tick sampled the bus; CLOCK_REALTIME), reception_ns (this reader's take,\n"
      "CLOCK_REALTIME), then the sample's fields (tick, t, p_WB.x, ...; ROS 2 types: stamp_sec,\n"
      "stamp_nanosec, frame_id, ...). Stops on SIGINT/SIGTERM, --seconds or --count; the files then\n"
      "end with complete rows and the exit status is 0.\n"
      "Example: omniexec-monitor record state rt/omniexec/pose --out rec/");
  common(record, true, true);
  record->add_option("--out", o.out, "output directory (created)")->required();
  record->add_option("--seconds", o.seconds, "s to receive after discovery (0 = until SIGINT or --count; default 0)")
      ->check(CLI::NonNegativeNumber);
  record->add_flag("-q,--quiet", o.quiet, "no summary lines");
  CLI::App* latency = app.add_subcommand("latency", "per TOPIC: one-way latency min, p50, p99, max (us)");
  latency->footer(
      "Measures, per sample, this reader's CLOCK_REALTIME when it takes the sample (right after a waitset\n"
      "wake-up) minus the sample's source timestamp. omniexec's bridge stamps each data sample with the time\n"
      "its tick sampled the bus (CLOCK_REALTIME), so for its topics this is: the tick -> the bridge's ring ->\n"
      "its writer thread's dds_write -> serialization -> loopback -> this process's receive thread ->\n"
      "wake-up -> take. For other writers it starts where they set the timestamp (Cyclone: at dds_write).\n"
      "Across hosts it also holds the clocks' offset.\n"
      "Stops on SIGINT/SIGTERM, --seconds or --count, then prints the table.\n"
      "Example: omniexec-monitor latency state rt/omniexec/pose --seconds 10");
  common(latency, true, true);
  latency->add_option("--seconds", o.seconds, "s to receive after discovery (0 = until SIGINT or --count; default 0)")
      ->check(CLI::NonNegativeNumber);
  latency->add_flag("--intervals", o.intervals,
                    "also print, per topic, the median over 1 s intervals of each interval's p50 and p99 (the "
                    "basis of ddsperf's per-second report)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  const std::string cmd = app.get_subcommands().front()->get_name();
  if (cmd == "echo" && o.topics.size() != 1) {
    std::fprintf(stderr, "omniexec-monitor: echo reads one topic\n");
    return 2;
  }
  return run(cmd, o);
}
