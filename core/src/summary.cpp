// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "summary.hpp"

#include <algorithm>

#include "json.hpp"

namespace omniexec {

const char* outcome_word(const RunSummary& r) noexcept {
  if (r.ok) return "OK";
  if (r.interrupted) return "INTERRUPTED";
  if (r.stopped_by) return "STOPPED";
  return r.error.empty() && r.output_errors.empty() ? "FAILED" : "ERROR";
}

std::string summary_json(const Scenario& s, const RunSummary& r) {
  JsonWriter j;
  j.begin_object();
  j.value("ok", r.ok);
  j.value("scenario", s.name);
  j.value("scenario_file", s.file);
  j.value("seed", s.seed);
  j.value("clock", to_string(s.clock));
  j.value("rate_hz", s.rate_hz);
  j.value("duration_s", s.duration);
  j.value("sim_time_s", r.sim_time_s);
  j.value("wall_time_s", r.wall_time_s);
  j.value("realtime_factor", r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0);
  j.value("ticks", r.ticks);
  j.value("deadline_misses", r.deadline_misses);
  j.value("skipped_releases", r.skipped_releases);
  if (r.paced) {
    j.begin_object("realtime");
    j.value("sched_fifo", r.realtime.fifo);
    j.value("memory_locked", r.realtime.locked);
    j.value("pinned", r.realtime.pinned);
    j.value("priority", s.realtime.priority);
    j.value("cpu", s.realtime.cpu);
    j.value("scale", s.clock == ClockKind::kScaled ? s.realtime.scale : 1.0);
    j.value("overrun", s.realtime.overrun == RealtimeConfig::Overrun::kAbort ? "abort" : "skip");
    j.begin_array("refusals");
    for (const auto& why : r.realtime.refusals) j.value("", why);
    j.end_array();
    j.end_object();
  }
  j.value("interrupted", r.interrupted);
  j.value("param_events_refused", r.param_events_refused);
  if (!r.swaps.empty()) {
    j.begin_array("swaps");
    for (const auto& sw : r.swaps) {
      j.begin_object();
      j.value("task", sw.task);
      j.value("plugin", sw.plugin);
      j.value("at", sw.at);
      j.value("done", sw.done);
      if (sw.refused.empty()) {
        j.null("refused");
      } else {
        j.value("refused", sw.refused);
      }
      j.end_object();
    }
    j.end_array();
  }
  if (r.interrupted) j.value("signal", r.signal);
  if (r.stopped_by) {  // only when a stop condition ended the run
    const StopReport& st = *r.stopped_by;
    j.begin_object("stopped_by");
    j.value("name", st.name);
    j.value("condition", st.condition);
    j.value("subject", st.subject);
    j.value("value", st.value);
    j.value("t", st.t);
    j.value("tick", st.tick);
    j.value("where", st.where);
    j.end_object();
  }
  if (r.error.empty()) {
    j.null("error");
  } else {
    j.value("error", r.error);
  }
  // Every reason the run is not ok apart from expectations: the run's error,
  // then each output that could not be written.
  j.begin_array("errors");
  if (!r.error.empty()) j.value("", r.error);
  for (const auto& e : r.output_errors) j.value("", e);
  j.end_array();
  j.begin_object("log");
  j.value("file", r.log_path);
  j.value("rows", r.log_rows);
  j.value("rows_dropped", r.log_rows_dropped);
  j.end_object();
  if (s.has_model) {  // the control stack's vehicle (scenario `model:`)
    j.begin_object("model");
    j.value("vehicle_file", s.model_file);
    j.begin_array("mismatch");
    for (const auto& m : s.mismatch) {
      j.begin_object();
      j.value("key", m.key);
      j.value("error", m.error);
      j.value("sigma", m.sigma);
      j.value("plant_value", m.before);
      j.value("model_value", m.before * (1.0 + m.error));
      j.end_object();
    }
    j.end_array();
    j.end_object();
  }
  // Events (events.csv has them all): counted per transition, the first 64 listed.
  j.begin_object("events");
  j.value("file", r.events_path);
  j.value("count", static_cast<std::uint64_t>(r.events.size()));
  j.value("dropped", r.events_dropped);
  {
    std::vector<std::pair<std::string, std::uint64_t>> counts;  // in order of first appearance
    for (const auto& e : r.events) {
      const std::string key = e.source + " " + e.kind + " " + e.from + " -> " + e.to;
      auto it = std::find_if(counts.begin(), counts.end(), [&](const auto& c) { return c.first == key; });
      if (it == counts.end()) {
        counts.emplace_back(key, 1);
      } else {
        ++it->second;
      }
    }
    j.begin_object("counts");
    for (const auto& [key, n] : counts) j.value(key, n);
    j.end_object();
  }
  j.begin_array("first");
  for (std::size_t i = 0; i < r.events.size() && i < 64; ++i) {
    const EventText& e = r.events[i];
    j.begin_object();
    j.value("tick", e.tick);
    j.value("t", e.t);
    j.value("source", e.source);
    j.value("kind", e.kind);
    j.value("from", e.from);
    j.value("to", e.to);
    j.value("reason", e.reason);
    j.value("value", e.value);
    j.value("code", static_cast<std::int64_t>(e.code));
    j.end_object();
  }
  j.end_array();
  j.end_object();
  if (r.supervised) {
    j.begin_object("supervisor");
    j.value("contained_faults", r.contained_faults);
    j.value("first_contained_fault", r.first_contained_fault);
    j.value("faults_expected", s.expect_faults);
    j.end_object();
  }
  // operator new on the tick thread inside tick(): from the heap, and from
  // plugins' scratch arenas (omniexec/scratch.hpp); malloc() is not seen.
  j.begin_object("tick_allocations");
  j.value("heap", r.tick_heap_allocations);
  j.value("scratch", r.tick_scratch_allocations);
  j.end_object();
  auto list = [&](const char* key, const std::vector<ExpectationResult>& v, bool bounded) {
    j.begin_array(key);
    for (const auto& e : v) {
      j.begin_object();
      j.value("name", e.config.name);
      if (e.config.timing.empty()) {
        j.value("metric", e.config.metric);
      } else {
        j.value("timing", e.config.timing);
      }
      j.value("stat", to_string(e.config.stat));
      if (e.config.stat == Stat::kSettlingTime) j.value("band", e.config.band);
      j.begin_array("window");
      j.value("", e.config.t0);
      j.value("", e.config.t1);
      j.end_array();
      if (bounded) {
        j.value("bound", e.config.bound == ExpectationConfig::Bound::kBelow ? "below" : "above");
        j.value("limit", e.config.limit);
      }
      j.value("measured", e.measured);
      j.value("samples", e.samples);
      if (bounded) j.value("pass", e.pass);
      j.end_object();
    }
    j.end_array();
  };
  list("expectations", r.expectations, true);
  list("metrics", r.metrics, false);
  j.begin_object("timing");
  for (const auto& t : r.timing) {
    j.begin_object(t.name);
    if (!t.plugin.empty()) j.value("plugin", t.plugin);
    j.value("rate_hz", t.rate_hz);
    j.value("count", t.histogram.count());
    j.value("mean_ns", t.histogram.mean());
    j.value("p50_ns", t.histogram.quantile(0.5));
    j.value("p99_ns", t.histogram.quantile(0.99));
    j.value("p999_ns", t.histogram.quantile(0.999));
    j.value("max_ns", t.histogram.max());
    j.end_object();
  }
  j.end_object();
  j.end_object();
  return j.str();
}

}  // namespace omniexec
