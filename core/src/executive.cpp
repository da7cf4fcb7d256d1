// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "executive.hpp"

#include <algorithm>
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <mutex>
#include <sstream>
#include <thread>

#include "event_log.hpp"

#include "log_layout.hpp"
#include "measurements.hpp"
#include "omniexec/format.hpp"
#include "omniexec/scratch.hpp"
#include "recorder.hpp"
#include "signal_graph.hpp"
#include "timeline.hpp"

namespace omniexec {

struct Executive::Impl {
  Scenario scenario;
  ExecutiveOptions options;
  std::unique_ptr<SignalGraph> graph;
  std::unique_ptr<Measurements> measurements;
  std::unique_ptr<LogLayout> log;
  std::unique_ptr<Timeline> timeline;
  std::unique_ptr<Recorder> recorder;
  std::unique_ptr<Clock> clock;
  RealtimeReport rt_report;
  TimingAccounts timing;
  std::int64_t consecutive_misses = 0;
  std::uint64_t dropped_rows = 0;
  // operator new calls inside tick(), on the tick thread (omniexec/scratch.hpp)
  std::uint64_t tick_heap_allocations = 0;
  std::uint64_t tick_scratch_allocations = 0;
  std::int64_t tick = 0;
  std::int64_t n_ticks = 0;  // advancing ticks
  double t = 0;              // the time of the current tick: `t` in expressions
  double period = 0;
  bool started = false;
  bool clock_started = false;
  bool failed = false;
  bool finished = false;
  bool interrupted = false;
  int stop_signal = 0;
  std::string error;
  /// Why the run failed on the tick (finish() turns it into `error`).
  enum class Failure { kNone, kPlant, kNonFiniteTask, kNonFinitePlant, kLog, kStop } failure = Failure::kNone;
  std::int64_t fault_tick = 0;     // tick of the failure
  std::int64_t fault_index = -1;   // bus index of the first non-finite value
  double fault_value = 0;
  const Instance* fault_source = nullptr;
  int stop_index = -1;  // kStop: the stop condition that held
  std::int64_t wall_start_ns = 0, wall_end_ns = 0;
  // Events (event_log.hpp): recorded on the tick, written to events.csv and
  // handed to options.on_event off the tick (the virtual-time run loop
  // between ticks; with a paced clock a thread of its own), in order.
  std::unique_ptr<EventLog> events;
  std::mutex events_mutex;           // the consumer side
  std::size_t events_flushed = 0;
  int events_fd = -1;
  std::string events_path, events_error;
  std::thread events_thread;
  std::atomic<bool> events_thread_stop{false};
  // Supervisors (category "supervisor"): other tasks' non-finite outputs are
  // contained and handed to them instead of failing the run.
  std::vector<Instance*> supervisors;
  std::int64_t contained_steps = 0;  // task steps whose outputs were set back
  std::int64_t contained_first_tick = -1;
  std::string contained_first;       // "task controller (plugin x) wrote s.f.x = nan" (finish())
  const Instance* contained_source = nullptr;
  std::int64_t contained_index = -1;
  double contained_value = 0;
  std::function<void(const EventText&)> on_event;
  TickObserver* observer = nullptr;  // not owned
  std::int64_t last_tick_ns = 0;     // compute time of the previous tick
  std::int64_t last_wakeup_ns = 0;   // paced clocks: wake-up latency of this tick

  /// Real-time: remember the first non-finite value of `source`'s outputs.
  void note_nonfinite(Failure kind, const Instance& source, std::int64_t k) noexcept {
    failure = kind;
    fault_tick = k;
    fault_source = &source;
    fault_index = source.outputs_guard.first_bad(graph->bus());
    fault_value = fault_index >= 0 ? graph->bus()[fault_index] : 0.0;
  }
  void count_allocations(const ThreadAllocationCounts& before) noexcept {
    const ThreadAllocationCounts now = thread_allocation_counts();
    tick_heap_allocations += now.heap - before.heap;
    tick_scratch_allocations += now.scratch - before.scratch;
  }
  /// The error text of `failure` (non-real-time).
  std::string failure_text() const;
  /// Real-time: a task's outputs were not finite and a supervisor runs:
  /// put back the last good ones, record the event, tell the supervisors.
  void contain(Instance& inst, std::int64_t k) noexcept;
  /// Non-real-time: write the events published since the last call.
  void flush_events();
};

void Executive::Impl::contain(Instance& inst, std::int64_t k) noexcept {
  double* bus = graph->bus();
  const std::int64_t index = inst.outputs_guard.first_bad(bus);
  const double value = index >= 0 ? bus[index] : 0.0;
  const SignalSlot* slot = graph->slot_at(index);
  const char* signal = slot != nullptr ? slot->name.c_str() : "";
  inst.restore_outputs(bus);
  ++contained_steps;
  if (contained_first_tick < 0) {
    contained_first_tick = k;
    contained_source = &inst;
    contained_index = index;
    contained_value = value;
  }
  if (!inst.faulty) {  // one event per run of faulty steps (and one when it ends)
    inst.faulty = true;
    Event e;
    e.kind = "output";
    e.from = "finite";
    e.to = "non_finite";
    e.reason = signal;
    e.value = value;
    inst.events->emit(e);
  }
  const Fault f{inst.config.instance.c_str(), signal, value, k};
  for (Instance* s : supervisors) s->task->fault(f);
}

void Executive::Impl::flush_events() {
  std::lock_guard<std::mutex> lock(events_mutex);
  const std::size_t n = events->published();
  for (; events_flushed < n; ++events_flushed) {
    const EventText e = events->text(events_flushed);
    if (events_fd >= 0 && events_error.empty()) {
      const std::string line = EventLog::csv_line(e);
      std::size_t done = 0;
      while (done < line.size()) {
        const ssize_t w = ::write(events_fd, line.data() + done, line.size() - done);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) {
          events_error = events_path + ": " + std::strerror(w < 0 ? errno : ENOSPC) +
                         " (the event log could not be written)";
          break;
        }
        done += static_cast<std::size_t>(w);
      }
    }
    if (on_event) on_event(e);
  }
}

std::string Executive::Impl::failure_text() const {
  const std::string at = "at t = " + format_double(static_cast<double>(fault_tick) / scenario.rate_hz) + " s";
  switch (failure) {
    case Failure::kNone:
      return "";
    case Failure::kPlant:
      return "plant failed " + at + ": " + graph->plant().plant->failure_reason();
    case Failure::kLog:
      return "the log could not be written, run stopped " + at + ": " + recorder->error();
    case Failure::kStop: {
      const StopCondition& c = scenario.stop_if[static_cast<std::size_t>(stop_index)];
      std::string text = "stop condition '" + c.name + "' (" + c.when + ") held " + at;
      const std::string values = measurements->stop_values(stop_index);
      if (!values.empty()) text += ": " + values;
      return text + " (" + c.src.where + ")";
    }
    case Failure::kNonFiniteTask:
    case Failure::kNonFinitePlant:
      return "non-finite output " + at + ": " + fault_source->describe() + " wrote " +
             graph->bus_name(fault_index) + " = " + format_double(fault_value) +
             " (a NaN or infinity where the signal declares none; the run stops at the first one)";
  }
  return "";
}

RealtimeOptions realtime_options(const RealtimeConfig& c) {
  RealtimeOptions o;
  o.priority = c.priority;
  o.cpu = c.cpu;
  o.lock_memory = c.lock_memory;
  o.prefault_heap_bytes = static_cast<std::size_t>(c.prefault_heap_mb * 1024 * 1024);
  return o;
}

Executive::Executive(Scenario scenario, PluginLoader& loader, ExecutiveOptions options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.options = options;
  m.scenario = std::move(scenario);
  const Scenario& s = m.scenario;
  m.period = 1.0 / s.rate_hz;
  m.clock = make_clock(to_string(s.clock), s.realtime.scale);
  m.n_ticks = static_cast<std::int64_t>(std::llround(s.duration * s.rate_hz));
  m.graph = std::make_unique<SignalGraph>(s, loader, options.check_finite);
  m.measurements = std::make_unique<Measurements>(s, *m.graph, &m.t);
  m.log = std::make_unique<LogLayout>(s, *m.graph);
  m.events = std::make_unique<EventLog>(kEventCapacity, &m.tick, &m.t);
  m.graph->configure(loader, m.events.get());
  for (const auto& t : m.graph->tasks()) {
    t->events = m.events->sink_for(t->config.instance);
    if (t->supervisor) m.supervisors.push_back(t.get());
  }
  if (!m.supervisors.empty()) {
    for (const auto& t : m.graph->tasks()) {
      std::size_t n = 0;
      for (const auto& r : t->output_ranges) n += r.n;
      t->last_good.assign(n, 0.0);
    }
  }
  m.timeline = std::make_unique<Timeline>(s, *m.graph);
}

Executive::~Executive() {
  if (impl_ && impl_->started && !impl_->finished) {
    try {
      finish();
    } catch (...) {
    }
  }
}

const Scenario& Executive::scenario() const { return impl_->scenario; }

std::vector<std::string> Executive::task_order() const {
  std::vector<std::string> out;
  for (const auto& t : impl_->graph->tasks()) out.push_back(t->config.instance);
  return out;
}

std::vector<std::string> Executive::log_columns() const { return impl_->log->columns(); }

std::int64_t Executive::current_tick() const { return impl_->tick; }
std::int64_t Executive::total_ticks() const { return impl_->n_ticks + 1; }

void Executive::set_tick_observer(TickObserver* observer) noexcept { impl_->observer = observer; }

void Executive::set_event_handler(std::function<void(const EventText&)> handler) {
  std::lock_guard<std::mutex> lock(impl_->events_mutex);
  impl_->on_event = std::move(handler);
}

bool Executive::signal_type(const std::string& name, SignalType& type) const {
  const SignalSlot* s = impl_->graph->find(name);
  if (s == nullptr) return false;
  type = s->type;
  return true;
}

double Executive::rate_hz() const { return impl_->scenario.rate_hz; }

const double* Executive::signal_data(const std::string& name) const {
  const SignalSlot* s = impl_->graph->find(name);
  return s ? impl_->graph->bus() + s->offset : nullptr;
}

std::string Executive::describe_wiring() const {
  const Impl& m = *impl_;
  const Scenario& s = m.scenario;
  const SignalGraph& g = *m.graph;
  std::ostringstream o;
  o << "scenario " << s.name << " (" << s.file << "): " << s.duration << " s at " << s.rate_hz << " Hz, seed "
    << s.seed << ", clock " << to_string(s.clock) << "\n";
  o << "plant: " << g.plant().config.plugin << " " << g.plant().lib->descriptor().version << "\n";
  if (s.has_model) {
    o << "control model: " << s.model_file;
    for (const auto& mm : s.mismatch) {
      o << (&mm == &s.mismatch.front() ? ", mismatch " : ", ") << mm.key << " "
        << (mm.error >= 0 ? "+" : "") << format_double(100.0 * mm.error) << " %"
        << (mm.sigma > 0 ? " (drawn, sigma " + format_double(100.0 * mm.sigma) + " %)" : "");
    }
    o << "\n";
  }
  o << "tasks in execution order:\n";
  for (const auto& t : g.tasks()) {
    o << "  " << t->config.instance << ": " << t->config.plugin << " " << t->lib->descriptor().version << " at "
      << format_double(s.rate_hz / static_cast<double>(t->divisor)) << " Hz (every " << t->divisor << " ticks)\n";
  }
  o << "signals:\n" << g.describe_signals();
  o << "timeline events: " << s.timeline.size() << ", expectations: " << s.expectations.size()
    << ", metrics: " << s.metrics.size() << ", log columns: " << m.log->columns().size() << " every "
    << m.log->divisor() << " ticks\n";
  return o.str();
}

void Executive::start(const std::string& log_path) {
  Impl& m = *impl_;
  SignalGraph& g = *m.graph;
  // Activation may still refuse (ConfigError or any exception): bad input,
  // reported like a refused configure(), with the plugin's place.
  const Instance* activating = &g.plant();
  try {
    StepContext ctx;
    ctx.dt = m.period;
    g.plant().plant->activate(ctx);
    for (const auto& t : g.tasks()) {
      activating = t.get();
      ctx.dt = t->dt;
      t->task->activate(ctx);
    }
    for (auto& slot : g.swaps()) {
      if (slot->task) slot->task->activate(ctx);
    }
  } catch (const std::exception& e) {
    g.deactivate_all();
    activating->config.src.fail("plugin " + activating->config.plugin + " refused to activate: " + e.what());
  }
  g.copy_delayed();
  if (!m.supervisors.empty()) {
    for (const auto& t : g.tasks()) t->save_outputs(g.bus());
  }
  if (!log_path.empty() && m.scenario.record.enabled) {
    try {
      m.recorder = std::make_unique<Recorder>(log_path, m.log->columns(), 1 << 14);
      // events.csv beside the log: written as events come, whole lines.
      m.events_path = (std::filesystem::path(log_path).parent_path() / "events.csv").string();
      m.events_fd = ::open(m.events_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
      const char* header = EventLog::csv_header();
      if (m.events_fd < 0 || ::write(m.events_fd, header, std::strlen(header)) !=
                                 static_cast<ssize_t>(std::strlen(header))) {
        throw std::runtime_error(m.events_path + ": " + std::strerror(errno) + " (cannot write the event log)");
      }
    } catch (...) {
      if (m.events_fd >= 0) ::close(m.events_fd);
      m.events_fd = -1;
      if (m.recorder) m.recorder->close();
      g.deactivate_all();
      throw;
    }
  }
  if (m.clock->paced()) {
    m.rt_report = apply_realtime(realtime_options(m.scenario.realtime));
    if (m.scenario.require_realtime && !m.rt_report.all_granted()) {
      std::string why;
      for (const auto& r : m.rt_report.refusals) why += "\n  " + r;
      g.deactivate_all();
      if (m.recorder) m.recorder->close();
      throw ScenarioError(m.scenario.file + ": require_realtime is true but the system refused:" + why);
    }
  }
  if (m.clock->paced()) {
    // Events leave the process off the tick thread, at most 20 ms late.
    m.events_thread = std::thread([&m] {
      while (!m.events_thread_stop.load(std::memory_order_acquire)) {
        m.flush_events();
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    });
  }
  m.started = true;
  m.wall_start_ns = monotonic_ns();
}

bool Executive::tick() noexcept {
  Impl& m = *impl_;
  if (!m.started || m.finished || m.failed || m.tick > m.n_ticks) return false;
  // The log cannot be written any more (full disk, size limit): end the run
  // rather than run on without a record.
  if (m.recorder && m.recorder->failed()) {
    m.failure = Impl::Failure::kLog;
    m.fault_tick = m.tick;
    m.failed = true;
    return false;
  }
  SignalGraph& g = *m.graph;
  const std::int64_t k = m.tick;
  const std::int64_t tick_start = monotonic_ns();
  const ThreadAllocationCounts allocations_before = thread_allocation_counts();
  m.t = static_cast<double>(k) / m.scenario.rate_hz;

  // 1. timeline
  m.timeline->apply(k, m.t);

  // 2. tasks in dataflow order. One clock read per task: each task's time
  // runs from the previous reading to its own.
  std::int64_t t_prev = monotonic_ns();
  for (const auto& tp : g.tasks()) {
    Instance& inst = *tp;
    if (k % inst.divisor != 0) continue;
    inst.task->step(StepContext{k, m.t, inst.dt});
    // A non-finite output fails the run at this tick: the rest of the tick
    // (its log row included) still runs, the plant does not advance. With a
    // supervisor, another task's non-finite output is contained instead:
    // its last good outputs are put back and the supervisors are told.
    if (!inst.outputs_guard.ok(g.bus())) {
      if (!m.supervisors.empty() && !inst.supervisor) {
        m.contain(inst, k);
      } else if (m.failure == Impl::Failure::kNone) {
        m.note_nonfinite(Impl::Failure::kNonFiniteTask, inst, k);
      }
    } else if (!m.supervisors.empty()) {
      inst.save_outputs(g.bus());
      if (inst.faulty) {
        inst.faulty = false;
        Event e;
        e.kind = "output";
        e.from = "non_finite";
        e.to = "finite";
        e.value = std::numeric_limits<double>::quiet_NaN();
        inst.events->emit(e);
      }
    }
    const std::int64_t t_now = monotonic_ns();
    inst.timing.record(t_now - t_prev);
    t_prev = t_now;
  }
  // Delayed inputs: the next tick reads the values as they are now.
  g.copy_delayed();

  // 3. derived values, expectations, metrics, stop conditions, log. A stop
  // condition that holds ends the run at this tick, as a failure does: the
  // log row is written, the plant does not advance.
  m.measurements->sample(k);
  if (m.failure == Impl::Failure::kNone) {
    if (const int stop = m.measurements->stop_condition(k); stop >= 0) {
      m.failure = Impl::Failure::kStop;
      m.fault_tick = k;
      m.stop_index = stop;
      m.measurements->capture_stop(stop);
    }
  }
  if (m.recorder && k % m.log->divisor() == 0) {
    if (double* row = m.recorder->begin_row()) {
      m.log->write_row(row, m.t, g.bus(), m.measurements->derived_values());
      m.recorder->commit_row();
    } else {
      ++m.dropped_rows;
    }
  }

  // Observer (e.g. the DDS bridge): reads the bus, writes nothing the run sees.
  if (m.observer != nullptr) {
    const TickInfo info{k, m.t, m.last_tick_ns, m.last_wakeup_ns, m.timing.deadline_misses, t_prev};
    m.observer->on_tick(info);
  }

  // 4. plant
  if (m.failure == Impl::Failure::kNone && k < m.n_ticks) {
    Instance& plant = g.plant();
    const std::int64_t t0 = monotonic_ns();
    const bool ok = plant.plant->advance(StepContext{k, m.t, m.period});
    plant.timing.record(monotonic_ns() - t0);
    if (!ok) {
      m.failure = Impl::Failure::kPlant;
      m.fault_tick = k;
    } else if (!plant.outputs_guard.ok(g.bus())) {
      m.note_nonfinite(Impl::Failure::kNonFinitePlant, plant, k);
    }
  }
  m.count_allocations(allocations_before);
  m.last_tick_ns = monotonic_ns() - tick_start;
  m.timing.tick.record(m.last_tick_ns);
  ++m.tick;
  if (m.failure != Impl::Failure::kNone) {
    m.failed = true;
    return false;
  }
  return m.tick <= m.n_ticks;
}

void Executive::run(const std::atomic<int>* stop) {
  Impl& m = *impl_;
  // The release grid starts here, so nothing between start() and run()
  // (printing, say) can make the first tick late.
  if (!m.clock_started) {
    m.clock->start(m.period);
    m.clock_started = true;
  }
  auto stop_requested = [&] {
    if (stop == nullptr) return false;
    if (int sig = stop->load(std::memory_order_relaxed); sig != 0) {
      m.interrupted = true;
      m.stop_signal = sig;
      return true;
    }
    return false;
  };
  const bool paced = m.clock->paced();
  while (m.tick <= m.n_ticks && !m.failed) {
    if (stop_requested()) break;
    if (!paced) {
      // Virtual time: never drop a row; wait for the writer between ticks (the
      // recorder's, and a tick observer's such as the DDS bridge). A writer
      // that failed never drains: tick() then ends the run.
      if (m.recorder && m.tick % m.log->divisor() == 0) {
        while (m.recorder->full() && !m.recorder->failed() && !stop_requested()) {
          std::this_thread::sleep_for(std::chrono::microseconds(200));
        }
      }
      while (m.observer != nullptr && m.observer->backlogged() && !stop_requested()) {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
      const bool more = !m.interrupted && tick();
      if (m.events->published() != m.events_flushed) m.flush_events();
      if (!more) break;
      continue;
    }
    m.last_wakeup_ns = m.clock->wait_release();
    m.timing.wakeup.record(m.last_wakeup_ns);
    const bool more = tick();
    if (m.clock->finish_tick(monotonic_ns())) {
      ++m.timing.deadline_misses;
      ++m.consecutive_misses;
      if (m.scenario.realtime.overrun == RealtimeConfig::Overrun::kAbort &&
          m.consecutive_misses >= m.scenario.realtime.abort_after) {
        m.error = "aborted after " + std::to_string(m.consecutive_misses) +
                  " consecutive deadline misses at t = " + format_double(m.t) +
                  " s (realtime.overrun: abort, abort_after: " + std::to_string(m.scenario.realtime.abort_after) + ")";
        break;
      }
    } else {
      m.consecutive_misses = 0;
    }
    if (!more) break;
  }
}

const RealtimeReport& Executive::realtime_report() const { return impl_->rt_report; }

std::vector<std::string> Executive::swap_refusals() const {
  std::vector<std::string> out;
  for (const auto& slot : impl_->graph->swaps()) {
    if (!slot->refused.empty()) {
      out.push_back(slot->config.src.key + ": swap of task '" + slot->config.instance + "' to " + slot->config.plugin +
                    " refused, the task keeps its plugin: " + slot->refused);
    }
  }
  return out;
}

RunSummary Executive::finish() {
  Impl& m = *impl_;
  SignalGraph& g = *m.graph;
  RunSummary r;
  if (!m.finished) {
    m.wall_end_ns = monotonic_ns();
    if (m.failed) m.error = m.failure_text();
    if (m.events_thread.joinable()) {
      m.events_thread_stop.store(true, std::memory_order_release);
      m.events_thread.join();
    }
    m.flush_events();  // before deactivate: the plugins' strings are still loaded
    if (m.events_fd >= 0) {
      if (::close(m.events_fd) != 0 && m.events_error.empty()) {
        m.events_error = m.events_path + ": " + std::strerror(errno) + " (the event log could not be written)";
      }
      m.events_fd = -1;
    }
    if (m.error.empty()) m.error = m.events_error;
    g.deactivate_all();
    if (m.recorder && !m.recorder->close() && m.error.empty()) m.error = m.recorder->error();
    m.finished = true;
  }
  m.timing.skipped_releases = m.clock->skipped();
  r.interrupted = m.interrupted;
  r.signal = m.stop_signal;
  r.error = m.error;
  r.ticks = m.tick;
  r.sim_time_s = m.tick > 0 ? static_cast<double>(std::min(m.tick - 1, m.n_ticks)) / m.scenario.rate_hz : 0.0;
  if (m.tick > m.n_ticks) r.sim_time_s = m.scenario.duration;
  r.wall_time_s = static_cast<double>(m.wall_end_ns - m.wall_start_ns) * 1e-9;
  r.deadline_misses = m.timing.deadline_misses;  // always 0 in simulated time: no deadlines
  r.skipped_releases = m.timing.skipped_releases;
  r.clock = m.clock->name();
  r.paced = m.clock->paced();
  r.realtime = m.rt_report;
  if (m.recorder) {
    r.log_rows = m.recorder->rows_written();
    r.log_path = m.recorder->path();
  }
  r.log_rows_dropped = m.dropped_rows;
  r.tick_heap_allocations = m.tick_heap_allocations;
  r.tick_scratch_allocations = m.tick_scratch_allocations;
  r.param_events_refused = m.timeline->param_refused();
  for (std::size_t i = 0; i < m.events->published(); ++i) r.events.push_back(m.events->text(i));
  r.events_dropped = m.events->dropped();
  r.events_path = m.events_path;
  r.supervised = !m.supervisors.empty();
  r.contained_faults = m.contained_steps;
  if (m.contained_source != nullptr) {
    r.first_contained_fault = m.contained_source->describe() + " wrote " + g.bus_name(m.contained_index) + " = " +
                              format_double(m.contained_value) + " at t = " +
                              format_double(static_cast<double>(m.contained_first_tick) / m.scenario.rate_hz) + " s";
  }
  if (m.failure == Impl::Failure::kStop) {
    const StopCondition& c = m.scenario.stop_if[static_cast<std::size_t>(m.stop_index)];
    const auto [subject, value] = m.measurements->stop_subject(m.stop_index);
    r.stopped_by = StopReport{c.name, c.when, subject, value, static_cast<double>(m.fault_tick) / m.scenario.rate_hz,
                              m.fault_tick, c.src.where};
  }
  const bool complete = !m.failed && !m.interrupted && m.error.empty();
  r.expectations = m.measurements->expectations(complete, m.tick, g, m.timing);
  if (r.supervised && !m.scenario.expect_faults) {
    // A fault the supervisor contained is still a fault: a scenario that
    // does not expect one (expect_faults) fails on it.
    ExpectationResult e;
    e.config.name = "no_contained_faults";
    e.config.metric = "task steps with a non-finite output (contained by the supervisor)";
    e.config.stat = Stat::kCount;
    e.config.bound = ExpectationConfig::Bound::kBelow;
    e.config.limit = 0.5;
    e.config.src.where = "the scenario has a supervisor and no expect_faults: true";
    e.config.t1 = m.scenario.duration;
    e.measured = static_cast<double>(m.contained_steps);
    e.samples = m.tick;
    if (!r.first_contained_fault.empty()) e.config.metric += "; first: " + r.first_contained_fault;
    e.pass = m.contained_steps == 0;
    r.expectations.push_back(e);
  }
  r.metrics = m.measurements->metrics(complete, m.tick, g, m.timing);
  r.ok = complete && std::all_of(r.expectations.begin(), r.expectations.end(),
                                 [](const ExpectationResult& e) { return e.pass; });
  for (std::size_t i = 0; i < g.swaps().size(); ++i) {
    const SwapSlot& slot = *g.swaps()[i];
    SwapReport sr;
    sr.task = slot.config.instance;
    sr.plugin = slot.config.plugin;
    sr.done = slot.done;
    sr.refused = slot.refused;
    for (const auto& ev : m.scenario.timeline) {
      if (ev.kind == TimelineEvent::Kind::kSwap && ev.swap == i) sr.at = ev.at;
    }
    r.swaps.push_back(sr);
  }
  for (const auto& t : g.tasks()) {
    std::string plugins = t->config.plugin;
    for (const auto& slot : g.swaps()) {
      if (slot->done && slot->config.instance == t->config.instance) plugins += ">" + slot->config.plugin;
    }
    r.timing.push_back({t->config.instance, plugins, m.scenario.rate_hz / static_cast<double>(t->divisor), t->timing});
  }
  r.timing.push_back({"plant", g.plant().config.plugin, m.scenario.rate_hz, g.plant().timing});
  r.timing.push_back({"tick", "", m.scenario.rate_hz, m.timing.tick});
  if (m.clock->paced()) r.timing.push_back({"wakeup", "", m.scenario.rate_hz, m.timing.wakeup});
  return r;
}

}  // namespace omniexec
