// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "measurements.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "omniexec/format.hpp"
#include "timeline.hpp"  // tick_at

namespace omniexec {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A timing histogram's statistic, in s (count: a number).
double histogram_stat(const Histogram& h, Stat stat) {
  if (stat == Stat::kCount) return static_cast<double>(h.count());
  if (h.count() == 0) return kNaN;
  double ns = 0;
  switch (stat) {
    case Stat::kP50: ns = static_cast<double>(h.quantile(0.5)); break;
    case Stat::kP99: ns = static_cast<double>(h.quantile(0.99)); break;
    case Stat::kP999: ns = static_cast<double>(h.quantile(0.999)); break;
    case Stat::kTimingMax: ns = static_cast<double>(h.max()); break;
    default: ns = h.mean(); break;
  }
  return ns * 1e-9;
}
}  // namespace

void Measurements::Accumulator::sample(std::int64_t k) noexcept {
  if (k < first_tick || k > last_tick) return;
  const double v = expr.evaluate();
  if (config->stat == Stat::kSettlingTime) settle.sample(static_cast<double>(k) / rate, v);
  if (!std::isfinite(v)) nonfinite = true;
  ++n;
  sum += v;
  sumsq += v * v;
  max = std::max(max, v);
  min = std::min(min, v);
  max_abs = std::max(max_abs, std::abs(v));
  last = v;
}

double Measurements::Accumulator::result() const noexcept {
  if (n == 0 || nonfinite) return kNaN;
  switch (config->stat) {
    case Stat::kFinal: return last;
    case Stat::kMax: return max;
    case Stat::kMin: return min;
    case Stat::kMean: return sum / static_cast<double>(n);
    case Stat::kRms: return std::sqrt(sumsq / static_cast<double>(n));
    case Stat::kSettlingTime: return settle.result();
    default: return max_abs;
  }
}

Measurements::Measurements(const Scenario& scenario, const SignalGraph& graph, const double* t)
    : scenario_(scenario), t_(t) {
  // Derived values read signals and t, never another derived value.
  derived_values_.assign(scenario.derived.size(), 0.0);
  for (const auto& d : scenario.derived) derived_.push_back(compile_expression(d.expr, d.src, graph, false));
  for (const auto& e : scenario.expectations) expectations_.push_back(compile(e, graph));
  for (const auto& e : scenario.metrics) metrics_.push_back(compile(e, graph));
  for (const auto& c : scenario.stop_if) {
    Stop stop;
    stop.when = compile_expression(c.when, c.when_src, graph, true);
    for (const auto& cmp : stop.when.comparisons()) {
      stop.tests.push_back(compile_expression(cmp.text, c.when_src, graph, true));
      stop.subjects.push_back(compile_expression(cmp.subject, c.when_src, graph, true));
    }
    stop.held.assign(stop.tests.size(), 0.0);
    stop.values.assign(stop.tests.size(), 0.0);
    stop.first_tick = tick_at(c.after, scenario.rate_hz);
    stops_.push_back(std::move(stop));
  }
}

Expression Measurements::compile_expression(const std::string& text, const Source& where, const SignalGraph& graph,
                                            bool derived) const {
  try {
    return Expression::compile(text, [&](std::string_view n) -> std::optional<ExprBinding> {
      if (n == "t") return ExprBinding{t_, 1};
      if (n.starts_with("derived.")) {
        if (!derived) return std::nullopt;  // derived values never read one another
        for (std::size_t i = 0; i < derived_.size(); ++i) {
          if (n.substr(8) == scenario_.derived[i].name) return ExprBinding{&derived_values_[i], 1};
        }
        return std::nullopt;
      }
      return graph.resolve(n);
    });
  } catch (const ExprError& err) {
    where.fail("in '" + text + "' at column " + std::to_string(err.column()) + ": " + err.what() +
               " (signals: " + graph.signal_list() + ", and t)");
  }
}

int Measurements::stop_condition(std::int64_t k) noexcept {
  for (std::size_t i = 0; i < stops_.size(); ++i) {
    if (k < stops_[i].first_tick) continue;
    const double v = stops_[i].when.evaluate();
    if (v != 0.0 && !std::isnan(v)) return static_cast<int>(i);
  }
  return -1;
}

void Measurements::capture_stop(int i) noexcept {
  Stop& s = stops_[static_cast<std::size_t>(i)];
  for (std::size_t j = 0; j < s.tests.size(); ++j) {
    s.held[j] = s.tests[j].evaluate();
    s.values[j] = s.subjects[j].evaluate();
  }
}

std::string Measurements::stop_values(int i) const {
  const Stop& s = stops_[static_cast<std::size_t>(i)];
  std::string out;
  for (std::size_t j = 0; j < s.tests.size(); ++j) {
    if (s.held[j] != 1.0) continue;
    if (!out.empty()) out += ", ";
    out += s.when.comparisons()[j].subject + " = " + format_double(s.values[j]);
  }
  return out;
}

std::pair<std::string, double> Measurements::stop_subject(int i) const {
  const Stop& s = stops_[static_cast<std::size_t>(i)];
  for (std::size_t j = 0; j < s.tests.size(); ++j) {
    if (s.held[j] == 1.0) return {s.when.comparisons()[j].subject, s.values[j]};
  }
  return {"", kNaN};
}

Measurements::Accumulator Measurements::compile(const ExpectationConfig& e, const SignalGraph& graph) {
  Accumulator acc;
  acc.config = &e;
  acc.max = -std::numeric_limits<double>::infinity();
  acc.min = std::numeric_limits<double>::infinity();
  if (e.timing_source != TimingSource::kNone) {
    if (e.timing_source == TimingSource::kTask) {
      for (const auto& task : graph.tasks()) {
        if (task->config.instance == e.timing) acc.task = task.get();
      }
      if (acc.task == nullptr) {
        e.metric_src.fail("unknown timing '" + e.timing +
                          "' (use wakeup, tick, plant, a task name, deadline_misses or skipped_releases)");
      }
    }
    acc.first_tick = 1;  // never sampled
    acc.last_tick = 0;
    return acc;
  }
  acc.expr = compile_expression(e.metric, e.metric_src, graph, true);
  acc.first_tick = tick_at(e.t0, scenario_.rate_hz);
  acc.last_tick = static_cast<std::int64_t>(std::floor(e.t1 * scenario_.rate_hz + 1e-6));
  acc.rate = scenario_.rate_hz;
  acc.settle = SettlingTime(e.band, e.t0);
  return acc;
}

void Measurements::sample(std::int64_t k) noexcept {
  for (std::size_t i = 0; i < derived_.size(); ++i) derived_values_[i] = derived_[i].evaluate();
  for (auto& a : expectations_) a.sample(k);
  for (auto& a : metrics_) a.sample(k);
}

std::vector<ExpectationResult> Measurements::results(const std::vector<Accumulator>& accs, bool complete,
                                                     std::int64_t ticks_run, const SignalGraph& graph,
                                                     const TimingAccounts& timing) const {
  std::vector<ExpectationResult> out;
  for (const auto& a : accs) {
    const ExpectationConfig& c = *a.config;
    ExpectationResult e;
    e.config = c;
    e.samples = a.n;
    const bool is_timing = c.timing_source != TimingSource::kNone;
    switch (c.timing_source) {
      case TimingSource::kNone: e.measured = a.result(); break;
      case TimingSource::kDeadlineMisses: e.measured = static_cast<double>(timing.deadline_misses); break;
      case TimingSource::kSkippedReleases: e.measured = static_cast<double>(timing.skipped_releases); break;
      case TimingSource::kWakeup: e.measured = histogram_stat(timing.wakeup, c.stat); break;
      case TimingSource::kTick: e.measured = histogram_stat(timing.tick, c.stat); break;
      case TimingSource::kPlant: e.measured = histogram_stat(graph.plant().timing, c.stat); break;
      case TimingSource::kTask: e.measured = histogram_stat(a.task->timing, c.stat); break;
    }
    switch (c.bound) {
      case ExpectationConfig::Bound::kBelow: e.pass = e.measured < c.limit; break;
      case ExpectationConfig::Bound::kAbove: e.pass = e.measured > c.limit; break;
      case ExpectationConfig::Bound::kNone: e.pass = true; break;
    }
    if (!std::isfinite(e.measured)) e.pass = false;
    if (!complete) e.pass = e.pass && !is_timing && a.last_tick < ticks_run;
    out.push_back(e);
  }
  return out;
}

std::vector<ExpectationResult> Measurements::expectations(bool complete, std::int64_t ticks_run,
                                                          const SignalGraph& graph,
                                                          const TimingAccounts& timing) const {
  return results(expectations_, complete, ticks_run, graph, timing);
}

std::vector<ExpectationResult> Measurements::metrics(bool complete, std::int64_t ticks_run, const SignalGraph& graph,
                                                     const TimingAccounts& timing) const {
  return results(metrics_, complete, ticks_run, graph, timing);
}

}  // namespace omniexec
