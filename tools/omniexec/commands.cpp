// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "commands.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "omniexec/format.hpp"
#include "executive.hpp"
#include "html_report.hpp"
#include "loader.hpp"
#if defined(OMNIEXEC_WITH_DDS)
#include "dds_bridge.hpp"
#endif
#include "params.hpp"
#include "scenario.hpp"

namespace omniexec::cli {
namespace fs = std::filesystem;

namespace {

std::atomic<int> g_stop{0};

extern "C" void on_signal(int sig) { g_stop.store(sig, std::memory_order_relaxed); }

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  // A file size limit (RLIMIT_FSIZE) must fail the write (EFBIG), which the
  // recorder reports, instead of killing the process mid-row.
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  sigaction(SIGXFSZ, &ignore, nullptr);
}

std::string pad(std::string s, std::size_t n) {
  if (s.size() < n) s.append(n - s.size(), ' ');
  return s;
}

void print_summary(const Scenario& s, const RunSummary& r, const fs::path& out) {
  std::printf("\n%s: %s\n", s.name.c_str(), outcome_word(r));
  if (!r.error.empty()) std::printf("  error: %s\n", r.error.c_str());
  for (const auto& e : r.output_errors) std::printf("  not written: %s\n", e.c_str());
  std::printf("  simulated %.3f s in %.3f s wall (%.1fx real time), %lld ticks at %g Hz, seed %llu\n",
              r.sim_time_s, r.wall_time_s, r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0,
              static_cast<long long>(r.ticks), s.rate_hz, static_cast<unsigned long long>(s.seed));
  if (r.paced) {
    std::printf("  clock %s: %lld deadline misses, %lld releases skipped%s\n", r.clock.c_str(),
                static_cast<long long>(r.deadline_misses),
                static_cast<long long>(r.skipped_releases),
                !r.realtime.all_granted() ? ", real-time set-up partly refused (see above)"
                : (r.realtime.fifo ? (r.realtime.locked ? ", SCHED_FIFO, memory locked" : ", SCHED_FIFO, memory not locked (lock_memory: false)")
                                   : ""));
  }
  if (!r.expectations.empty()) std::printf("  expectations:\n");
  for (const auto& e : r.expectations) {
    std::printf("    [%s] %s: %s %s = %s, %s %s\n", e.pass ? "pass" : "FAIL",
                e.config.name.c_str(), to_string(e.config.stat),
                e.config.timing.empty() ? e.config.metric.c_str() : ("timing " + e.config.timing).c_str(),
                format_double(e.measured).c_str(),
                e.config.bound == ExpectationConfig::Bound::kBelow ? "below" : "above",
                format_double(e.config.limit).c_str());
  }
  if (!r.events.empty() || r.events_dropped > 0) {
    std::printf("  events: %zu%s (%s)\n", r.events.size(),
                r.events_dropped > 0 ? (", " + std::to_string(r.events_dropped) + " dropped").c_str() : "",
                r.events_path.empty() ? "no events.csv" : r.events_path.c_str());
    for (std::size_t i = 0; i < r.events.size() && i < 12; ++i) {
      std::printf("    t = %s s: %s\n", format_double(r.events[i].t).c_str(), r.events[i].describe().c_str());
    }
    if (r.events.size() > 12) std::printf("    ... %zu more in events.csv\n", r.events.size() - 12);
  }
  if (!r.metrics.empty()) std::printf("  metrics:\n");
  for (const auto& e : r.metrics) {
    std::printf("    %s: %s = %s\n", e.config.name.c_str(), to_string(e.config.stat),
                format_double(e.measured).c_str());
  }
  std::printf("  time per call [ns]:  %s %10s %10s %10s %10s %10s\n",
              pad("", 14).c_str(), "count", "mean", "p50", "p99", "max");
  for (const auto& t : r.timing) {
    std::printf("    %s %10lld %10.0f %10lld %10lld %10lld\n",
                pad(t.name + (t.plugin.empty() ? "" : " (" + t.plugin + ")"), 32).c_str(),
                static_cast<long long>(t.histogram.count()), t.histogram.mean(),
                static_cast<long long>(t.histogram.quantile(0.5)),
                static_cast<long long>(t.histogram.quantile(0.99)),
                static_cast<long long>(t.histogram.max()));
  }
  std::printf("  allocations in the tick: %llu from the heap, %llu from scratch arenas\n",
              static_cast<unsigned long long>(r.tick_heap_allocations),
              static_cast<unsigned long long>(r.tick_scratch_allocations));
  std::printf("  wrote %s (%llu rows) and %s\n",
              r.log_path.empty() ? "no log" : r.log_path.c_str(),
              static_cast<unsigned long long>(r.log_rows), (out / "summary.json").c_str());
}

}  // namespace

int run(const RunArgs& args) {
  install_signal_handlers();
  PluginLoader loader;
  std::vector<std::string> sets = args.sets;
  if (!args.clock.empty()) sets.push_back("clock=" + args.clock);
  std::unique_ptr<Executive> exec = build_run(args.scenario, sets, loader);
  if (!exec) return kExitBadInput;
  const Scenario& scenario = exec->scenario();
  const fs::path out = args.out.empty() ? fs::path("out") / scenario.name : fs::path(args.out);
  if (!make_output_folder(out)) return kExitBadInput;
  // Events (a supervisor's mode changes, contained faults): on stderr as
  // they come in real-time runs, and on DDS when the bridge runs.
#if defined(OMNIEXEC_WITH_DDS)
  DdsBridge* event_bridge = nullptr;  // set below once the bridge exists
#endif
  const bool paced = scenario.clock != ClockKind::kSim;
  exec->set_event_handler([&, paced](const EventText& e) {
    if (paced) std::fprintf(stderr, "omniexec: t = %.3f s: %s\n", e.t, e.describe().c_str());
#if defined(OMNIEXEC_WITH_DDS)
    if (event_bridge != nullptr) event_bridge->publish_task_event(e);
#endif
  });
  try {
    exec->start(args.no_log ? std::string() : (out / "log.csv").string());
  } catch (const ScenarioError& e) {  // require_realtime refused
    std::fprintf(stderr, "omniexec: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {  // the log could not be created
    std::fprintf(stderr, "omniexec: %s\n", e.what());
    return kExitFailed;
  }
  for (const auto& why : exec->realtime_report().refusals) {
    std::fprintf(stderr, "omniexec: realtime: %s\n", why.c_str());
  }
  // dds: the bridge observes the tick; it never writes to the run.
#if defined(OMNIEXEC_WITH_DDS)
  std::unique_ptr<DdsBridge> dds;
  if (scenario.dds.enabled) {
    try {
      dds = std::make_unique<DdsBridge>(*exec, scenario.dds, scenario.file);
    } catch (const std::exception& e) {
      exec->finish();
      std::fprintf(stderr, "omniexec: %s\n", e.what());
      return kExitBadInput;
    }
    if (scenario.dds.wait_for_readers > 0 &&
        !dds->wait_for_readers(static_cast<int>(scenario.dds.wait_for_readers), scenario.dds.wait_timeout_s)) {
      std::fprintf(stderr, "omniexec: warning: dds: fewer than %lld readers matched within %g s; running anyway\n",
                   static_cast<long long>(scenario.dds.wait_for_readers), scenario.dds.wait_timeout_s);
    }
    exec->set_tick_observer(dds.get());
    event_bridge = dds.get();
    dds->publish_event(DdsBridge::EventKind::kStart, exec->current_tick(), 0.0, 0);
  }
#else
  if (scenario.dds.enabled) {
    exec->finish();
    std::fprintf(stderr, "omniexec: %s: dds: this omniexec was built without Cyclone DDS\n",
                 scenario.dds.where.c_str());
    return kExitBadInput;
  }
#endif
  if (!args.quiet) {
    std::printf("omniexec: running %s (%g s simulated, tasks: ", scenario.name.c_str(),
                scenario.duration);
    const auto order = exec->task_order();
    for (std::size_t i = 0; i < order.size(); ++i) std::printf("%s%s", i ? ", " : "", order[i].c_str());
    std::printf("%s)\n", order.empty() ? "none" : "");
    std::fflush(stdout);
  }
  exec->run(&g_stop);
  exec->set_tick_observer(nullptr);
  RunSummary r = exec->finish();  // hands the last events over (to the bridge too)
#if defined(OMNIEXEC_WITH_DDS)
  event_bridge = nullptr;
#endif
#if defined(OMNIEXEC_WITH_DDS)
  if (dds) {
    const int status = r.interrupted ? 2 : (r.error.empty() ? 0 : 1);
    dds->publish_event(DdsBridge::EventKind::kStop, r.ticks, r.sim_time_s, status);
    dds->close();
    if (!args.quiet) {
      for (const auto& st : dds->stats()) {
        std::printf("dds: %-26s %8llu written, %llu dropped%s\n", st.topic.c_str(),
                    static_cast<unsigned long long>(st.written), static_cast<unsigned long long>(st.dropped),
                    st.write_errors ? " (write errors)" : "");
      }
      const DdsQueueDelay q = dds->queue_delay();
      if (q.rows > 0) {
        std::printf("dds: tick -> dds_write delay p50 %.1f us, p99 %.1f us, max %.1f us over %lld rows;"
                    " writer thread spun %.1f us per row\n",
                    static_cast<double>(q.p50_ns) * 1e-3, static_cast<double>(q.p99_ns) * 1e-3,
                    static_cast<double>(q.max_ns) * 1e-3, static_cast<long long>(q.rows),
                    static_cast<double>(q.spin_ns) * 1e-3 / static_cast<double>(q.rows));
      }
    }
  }
#endif
  // The outputs. Any that cannot be written fails the run and is named in
  // summary.json's `errors` (r.output_errors); summary.json is written after
  // the tables and plots, so it can list them, and written again when the
  // report then fails.
  std::string error;
  auto output = [&](bool written) {
    if (!written) {
      r.output_errors.push_back(error);
      r.ok = false;
    }
  };
  output(write_tables(scenario, r, out, error));
  if (!args.no_log && !args.no_plots) output(write_plots(scenario, exec->log_columns(), out, error));
  if (!args.no_plots) output(write_timing_plot(r, out, error));
  const bool summary_written = write_file_atomic(out / "summary.json", summary_json(scenario, r), error);
  if (!summary_written) output(false);
  if (!write_html_report(scenario, r, out, !args.no_plots, error)) {  // OUT/report.html (html_report.cpp)
    output(false);
    if (summary_written && !write_file_atomic(out / "summary.json", summary_json(scenario, r), error)) {
      output(false);
    }
  }
  if (args.quiet) {
    std::printf("%s: %s (%s)\n", scenario.name.c_str(), r.ok ? "OK" : "FAILED",
                (out / "summary.json").c_str());
  } else {
    print_summary(scenario, r, out);
  }
  if (!r.error.empty()) std::fprintf(stderr, "omniexec: %s\n", r.error.c_str());
  for (const auto& why : r.output_errors) std::fprintf(stderr, "omniexec: %s\n", why.c_str());
  if (r.param_events_refused > 0) {
    std::fprintf(stderr, "omniexec: warning: %lld timeline param events were refused by their plugin\n",
                 static_cast<long long>(r.param_events_refused));
  }
  if (r.interrupted) return 128 + r.signal;
  return r.ok ? kExitOk : kExitFailed;
}

std::unique_ptr<Executive> build_run(const std::string& file, const std::vector<std::string>& sets,
                                     PluginLoader& loader) {
  try {
    Scenario s = load_scenario(file, sets);
    for (const auto& w : s.warnings) std::fprintf(stderr, "omniexec: warning: %s\n", w.c_str());
    auto exec = std::make_unique<Executive>(std::move(s), loader);
    for (const auto& why : exec->swap_refusals()) std::fprintf(stderr, "omniexec: warning: %s\n", why.c_str());
    return exec;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "omniexec: %s\n", e.what());
    return nullptr;
  }
}

bool make_output_folder(const fs::path& out) {
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) std::fprintf(stderr, "omniexec: cannot create output folder %s: %s\n", out.c_str(), ec.message().c_str());
  return !ec;
}

int check(const std::string& file, const std::vector<std::string>& sets) {
  PluginLoader loader;
  const std::unique_ptr<Executive> built = build_run(file, sets, loader);
  if (!built) return kExitBadInput;
  try {
    const Executive& exec = *built;
    const Scenario& s = exec.scenario();
    // dds: the checks `run` makes when it creates the bridge (dds_bridge.hpp), same message, exit code 2.
    std::string dds;
    if (s.dds.enabled) {
#if defined(OMNIEXEC_WITH_DDS)
      dds = dds_check(exec, s.dds, s.file);
#else
      throw ScenarioError(s.dds.where + ": dds: this omniexec was built without Cyclone DDS");
#endif
    }
    std::printf("%s%s", exec.describe_wiring().c_str(), dds.c_str());
    std::printf("%s: valid\n", file.c_str());
    return kExitOk;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "omniexec: %s\n", e.what());
    return kExitBadInput;
  }
}

namespace {
std::string describe_param(const ParamSpec& p) {
  std::ostringstream o;
  o << "    " << p.name << " : ";
  if (p.type == ParamType::DoubleArray) {
    o << "double[" << (p.size ? std::to_string(p.size) : std::string()) << "]";
  } else {
    o << to_string(p.type);
  }
  o << " [" << p.unit << "]";
  if (p.has_default) {
    o << " default ";
    if (p.type == ParamType::String) {
      o << "'" << p.default_string << "'";
    } else if (p.type == ParamType::Bool) {
      o << (p.default_numbers.at(0) != 0 ? "true" : "false");
    } else if (p.type == ParamType::DoubleArray) {
      o << "[";
      for (std::size_t i = 0; i < p.default_numbers.size(); ++i) {
        o << (i ? ", " : "") << format_double(p.default_numbers[i]);
      }
      o << "]";
    } else {
      o << format_double(p.default_numbers.at(0));
    }
  } else {
    o << " required";
  }
  if (p.type != ParamType::String && p.type != ParamType::Bool &&
      (std::isfinite(p.min) || std::isfinite(p.max) || p.finite)) {
    o << " range " << range_text(p);
  }
  if (!p.choices.empty()) {
    o << " one of";
    for (std::size_t i = 0; i < p.choices.size(); ++i) o << (i ? ", " : " ") << p.choices[i];
  }
  if (!p.vehicle_key.empty()) o << " (vehicle: " << p.vehicle_key << ")";
  if (p.tunable) o << " (tunable)";
  if (!p.doc.empty()) o << "\n        " << p.doc;
  return o.str();
}
}  // namespace

int plugins(const std::string& name, bool show_path) {
  PluginLoader loader;
  if (show_path) {
    std::printf("plugin search path:\n");
    for (const auto& d : loader.search_path()) std::printf("  %s\n", d.c_str());
  }
  int shown = 0;
  int broken = 0;
  for (const auto& file : loader.find_all()) {
    std::shared_ptr<LoadedPlugin> lib;
    try {
      lib = loader.load_file(file);
    } catch (const std::exception& e) {
      if (name.empty()) {
        std::printf("! %s: %s\n\n", file.c_str(), e.what());
        ++broken;
      }
      continue;
    }
    if (!name.empty() && lib->name() != name) continue;
    ++shown;
    const auto& d = lib->descriptor();
    const auto& spec = lib->spec();
    std::printf("%s  (%s, %s plugin, version %s)\n  %s\n", d.name, d.category,
                to_string(d.kind), d.version, file.c_str());
    if (!spec.description().empty()) std::printf("  %s\n", spec.description().c_str());
    std::printf("  parameters:%s\n", spec.params().empty() ? " none" : "");
    for (const auto& p : spec.params()) std::printf("%s\n", describe_param(p).c_str());
    std::printf("  inputs:%s\n", spec.inputs().empty() ? " none" : "");
    for (const auto& p : spec.inputs()) {
      std::printf("    %s : %s%s%s%s\n", p.name.c_str(), signal_type_info(p.type).name,
                  p.optional ? " (optional)" : "", p.doc.empty() ? "" : " - ", p.doc.c_str());
    }
    std::printf("  outputs:%s\n", spec.outputs().empty() ? " none" : "");
    for (const auto& p : spec.outputs()) {
      std::printf("    %s : %s%s%s\n", p.name.c_str(), signal_type_info(p.type).name,
                  p.doc.empty() ? "" : " - ", p.doc.c_str());
    }
    std::printf("\n");
  }
  if (!name.empty() && shown == 0) {
    std::fprintf(stderr, "omniexec: no plugin named '%s' on the search path\n", name.c_str());
    return kExitBadInput;
  }
  if (name.empty() && shown == 0 && broken == 0) {
    std::printf("no plugins found (search path:");
    for (const auto& d : loader.search_path()) std::printf(" %s", d.c_str());
    std::printf(")\n");
  }
  return kExitOk;
}

}  // namespace omniexec::cli
