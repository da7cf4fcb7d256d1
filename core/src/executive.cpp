// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "executive.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "clock.hpp"
#include "omniexec/scratch.hpp"
#include "expr.hpp"
#include "json.hpp"
#include "params.hpp"
#include "port_table.hpp"
#include "recorder.hpp"

namespace omniexec {
namespace {

constexpr const char* kScenarioProducer = "scenario";

struct SignalSlot {
  std::string name;
  SignalType type;
  std::size_t offset = 0;  // in doubles, into bus_
  std::string producer;    // "scenario", "plant" or a task name
  std::string producer_port;
  std::vector<std::string> consumers;  // "task.port"
  bool internal = false;   // storage for an unconnected optional input
};

struct Instance;

/// A replacement plugin waiting for its timeline swap (configured at load).
struct SwapSlot {
  std::shared_ptr<LoadedPlugin> lib;  // declared first: destroyed last
  std::unique_ptr<Task> task;         // after the swap: the plugin it replaced
  ParamSet params;
  PortTable ports;
  PluginConfig config;
  std::string refused;  // why configure() failed ("" = ready)
  bool done = false;
};

/// Parts of the bus (offsets and lengths in doubles) whose values must be
/// finite: the fields of a set of ports that declare no NaN meaning
/// (FieldInfo::nan). Fields with a NaN meaning may be NaN, never infinite.
struct FiniteGuard {
  struct Range {
    std::uint32_t offset = 0, n = 0;
  };
  std::vector<Range> finite;   // no NaN, no infinity
  std::vector<Range> no_inf;   // NaN allowed (it means something), no infinity

  void add(std::size_t slot_offset, SignalType type) {
    for (const auto& f : signal_type_info(type).fields) {
      auto& list = f.nan[0] == '\0' ? finite : no_inf;
      const auto off = static_cast<std::uint32_t>(slot_offset + f.offset);
      if (!list.empty() && list.back().offset + list.back().n == off) {
        list.back().n += f.count;  // contiguous with the previous field
      } else {
        list.push_back({off, f.count});
      }
    }
  }
  bool empty() const noexcept { return finite.empty() && no_inf.empty(); }

  // A double is NaN or infinite when its exponent bits are all ones. Adding
  // one to the exponent field carries into the sign bit exactly then, so
  // OR-ing (bits & exponent) + (1 << 52) over a range tests it with integer
  // operations that the compiler vectorises (no branch per element).
  static constexpr std::uint64_t kExp = 0x7FF0000000000000ull;
  static constexpr std::uint64_t kExpOne = 0x0010000000000000ull;
  static std::uint64_t bits(const double* p) noexcept {
    std::uint64_t b;
    std::memcpy(&b, p, sizeof b);
    return b;
  }
  static bool is_inf_bits(std::uint64_t b) noexcept { return (b & ~(1ull << 63)) == kExp; }

  /// Real-time: true when every guarded value is as declared.
  bool ok(const double* bus) const noexcept {
    std::uint64_t acc = 0;
    for (const Range& r : finite) {
      const double* p = bus + r.offset;
      for (std::uint32_t i = 0; i < r.n; ++i) acc |= (bits(p + i) & kExp) + kExpOne;
    }
    if ((acc >> 63) != 0) return false;
    for (const Range& r : no_inf) {
      for (std::uint32_t i = 0; i < r.n; ++i) {
        if (is_inf_bits(bits(bus + r.offset + i))) return false;
      }
    }
    return true;
  }
  /// Real-time: bus index of the first value that is not as declared, or -1.
  std::int64_t first_bad(const double* bus) const noexcept {
    std::int64_t best = -1;
    for (const Range& r : finite) {
      for (std::uint32_t i = 0; i < r.n; ++i) {
        if (!std::isfinite(bus[r.offset + i])) {
          const auto at = static_cast<std::int64_t>(r.offset + i);
          if (best < 0 || at < best) best = at;
          break;
        }
      }
    }
    for (const Range& r : no_inf) {
      for (std::uint32_t i = 0; i < r.n; ++i) {
        const auto at = static_cast<std::int64_t>(r.offset + i);
        if (is_inf_bits(bits(bus + r.offset + i)) && (best < 0 || at < best)) best = at;
      }
    }
    return best;
  }
};

struct Instance {
  std::shared_ptr<LoadedPlugin> lib;  // declared first: destroyed last
  std::unique_ptr<Task> task;
  std::unique_ptr<Plant> plant;
  PluginConfig config;
  ParamSet params;
  PortTable ports;
  std::int64_t divisor = 1;
  double dt = 0;
  Histogram timing;
  /// The plugin stepping now: config.plugin, or after a swap the swapped-in
  /// one's (a pointer, so the swap on the tick assigns no string).
  const std::string* running = nullptr;
  const std::string& task_plugin_now() const { return running ? *running : config.plugin; }
  FiniteGuard outputs_guard;  // this instance's outputs (tasks: after step; plant: after advance)
};

struct SetOp {
  double* dest;
  std::vector<double> values;  // preallocated
  std::vector<double> saved;   // pulses: values before the event
};

struct RtEvent {
  std::int64_t tick = 0;
  int phase = 1;  // 0 = pulse restore (before new sets at the same tick), 1 = set/param
  std::size_t order = 0;
  enum class Kind { kSet, kRestore, kParam, kSwap } kind = Kind::kSet;
  std::size_t swap = 0;  // kSwap: index into swaps
  std::size_t set_index = 0;  // into set_groups_ (kSet, kRestore)
  Instance* target = nullptr;
  std::string param;
  double value = 0;
};

struct Accumulator {
  Expression expr;
  bool timing = false;  // evaluated at the end from the timing accounting
  std::int64_t first_tick = 0, last_tick = 0;  // inclusive window in ticks
  std::int64_t n = 0;
  double sum = 0, sumsq = 0, max = -std::numeric_limits<double>::infinity(),
         min = std::numeric_limits<double>::infinity(), max_abs = 0, last = 0;
  bool nonfinite = false;
  bool settling = false;  // stat settling_time
  double rate = 1;        // base rate, Hz: tick k is at t = k / rate
  SettlingTime settle;

  void sample(std::int64_t k) noexcept {
    if (timing || k < first_tick || k > last_tick) return;
    const double v = expr.evaluate();
    if (settling) settle.sample(static_cast<double>(k) / rate, v);
    if (!std::isfinite(v)) nonfinite = true;
    ++n;
    sum += v;
    sumsq += v * v;
    max = std::max(max, v);
    min = std::min(min, v);
    max_abs = std::max(max_abs, std::abs(v));
    last = v;
  }
  double result(const std::string& stat) const {
    if (n == 0 || nonfinite) return std::numeric_limits<double>::quiet_NaN();
    if (stat == "final") return last;
    if (stat == "max") return max;
    if (stat == "min") return min;
    if (stat == "mean") return sum / static_cast<double>(n);
    if (stat == "rms") return std::sqrt(sumsq / static_cast<double>(n));
    if (stat == "settling_time") return settle.result();
    return max_abs;
  }
};

std::int64_t divisor_of(double base, double rate) {
  const double d = base / rate;
  const double r = std::round(d);
  if (r < 1 || std::abs(d - r) > 1e-9 * std::max(1.0, r)) return 0;
  return static_cast<std::int64_t>(r);
}

std::int64_t tick_at(double t, double rate) {
  // Times past any run (a run has at most 2^53 ticks) map to a tick that is
  // never reached, without overflowing the conversion.
  const double k = std::ceil(t * rate - 1e-6);
  return k < 9.1e18 ? static_cast<std::int64_t>(k) : std::numeric_limits<std::int64_t>::max();
}

}  // namespace

struct Executive::Impl {
  Scenario scenario;
  std::vector<std::unique_ptr<Instance>> tasks;  // execution order
  std::unique_ptr<Instance> plant;
  std::vector<SignalSlot> slots;
  std::vector<double> bus;
  std::vector<std::vector<SetOp>> set_groups;
  std::vector<std::unique_ptr<SwapSlot>> swaps;  // as Scenario::swaps
  std::vector<RtEvent> events;
  std::size_t next_event = 0;
  std::vector<Accumulator> expectations;
  std::vector<Accumulator> metrics;
  std::vector<Expression> derived;
  std::vector<double> derived_values;  // sized once: expressions bind to it
  std::vector<std::size_t> record_slots;  // slot indices recorded, in column order
  struct DelayCopy {
    std::size_t from, to, n;  // offsets into bus, in doubles
  };
  std::vector<DelayCopy> delay_copies;  // delayed inputs: signal -> previous-tick copy
  std::vector<std::string> columns;
  std::int64_t record_divisor = 1;
  std::unique_ptr<Recorder> recorder;
  std::unique_ptr<Clock> clock;
  RealtimeReport rt_report;
  Histogram wakeup_timing;
  std::int64_t deadline_misses = 0;
  std::int64_t consecutive_misses = 0;
  std::uint64_t dropped_rows = 0;
  // operator new calls inside tick(), on the tick thread (omniexec/scratch.hpp)
  std::uint64_t tick_heap_allocations = 0;
  std::uint64_t tick_scratch_allocations = 0;
  void count_allocations(const ThreadAllocationCounts& before) noexcept {
    const ThreadAllocationCounts now = thread_allocation_counts();
    tick_heap_allocations += now.heap - before.heap;
    tick_scratch_allocations += now.scratch - before.scratch;
  }
  std::int64_t param_refused = 0;  // timeline param events a plugin refused
  Histogram tick_timing;
  std::int64_t tick = 0;
  std::int64_t n_ticks = 0;  // advancing ticks
  double t = 0;
  double period = 0;
  bool started = false;
  bool clock_started = false;
  bool failed = false;
  /// Why the run failed on the tick (finish() turns it into `error`).
  enum class Failure { kNone, kPlant, kNonFiniteTask, kNonFinitePlant, kLog } failure = Failure::kNone;
  std::int64_t fault_tick = 0;       // tick of the failure
  std::int64_t fault_index = -1;     // bus index of the first non-finite value
  double fault_value = 0;
  const Instance* fault_source = nullptr;
  ExecutiveOptions options;
  bool finished = false;
  bool interrupted = false;
  int stop_signal = 0;
  std::string error;
  std::int64_t wall_start_ns = 0, wall_end_ns = 0;
  TickObserver* observer = nullptr;  // not owned
  std::int64_t last_tick_ns = 0;     // compute time of the previous tick
  std::int64_t last_wakeup_ns = 0;   // paced clocks: wake-up latency of this tick

  /// Real-time: remember the first non-finite value of `source`'s outputs.
  void note_nonfinite(Failure kind, const Instance& source, std::int64_t k) noexcept {
    failure = kind;
    fault_tick = k;
    fault_source = &source;
    fault_index = source.outputs_guard.first_bad(bus.data());
    fault_value = fault_index >= 0 ? bus[static_cast<std::size_t>(fault_index)] : 0.0;
  }
  /// "signal.field.component" of a bus index (non-real-time).
  std::string bus_name(std::int64_t index) const;
  /// The error text of `failure` (non-real-time).
  std::string failure_text() const;
  /// Every plugin's deactivate(): tasks, waiting swap replacements, plant.
  void deactivate_all() noexcept;

  SignalSlot* find_slot(const std::string& name) {
    for (auto& s : slots) {
      if (s.name == name && !s.internal) return &s;
    }
    return nullptr;
  }
  const Locator& loc() const { return scenario.locator; }
  Instance* find_instance(const std::string& name) {
    if (name == "plant") return plant.get();
    for (auto& t : tasks) {
      if (t->config.instance == name) return t.get();
    }
    return nullptr;
  }

  void build(PluginLoader& loader);
  void load(Instance& inst, PluginLoader& loader, bool is_plant);
  void wire();
  void order_tasks();
  void allocate_and_bind();
  void configure_all();
  void compile_events();
  void prepare_swaps(PluginLoader& loader);
  void compile_expectations();
  void compile_derived();
  void check_plots();
  void setup_record();
  std::optional<ExprBinding> resolve_name(std::string_view name);
};

void Executive::Impl::load(Instance& inst, PluginLoader& loader, bool is_plant) {
  const YAML::Node where_node =
      inst.config.node.IsMap() ? inst.config.node["plugin"] : inst.config.node;
  const std::string key = inst.config.key + (inst.config.node.IsMap() ? ".plugin" : "");
  try {
    inst.lib = loader.load(inst.config.plugin);
  } catch (const LoadError& e) {
    loc().fail(where_node, key, e.what());
  }
  const auto& d = inst.lib->descriptor();
  if (is_plant && d.kind != PluginKind::Plant) {
    loc().fail(where_node, key,
               "plugin '" + inst.config.plugin + "' is a " + d.category +
                   " (task) plugin; the plant needs a plant plugin");
  }
  if (!is_plant && d.kind != PluginKind::Task) {
    loc().fail(where_node, key,
               "plugin '" + inst.config.plugin + "' is a plant plugin; tasks need task plugins");
  }
  ParamSources src;
  src.scenario = &scenario.locator;
  src.key = inst.config.params_key;
  src.vehicle = scenario.vehicle.IsDefined() ? &scenario.vehicle : nullptr;
  src.vehicle_locator = &scenario.vehicle_locator;
  inst.params = validate_params(inst.lib->spec(), inst.config.plugin, inst.config.params, src);
  inst.divisor = divisor_of(scenario.rate_hz, inst.config.rate_hz);
  if (inst.divisor == 0) {
    const YAML::Node rn = inst.config.node.IsMap() ? inst.config.node["rate"] : inst.config.node;
    loc().fail(rn, inst.config.key + ".rate",
               "task '" + inst.config.instance + "' rate " + format_double(inst.config.rate_hz) +
                   " Hz does not divide the base rate " + format_double(scenario.rate_hz) +
                   " Hz (use base/n, e.g. " + format_double(scenario.rate_hz / 2) + " or " +
                   format_double(scenario.rate_hz / 4) + " Hz)");
  }
  inst.dt = static_cast<double>(inst.divisor) / scenario.rate_hz;
  inst.ports.set_owner((is_plant ? std::string("plant") : "task " + inst.config.instance) +
                     " (plugin " + inst.config.plugin + ")");
  for (std::size_t i = 0; i < inst.config.delayed.size(); ++i) {
    const std::string& port = inst.config.delayed[i];
    bool declared = false;
    for (const auto& p : inst.lib->spec().inputs()) declared = declared || p.name == port;
    if (!declared) {
      loc().fail(inst.config.node["delayed"][i], inst.config.key + ".delayed[" + std::to_string(i) + "]",
                 "plugin " + inst.config.plugin + " has no input port '" + port + "'");
    }
  }
  for (const auto& [port, sig] : inst.config.remap) {
    bool declared = false;
    for (const auto* list : {&inst.lib->spec().inputs(), &inst.lib->spec().outputs()}) {
      for (const auto& p : *list) declared = declared || p.name == port;
    }
    if (!declared) {
      loc().fail(inst.config.node["remap"][port], inst.config.key + ".remap." + port,
                 "plugin " + inst.config.plugin + " has no port '" + port + "'");
    }
  }
}

void Executive::Impl::build(PluginLoader& loader) {
  period = 1.0 / scenario.rate_hz;
  clock = make_clock(scenario.clock, scenario.realtime.scale);
  n_ticks = static_cast<std::int64_t>(std::llround(scenario.duration * scenario.rate_hz));
  plant = std::make_unique<Instance>();
  plant->config = scenario.plant;
  load(*plant, loader, true);
  for (const auto& tc : scenario.tasks) {
    auto inst = std::make_unique<Instance>();
    inst->config = tc;
    load(*inst, loader, false);
    tasks.push_back(std::move(inst));
  }
  wire();
  order_tasks();
  allocate_and_bind();
  compile_events();
  compile_derived();
  compile_expectations();
  setup_record();
  check_plots();
  configure_all();
  prepare_swaps(loader);
}


namespace {
bool is_delayed(const Instance& inst, const std::string& port) {
  return std::find(inst.config.delayed.begin(), inst.config.delayed.end(), port) !=
         inst.config.delayed.end();
}

std::string signal_of(const Instance& inst, const std::string& port) {
  auto it = inst.config.remap.find(port);
  return it == inst.config.remap.end() ? port : it->second;
}
}  // namespace

void Executive::Impl::prepare_swaps(PluginLoader& loader) {
  for (std::size_t i = 0; i < scenario.swaps.size(); ++i) {
    const PluginConfig& pc = scenario.swaps[i];
    auto slot = std::make_unique<SwapSlot>();
    slot->config = pc;
    Instance* old = find_instance(pc.instance);
    const YAML::Node where = pc.node["plugin"];
    try {
      slot->lib = loader.load(pc.plugin);
    } catch (const LoadError& e) {
      loc().fail(where, pc.key + ".plugin", e.what());
    }
    if (slot->lib->descriptor().kind != PluginKind::Task) {
      loc().fail(where, pc.key + ".plugin", "plugin '" + pc.plugin + "' is a plant plugin; a task swaps to a task plugin");
    }
    ParamSources src;
    src.scenario = &scenario.locator;
    src.key = pc.params_key;
    src.vehicle = scenario.vehicle.IsDefined() ? &scenario.vehicle : nullptr;
    src.vehicle_locator = &scenario.vehicle_locator;
    slot->params = validate_params(slot->lib->spec(), pc.plugin, pc.params, src);
    // The replacement produces exactly what the task produced, and reads only
    // what is there before the task's place in the order.
    const auto& old_out = old->lib->spec().outputs();
    const auto& new_out = slot->lib->spec().outputs();
    bool same = old_out.size() == new_out.size();
    for (const auto& o : old_out) {
      bool found = false;
      for (const auto& n : new_out) found = found || (n.name == o.name && n.type == o.type);
      same = same && found;
    }
    if (!same) {
      loc().fail(where, pc.key + ".plugin",
                 "plugin '" + pc.plugin + "' cannot replace task '" + pc.instance + "' (plugin " +
                     old->config.plugin + "): its output ports differ; a swap keeps the outputs");
    }
    std::size_t position = 0;
    for (std::size_t t = 0; t < tasks.size(); ++t) {
      if (tasks[t].get() == old) position = t;
    }
    slot->ports.set_owner("task " + pc.instance + " (plugin " + pc.plugin + ", swapped in)");
    for (const auto& p : slot->lib->spec().inputs()) {
      if (old->lib->spec().inputs().end() !=
          std::find_if(old->lib->spec().inputs().begin(), old->lib->spec().inputs().end(),
                       [&](const PortSpec& q) { return q.name == p.name && q.type == p.type; })) {
        // The same input: the same storage (signal, delayed copy or zeros).
        slot->ports.bind(p.name, p.type, true, old->ports.data(p.name, p.type, true),
                         old->ports.connected(p.name));
        continue;
      }
      SignalSlot* s = find_slot(signal_of(*old, p.name));
      if (s == nullptr || s->type != p.type) {
        loc().fail(where, pc.key + ".plugin",
                   "plugin '" + pc.plugin + "' input '" + p.name + "' has no signal of type " +
                       signal_type_info(p.type).name + " to read in this scenario");
      }
      bool before = !s->producer.starts_with("task ");
      for (std::size_t t = 0; t < position && !before; ++t) {
        before = "task " + tasks[t]->config.instance == s->producer;
      }
      if (!before) {
        loc().fail(where, pc.key + ".plugin",
                   "plugin '" + pc.plugin + "' input '" + p.name + "' reads signal '" + s->name +
                       "', produced by " + s->producer + " after task '" + pc.instance + "' in the order");
      }
      slot->ports.bind(p.name, p.type, true, bus.data() + s->offset, true);
    }
    for (const auto& p : new_out) {
      slot->ports.bind(p.name, p.type, false, old->ports.data(p.name, p.type, false), true);
    }
    ConfigContext ctx;
    ctx.instance = pc.instance;
    ctx.base_rate_hz = scenario.rate_hz;
    ctx.rate_hz = scenario.rate_hz / static_cast<double>(old->divisor);
    ctx.seed = scenario.seed;
    ctx.scenario_file = scenario.file;
    ctx.vehicle_file = scenario.vehicle_file;
    ctx.initial_state = &scenario.initial_state;
    try {
      slot->task = slot->lib->create_task();
      slot->task->configure(slot->params, slot->ports, ctx);
    } catch (const std::exception& e) {
      // Refused before the swap time: the old plugin keeps running.
      slot->refused = "plugin " + pc.plugin + " refused its configuration: " + e.what();
      slot->task.reset();
    }
    swaps.push_back(std::move(slot));
  }
}

void Executive::Impl::wire() {
  auto add_producer = [&](const std::string& name, SignalType type, const std::string& producer,
                          const std::string& port, const YAML::Node& node,
                          const std::string& key) {
    if (SignalSlot* s = find_slot(name)) {
      loc().fail(node, key,
                 "signal '" + name + "' has two producers: " + s->producer +
                     (s->producer_port.empty() ? "" : " (port " + s->producer_port + ")") +
                     " and " + producer + (port.empty() ? "" : " (port " + port + ")") +
                     "; remap one of the outputs to another signal name");
    }
    slots.push_back(SignalSlot{name, type, 0, producer, port, {}, false});
  };
  for (const auto& d : scenario.signals) {
    add_producer(d.name, d.type, kScenarioProducer, "", scenario.root["signals"][d.name],
                 "signals." + d.name);
  }
  auto outputs = [&](Instance& inst, const std::string& producer) {
    for (const auto& p : inst.lib->spec().outputs()) {
      add_producer(signal_of(inst, p.name), p.type, producer, p.name, inst.config.node,
                   inst.config.key);
    }
  };
  outputs(*plant, "plant");
  for (auto& t : tasks) outputs(*t, "task " + t->config.instance);

  auto inputs = [&](Instance& inst, const std::string& consumer) {
    for (const auto& p : inst.lib->spec().inputs()) {
      const std::string sig = signal_of(inst, p.name);
      SignalSlot* s = find_slot(sig);
      if (s == nullptr) {
        if (p.optional) continue;
        std::string list;
        for (const auto& sl : slots) list += (list.empty() ? "" : ", ") + sl.name;
        loc().fail(inst.config.node, inst.config.key,
                   consumer + " input '" + p.name + "' reads signal '" + sig +
                       "', which has no producer (signals produced: " + list +
                       "); add a task that outputs it, declare it under 'signals:', or remap "
                       "the port");
      }
      if (s->type != p.type) {
        loc().fail(inst.config.node, inst.config.key,
                   consumer + " input '" + p.name + "' expects type " +
                       signal_type_info(p.type).name + " but signal '" + sig + "' from " +
                       s->producer + " is type " + signal_type_info(s->type).name);
      }
      s->consumers.push_back(inst.config.instance + "." + p.name +
                             (is_delayed(inst, p.name) ? " (delayed)" : ""));
    }
  };
  inputs(*plant, "plant (plugin " + plant->config.plugin + ")");
  for (auto& t : tasks) inputs(*t, "task " + t->config.instance + " (plugin " + t->config.plugin + ")");
}

void Executive::Impl::order_tasks() {
  // Kahn's algorithm over task -> task edges (producer before consumer);
  // among ready tasks the smallest name first. Plant outputs and scenario
  // signals are sources; plant inputs are sinks.
  const std::size_t n = tasks.size();
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < n; ++i) index[tasks[i]->config.instance] = i;
  std::vector<std::set<std::size_t>> out(n);
  std::vector<std::size_t> indeg(n, 0);
  std::map<std::pair<std::size_t, std::size_t>, std::string> edge_signal;
  for (std::size_t i = 0; i < n; ++i) {
    for (const auto& p : tasks[i]->lib->spec().inputs()) {
      if (is_delayed(*tasks[i], p.name)) continue;  // reads the previous tick: no edge
      SignalSlot* s = find_slot(signal_of(*tasks[i], p.name));
      if (s == nullptr || !s->producer.starts_with("task ")) continue;
      const std::size_t from = index.at(s->producer.substr(5));
      if (out[from].insert(i).second) {
        ++indeg[i];
        edge_signal[{from, i}] = s->name;
      }
    }
  }
  std::set<std::pair<std::string, std::size_t>> ready;
  for (std::size_t i = 0; i < n; ++i) {
    if (indeg[i] == 0) ready.insert({tasks[i]->config.instance, i});
  }
  std::vector<std::size_t> order;
  while (!ready.empty()) {
    auto [name, i] = *ready.begin();
    ready.erase(ready.begin());
    order.push_back(i);
    for (std::size_t j : out[i]) {
      if (--indeg[j] == 0) ready.insert({tasks[j]->config.instance, j});
    }
  }
  if (order.size() != n) {
    std::string cycle;
    for (const auto& [e, sig] : edge_signal) {
      if (indeg[e.first] > 0 && indeg[e.second] > 0) {
        cycle += (cycle.empty() ? "" : ", ") + tasks[e.first]->config.instance + " -> " +
                 tasks[e.second]->config.instance + " (signal " + sig + ")";
      }
    }
    loc().fail(scenario.root["tasks"], "tasks",
               "wiring cycle between tasks: " + cycle +
                   "; a task's input must not depend on its own output within a tick");
  }
  std::vector<std::unique_ptr<Instance>> sorted;
  for (std::size_t i : order) sorted.push_back(std::move(tasks[i]));
  tasks = std::move(sorted);
}

void Executive::Impl::allocate_and_bind() {
  // Unconnected optional inputs get zeroed storage of their own.
  auto add_internal = [&](Instance& inst, const PortSpec& p) {
    slots.push_back(SignalSlot{inst.config.instance + "." + p.name, p.type, 0, "", "", {}, true});
  };
  for (Instance* inst : [&] {
         std::vector<Instance*> all{plant.get()};
         for (auto& t : tasks) all.push_back(t.get());
         return all;
       }()) {
    for (const auto& p : inst->lib->spec().inputs()) {
      if (find_slot(signal_of(*inst, p.name)) == nullptr || is_delayed(*inst, p.name)) {
        add_internal(*inst, p);
      }
    }
  }
  std::size_t total = 0;
  for (auto& s : slots) {
    s.offset = total;
    total += signal_type_info(s.type).doubles;
  }
  bus.assign(total, 0.0);
  // Quaternion fields start as identity, not as the zero quaternion.
  for (auto& s : slots) {
    for (const auto& f : signal_type_info(s.type).fields) {
      if (f.kind == FieldKind::Quaternion) bus[s.offset + f.offset] = 1.0;
    }
  }
  for (const auto& d : scenario.signals) {
    SignalSlot* s = find_slot(d.name);
    for (const auto& a : d.init) {
      const FieldInfo* f = find_field(signal_type_info(d.type), a.field);
      std::copy(a.values.begin(), a.values.end(), bus.begin() + static_cast<std::ptrdiff_t>(s->offset + f->offset + a.first));
    }
  }
  auto bind = [&](Instance& inst) {
    for (const auto& p : inst.lib->spec().inputs()) {
      SignalSlot* s = find_slot(signal_of(inst, p.name));
      bool connected = s != nullptr;
      if (!connected || is_delayed(inst, p.name)) {
        SignalSlot* source = s;
        for (auto& sl : slots) {
          if (sl.internal && sl.name == inst.config.instance + "." + p.name) s = &sl;
        }
        if (source != nullptr) {
          delay_copies.push_back({source->offset, s->offset, signal_type_info(p.type).doubles});
        }
      }
      inst.ports.bind(p.name, p.type, true, bus.data() + s->offset, connected);
    }
    for (const auto& p : inst.lib->spec().outputs()) {
      SignalSlot* s = find_slot(signal_of(inst, p.name));
      inst.ports.bind(p.name, p.type, false, bus.data() + s->offset, true);
      if (options.check_finite) inst.outputs_guard.add(s->offset, p.type);
    }
  };
  bind(*plant);
  for (auto& t : tasks) bind(*t);
}

void Executive::Impl::configure_all() {
  auto configure = [&](Instance& inst, bool is_plant) {
    ConfigContext ctx;
    ctx.instance = inst.config.instance;
    ctx.base_rate_hz = scenario.rate_hz;
    ctx.rate_hz = scenario.rate_hz / static_cast<double>(inst.divisor);
    ctx.seed = scenario.seed;
    ctx.scenario_file = scenario.file;
    ctx.vehicle_file = scenario.vehicle_file;
    ctx.initial_state = &scenario.initial_state;
    try {
      if (is_plant) {
        inst.plant = inst.lib->create_plant();
        inst.plant->configure(inst.params, inst.ports, ctx);
      } else {
        inst.task = inst.lib->create_task();
        inst.task->configure(inst.params, inst.ports, ctx);
      }
    } catch (const ScenarioError&) {
      throw;
    } catch (const std::exception& e) {
      loc().fail(inst.config.node, inst.config.key,
                 "plugin " + inst.config.plugin + " refused its configuration: " + e.what());
    }
  };
  configure(*plant, true);
  for (auto& t : tasks) configure(*t, false);
}

void Executive::Impl::compile_events() {
  std::size_t order = 0;
  for (const auto& ev : scenario.timeline) {
    RtEvent rt;
    rt.tick = tick_at(ev.at, scenario.rate_hz);
    rt.order = order++;
    if (ev.kind == TimelineEvent::Kind::kSwap) {
      rt.kind = RtEvent::Kind::kSwap;
      rt.target = find_instance(ev.target);
      rt.swap = ev.swap;
      events.push_back(rt);
      continue;
    }
    if (ev.kind == TimelineEvent::Kind::kSet) {
      std::vector<SetOp> ops;
      for (const auto& a : ev.sets) {
        SignalSlot* s = find_slot(a.signal);
        const FieldInfo* f = find_field(signal_type_info(s->type), a.field);
        ops.push_back(SetOp{bus.data() + s->offset + f->offset + a.first, a.values,
                            std::vector<double>(a.values.size(), 0.0)});
      }
      set_groups.push_back(std::move(ops));
      rt.kind = RtEvent::Kind::kSet;
      rt.set_index = set_groups.size() - 1;
      events.push_back(rt);
      if (ev.duration > 0) {
        RtEvent restore = rt;
        restore.kind = RtEvent::Kind::kRestore;
        restore.phase = 0;
        restore.tick = tick_at(ev.at + ev.duration, scenario.rate_hz);
        restore.order = order++;
        events.push_back(restore);
      }
    } else {
      rt.kind = RtEvent::Kind::kParam;
      rt.target = find_instance(ev.target);
      rt.param = ev.param;
      rt.value = ev.value;
      const std::string why = check_tunable(rt.target->lib->spec(), rt.target->config.plugin,
                                            ev.param, ev.value);
      if (!why.empty()) {
        loc().fail(scenario.root["timeline"][std::stoul(ev.key.substr(9))], ev.key + ".param", why);
      }
      events.push_back(rt);
    }
  }
  std::stable_sort(events.begin(), events.end(), [](const RtEvent& a, const RtEvent& b) {
    if (a.tick != b.tick) return a.tick < b.tick;
    if (a.phase != b.phase) return a.phase < b.phase;
    return a.order < b.order;
  });
}

std::optional<ExprBinding> Executive::Impl::resolve_name(std::string_view name) {
  if (name == "t") return ExprBinding{&t, 1};
  if (name.starts_with("derived.")) {
    for (std::size_t i = 0; i < derived.size(); ++i) {
      if (name.substr(8) == scenario.derived[i].name) return ExprBinding{&derived_values[i], 1};
    }
    return std::nullopt;
  }
  auto dot = name.find('.');
  if (dot == std::string_view::npos) return std::nullopt;
  SignalSlot* s = find_slot(std::string(name.substr(0, dot)));
  if (s == nullptr) return std::nullopt;
  std::string_view rest = name.substr(dot + 1);
  std::string_view comp;
  if (auto d2 = rest.find('.'); d2 != std::string_view::npos) {
    comp = rest.substr(d2 + 1);
    rest = rest.substr(0, d2);
  }
  const FieldInfo* f = find_field(signal_type_info(s->type), rest);
  if (f == nullptr) return std::nullopt;
  const double* base = bus.data() + s->offset + f->offset;
  if (comp.empty()) return ExprBinding{base, f->count};
  char buf[8];
  for (int i = 0; i < f->count; ++i) {
    if (component_name(*f, i, buf) == comp) return ExprBinding{base + i, 1};
  }
  return std::nullopt;
}

void Executive::Impl::compile_derived() {
  derived_values.assign(scenario.derived.size(), 0.0);
  for (const auto& d : scenario.derived) {
    try {
      // Only signals and t: a derived value does not read another one.
      derived.push_back(Expression::compile(d.expr, [this](std::string_view n) -> std::optional<ExprBinding> {
        if (n.starts_with("derived.")) return std::nullopt;
        return resolve_name(n);
      }));
    } catch (const ExprError& err) {
      loc().fail(scenario.root["derived"][d.name], d.key,
                 "in '" + d.expr + "' at column " + std::to_string(err.column()) + ": " + err.what());
    }
  }
}

void Executive::Impl::check_plots() {
  for (const auto& p : scenario.plots) {
    for (std::size_t j = 0; j < p.series.size(); ++j) {
      bool found = false;
      for (const auto& c : columns) found = found || c.substr(0, c.rfind(" [")) == p.series[j].column;
      if (!found) {
        loc().fail(scenario.root["plots"][std::stoul(p.key.substr(6))]["series"][j]["column"],
                   p.key + ".series[" + std::to_string(j) + "].column",
                   "no log column '" + p.series[j].column +
                       "' (columns are signal.field.component as in log.csv's header, without the unit; "
                       "record the signal, or add a derived: expression)");
      }
    }
  }
}

void Executive::Impl::compile_expectations() {
  auto compile = [&](const ExpectationConfig& e) {
    Accumulator acc;
    if (!e.timing.empty()) {
      acc.timing = true;
      bool known = e.timing == "wakeup" || e.timing == "tick" || e.timing == "plant" ||
                   e.timing == "deadline_misses" || e.timing == "skipped_releases";
      for (const auto& t : tasks) known = known || t->config.instance == e.timing;
      if (!known) {
        loc().fail(scenario.root[e.key.substr(0, e.key.find('['))]
                                [std::stoul(e.key.substr(e.key.find('[') + 1))]["timing"],
                   e.key + ".timing",
                   "unknown timing '" + e.timing +
                       "' (use wakeup, tick, plant, a task name, deadline_misses or skipped_releases)");
      }
      return acc;
    }
    try {
      acc.expr = Expression::compile(e.metric,
                                     [this](std::string_view n) { return resolve_name(n); });
    } catch (const ExprError& err) {
      std::vector<std::string> names;
      for (const auto& s : slots) {
        if (!s.internal) names.push_back(s.name);
      }
      std::sort(names.begin(), names.end());
      std::string sigs;
      for (const auto& n : names) sigs += (sigs.empty() ? "" : ", ") + n;
      loc().fail(scenario.root[e.key.substr(0, e.key.find('['))]
                              [std::stoul(e.key.substr(e.key.find('[') + 1))]["metric"],
                 e.key + ".metric",
                 "in '" + e.metric + "' at column " + std::to_string(err.column()) + ": " +
                     err.what() + " (signals: " + sigs + ", and t)");
    }
    acc.first_tick = tick_at(e.t0, scenario.rate_hz);
    acc.last_tick = static_cast<std::int64_t>(std::floor(e.t1 * scenario.rate_hz + 1e-6));
    acc.rate = scenario.rate_hz;
    acc.settling = e.stat == "settling_time";
    acc.settle = SettlingTime(e.band, e.t0);
    return acc;
  };
  for (const auto& e : scenario.expectations) expectations.push_back(compile(e));
  for (const auto& e : scenario.metrics) metrics.push_back(compile(e));
}

void Executive::Impl::setup_record() {
  const double rate = scenario.record.rate_hz > 0 ? scenario.record.rate_hz : scenario.rate_hz;
  record_divisor = divisor_of(scenario.rate_hz, rate);
  if (record_divisor == 0) {
    loc().fail(scenario.root["record"]["rate"], "record.rate",
               "record rate " + format_double(rate) + " Hz does not divide the base rate " +
                   format_double(scenario.rate_hz) + " Hz");
  }
  std::vector<std::string> names = scenario.record.signals;
  if (names.empty()) {
    for (const auto& s : slots) {
      if (!s.internal) names.push_back(s.name);
    }
    std::sort(names.begin(), names.end());
  }
  columns.push_back("t [s]");
  for (std::size_t i = 0; i < names.size(); ++i) {
    SignalSlot* s = find_slot(names[i]);
    if (s == nullptr) {
      std::vector<std::string> all;
      for (const auto& sl : slots) {
        if (!sl.internal) all.push_back(sl.name);
      }
      std::sort(all.begin(), all.end());
      std::string list;
      for (const auto& n : all) list += (list.empty() ? "" : ", ") + n;
      loc().fail(scenario.root["record"]["signals"][i], "record.signals[" + std::to_string(i) + "]",
                 "no signal named '" + names[i] + "' (signals: " + list + ")");
    }
    record_slots.push_back(static_cast<std::size_t>(s - slots.data()));
    for (const auto& f : signal_type_info(s->type).fields) {
      char buf[8];
      for (int c = 0; c < f.count; ++c) {
        std::string col = s->name + "." + f.name;
        if (f.count > 1) col += "." + std::string(component_name(f, c, buf));
        col += std::string(" [") + f.unit + "]";
        columns.push_back(col);
      }
    }
  }
  for (const auto& d : scenario.derived) columns.push_back("derived." + d.name + " [" + d.unit + "]");
}

std::string Executive::Impl::bus_name(std::int64_t index) const {
  for (const auto& s : slots) {
    const std::size_t n = signal_type_info(s.type).doubles;
    if (index < static_cast<std::int64_t>(s.offset) || index >= static_cast<std::int64_t>(s.offset + n)) continue;
    const std::size_t in_slot = static_cast<std::size_t>(index) - s.offset;
    for (const auto& f : signal_type_info(s.type).fields) {
      if (in_slot < f.offset || in_slot >= static_cast<std::size_t>(f.offset + f.count)) continue;
      std::string name = s.name + "." + f.name;
      if (f.count > 1) {
        char buf[8];
        name += "." + std::string(component_name(f, static_cast<int>(in_slot - f.offset), buf));
      }
      return name;
    }
  }
  return "bus[" + std::to_string(index) + "]";
}

std::string Executive::Impl::failure_text() const {
  const std::string at = "at t = " + format_double(static_cast<double>(fault_tick) / scenario.rate_hz) + " s";
  switch (failure) {
    case Failure::kNone:
      return "";
    case Failure::kPlant:
      return "plant failed " + at + ": " + plant->plant->failure_reason();
    case Failure::kLog:
      return "the log could not be written, run stopped " + at + ": " + recorder->error();
    case Failure::kNonFiniteTask:
    case Failure::kNonFinitePlant: {
      const std::string who = failure == Failure::kNonFinitePlant
                                  ? "plant (plugin " + fault_source->config.plugin + ")"
                                  : "task " + fault_source->config.instance + " (plugin " +
                                        fault_source->task_plugin_now() + ")";
      return "non-finite output " + at + ": " + who + " wrote " + bus_name(fault_index) + " = " +
             format_double(fault_value) +
             " (a NaN or infinity where the signal declares none; the run stops at the first one)";
    }
  }
  return "";
}

Executive::Executive(Scenario scenario, PluginLoader& loader, ExecutiveOptions options)
    : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  impl_->scenario = std::move(scenario);
  impl_->build(loader);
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
  for (const auto& t : impl_->tasks) out.push_back(t->config.instance);
  return out;
}

std::vector<std::string> Executive::log_columns() const { return impl_->columns; }

std::int64_t Executive::current_tick() const { return impl_->tick; }
std::int64_t Executive::total_ticks() const { return impl_->n_ticks + 1; }

void Executive::set_tick_observer(TickObserver* observer) noexcept { impl_->observer = observer; }

bool Executive::signal_type(const std::string& name, SignalType& type) const {
  SignalSlot* s = impl_->find_slot(name);
  if (s == nullptr) return false;
  type = s->type;
  return true;
}

double Executive::rate_hz() const { return impl_->scenario.rate_hz; }

const double* Executive::signal_data(const std::string& name) const {
  SignalSlot* s = impl_->find_slot(name);
  return s ? impl_->bus.data() + s->offset : nullptr;
}

std::string Executive::describe_wiring() const {
  const Impl& m = *impl_;
  std::ostringstream o;
  o << "scenario " << m.scenario.name << " (" << m.scenario.file << "): " << m.scenario.duration
    << " s at " << m.scenario.rate_hz << " Hz, seed " << m.scenario.seed << ", clock "
    << m.scenario.clock << "\n";
  o << "plant: " << m.plant->config.plugin << " " << m.plant->lib->descriptor().version << "\n";
  o << "tasks in execution order:\n";
  for (const auto& t : m.tasks) {
    o << "  " << t->config.instance << ": " << t->config.plugin << " "
      << t->lib->descriptor().version << " at "
      << format_double(m.scenario.rate_hz / static_cast<double>(t->divisor)) << " Hz (every "
      << t->divisor << " ticks)\n";
  }
  o << "signals:\n";
  for (const auto& s : m.slots) {
    if (s.internal) continue;
    o << "  " << s.name << " (" << signal_type_info(s.type).name << ") from " << s.producer
      << " -> ";
    if (s.consumers.empty()) o << "(recorded only)";
    for (std::size_t i = 0; i < s.consumers.size(); ++i) o << (i ? ", " : "") << s.consumers[i];
    o << "\n";
  }
  o << "timeline events: " << m.scenario.timeline.size()
    << ", expectations: " << m.expectations.size() << ", metrics: " << m.metrics.size()
    << ", log columns: " << m.columns.size() << " every " << m.record_divisor << " ticks\n";
  return o.str();
}

void Executive::Impl::deactivate_all() noexcept {
  for (auto& t : tasks) t->task->deactivate();
  for (auto& slot : swaps) {
    if (slot->task) slot->task->deactivate();
  }
  plant->plant->deactivate();
}

void Executive::start(const std::string& log_path) {
  Impl& m = *impl_;
  // Activation may still refuse (ConfigError or any exception): bad input,
  // reported like a refused configure(), with the plugin's place.
  const Instance* activating = m.plant.get();
  try {
    StepContext ctx;
    ctx.dt = m.period;
    m.plant->plant->activate(ctx);
    for (auto& t : m.tasks) {
      activating = t.get();
      ctx.dt = t->dt;
      t->task->activate(ctx);
    }
    for (auto& slot : m.swaps) {
      if (slot->task) slot->task->activate(ctx);
    }
  } catch (const std::exception& e) {
    m.deactivate_all();
    m.loc().fail(activating->config.node, activating->config.key,
                 "plugin " + activating->config.plugin + " refused to activate: " + e.what());
  }
  for (const auto& c : m.delay_copies) {
    std::copy(m.bus.data() + c.from, m.bus.data() + c.from + c.n, m.bus.data() + c.to);
  }
  if (!log_path.empty() && m.scenario.record.enabled) {
    try {
      m.recorder = std::make_unique<Recorder>(log_path, m.columns, 1 << 14);
    } catch (...) {
      m.deactivate_all();
      throw;
    }
  }
  if (m.clock->paced()) {
    const RealtimeConfig& c = m.scenario.realtime;
    RealtimeOptions o;
    o.priority = c.priority;
    o.cpu = c.cpu;
    o.lock_memory = c.lock_memory;
    o.prefault_heap_bytes = static_cast<std::size_t>(c.prefault_heap_mb * 1024 * 1024);
    m.rt_report = apply_realtime(o);
    if (m.scenario.require_realtime && !m.rt_report.all_granted()) {
      std::string why;
      for (const auto& r : m.rt_report.refusals) why += "\n  " + r;
      m.deactivate_all();
      if (m.recorder) m.recorder->close();
      throw ScenarioError(m.scenario.file + ": require_realtime is true but the system refused:" + why);
    }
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
  const std::int64_t k = m.tick;
  const std::int64_t tick_start = monotonic_ns();
  const ThreadAllocationCounts allocations_before = thread_allocation_counts();
  m.t = static_cast<double>(k) / m.scenario.rate_hz;

  // 1. timeline
  while (m.next_event < m.events.size() && m.events[m.next_event].tick <= k) {
    RtEvent& ev = m.events[m.next_event++];
    switch (ev.kind) {
      case RtEvent::Kind::kSet:
        for (auto& op : m.set_groups[ev.set_index]) {
          std::copy(op.dest, op.dest + op.values.size(), op.saved.begin());
          std::copy(op.values.begin(), op.values.end(), op.dest);
        }
        break;
      case RtEvent::Kind::kRestore:
        for (auto& op : m.set_groups[ev.set_index]) {
          std::copy(op.saved.begin(), op.saved.end(), op.dest);
        }
        break;
      case RtEvent::Kind::kSwap: {
        SwapSlot& slot = *m.swaps[ev.swap];
        if (slot.task) {
          ev.target->task.swap(slot.task);  // one pointer exchange
          ev.target->running = &slot.config.plugin;
          ev.target->task->hand_over(StepContext{k, m.t, ev.target->dt});
          slot.done = true;
        }
        break;
      }
      case RtEvent::Kind::kParam: {
        const bool ok = ev.target->task ? ev.target->task->set_param(ev.param, ev.value)
                                        : ev.target->plant->set_param(ev.param, ev.value);
        if (!ok) ++m.param_refused;
        break;
      }
    }
  }

  // 2. tasks in dataflow order. One clock read per task: each task's time
  // runs from the previous reading to its own.
  std::int64_t t_prev = monotonic_ns();
  for (auto& tp : m.tasks) {
    Instance& inst = *tp;
    if (k % inst.divisor != 0) continue;
    const StepContext ctx{k, m.t, inst.dt};
    inst.task->step(ctx);
    // A non-finite output fails the run at this tick: the rest of the tick
    // (its log row included) still runs, the plant does not advance.
    if (!inst.outputs_guard.ok(m.bus.data()) && m.failure == Impl::Failure::kNone) {
      m.note_nonfinite(Impl::Failure::kNonFiniteTask, inst, k);
    }
    const std::int64_t t_now = monotonic_ns();
    inst.timing.record(t_now - t_prev);
    t_prev = t_now;
  }

  // Delayed inputs: the next tick reads the values as they are now.
  for (const auto& c : m.delay_copies) {
    std::copy(m.bus.data() + c.from, m.bus.data() + c.from + c.n, m.bus.data() + c.to);
  }

  // 3. derived values, expectations, metrics, log
  for (std::size_t i = 0; i < m.derived.size(); ++i) m.derived_values[i] = m.derived[i].evaluate();
  for (auto& a : m.expectations) a.sample(k);
  for (auto& a : m.metrics) a.sample(k);
  if (m.recorder && k % m.record_divisor == 0) {
    if (double* row = m.recorder->begin_row()) {
      *row++ = m.t;
      for (std::size_t si : m.record_slots) {
        const SignalSlot& s = m.slots[si];
        const std::size_t n = signal_type_info(s.type).doubles;
        std::copy(m.bus.data() + s.offset, m.bus.data() + s.offset + n, row);
        row += n;
      }
      std::copy(m.derived_values.begin(), m.derived_values.end(), row);
      m.recorder->commit_row();
    } else {
      ++m.dropped_rows;
    }
  }

  // Observer (e.g. the DDS bridge): reads the bus, writes nothing the run sees.
  if (m.observer != nullptr) {
    const TickInfo info{k, m.t, m.last_tick_ns, m.last_wakeup_ns, m.deadline_misses, t_prev};
    m.observer->on_tick(info);
  }

  // 4. plant
  if (m.failure == Impl::Failure::kNone && k < m.n_ticks) {
    StepContext ctx{k, m.t, m.period};
    const std::int64_t t0 = monotonic_ns();
    const bool ok = m.plant->plant->advance(ctx);
    m.plant->timing.record(monotonic_ns() - t0);
    if (!ok) {
      m.failure = Impl::Failure::kPlant;
      m.fault_tick = k;
    } else if (!m.plant->outputs_guard.ok(m.bus.data())) {
      m.note_nonfinite(Impl::Failure::kNonFinitePlant, *m.plant, k);
    }
  }
  m.count_allocations(allocations_before);
  m.last_tick_ns = monotonic_ns() - tick_start;
  m.tick_timing.record(m.last_tick_ns);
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
  while (m.tick <= m.n_ticks && !m.failed) {
    if (stop_requested()) break;
    // Virtual time: never drop a row; wait for the writer between ticks (the
    // recorder's, and a tick observer's such as the DDS bridge). A writer
    // that failed never drains: tick() then ends the run.
    if (!m.clock->paced() && m.recorder && m.tick % m.record_divisor == 0) {
      while (m.recorder->full() && !m.recorder->failed() && !stop_requested()) {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
      if (m.interrupted) break;
    }
    if (!m.clock->paced() && m.observer != nullptr) {
      while (m.observer->backlogged() && !stop_requested()) {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
      if (m.interrupted) break;
    }
    if (!m.clock->paced()) {
      if (!tick()) break;
      continue;
    }
    m.last_wakeup_ns = m.clock->wait_release();
    m.wakeup_timing.record(m.last_wakeup_ns);
    const bool more = tick();
    if (m.clock->finish_tick(monotonic_ns())) {
      ++m.deadline_misses;
      ++m.consecutive_misses;
      if (m.scenario.realtime.overrun == "abort" &&
          m.consecutive_misses >= m.scenario.realtime.abort_after) {
        m.error = "aborted after " + std::to_string(m.consecutive_misses) +
                  " consecutive deadline misses at t = " + format_double(m.t) +
                  " s (realtime.overrun: abort, abort_after: " +
                  std::to_string(m.scenario.realtime.abort_after) + ")";
        break;
      }
    } else {
      m.consecutive_misses = 0;
    }
    if (!more) break;
  }
}

namespace {
double histogram_stat(const Histogram& h, const std::string& stat) {
  if (stat == "count") return static_cast<double>(h.count());
  if (h.count() == 0) return std::numeric_limits<double>::quiet_NaN();
  double ns = 0;
  if (stat == "p50") ns = static_cast<double>(h.quantile(0.5));
  else if (stat == "p99") ns = static_cast<double>(h.quantile(0.99));
  else if (stat == "p99.9") ns = static_cast<double>(h.quantile(0.999));
  else if (stat == "max") ns = static_cast<double>(h.max());
  else ns = h.mean();
  return ns * 1e-9;
}
}  // namespace

double Executive::timing_value(const Impl& m, const ExpectationConfig& e) {
  if (e.timing == "deadline_misses") return static_cast<double>(m.deadline_misses);
  if (e.timing == "skipped_releases") return static_cast<double>(m.clock->skipped());
  if (e.timing == "wakeup") return histogram_stat(m.wakeup_timing, e.stat);
  if (e.timing == "tick") return histogram_stat(m.tick_timing, e.stat);
  if (e.timing == "plant") return histogram_stat(m.plant->timing, e.stat);
  for (const auto& t : m.tasks) {
    if (t->config.instance == e.timing) return histogram_stat(t->timing, e.stat);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

const RealtimeReport& Executive::realtime_report() const { return impl_->rt_report; }

std::vector<std::string> Executive::swap_refusals() const {
  std::vector<std::string> out;
  for (const auto& slot : impl_->swaps) {
    if (!slot->refused.empty()) {
      out.push_back(slot->config.key + ": swap of task '" + slot->config.instance + "' to " +
                    slot->config.plugin + " refused, the task keeps its plugin: " + slot->refused);
    }
  }
  return out;
}

RunSummary Executive::finish() {
  Impl& m = *impl_;
  RunSummary r;
  if (!m.finished) {
    m.wall_end_ns = monotonic_ns();
    if (m.failed) m.error = m.failure_text();
    m.deactivate_all();
    if (m.recorder && !m.recorder->close() && m.error.empty()) m.error = m.recorder->error();
    m.finished = true;
  }
  r.interrupted = m.interrupted;
  r.signal = m.stop_signal;
  r.error = m.error;
  r.ticks = m.tick;
  r.sim_time_s = m.tick > 0 ? static_cast<double>(std::min(m.tick - 1, m.n_ticks)) / m.scenario.rate_hz : 0.0;
  if (m.tick > m.n_ticks) r.sim_time_s = m.scenario.duration;
  r.wall_time_s = static_cast<double>(m.wall_end_ns - m.wall_start_ns) * 1e-9;
  r.deadline_misses = m.deadline_misses;  // always 0 in simulated time: no deadlines
  r.skipped_releases = m.clock->skipped();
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
  r.param_events_refused = m.param_refused;
  const bool complete = !m.failed && !m.interrupted && m.error.empty();
  bool all = complete;
  auto results = [&](const std::vector<ExpectationConfig>& cfgs, std::vector<Accumulator>& accs,
                     std::vector<ExpectationResult>& out) {
    for (std::size_t i = 0; i < cfgs.size(); ++i) {
      ExpectationResult e;
      e.config = cfgs[i];
      e.samples = accs[i].n;
      e.measured = accs[i].timing ? timing_value(m, cfgs[i]) : accs[i].result(cfgs[i].stat);
      switch (cfgs[i].bound) {
        case ExpectationConfig::Bound::kBelow: e.pass = e.measured < cfgs[i].limit; break;
        case ExpectationConfig::Bound::kAbove: e.pass = e.measured > cfgs[i].limit; break;
        case ExpectationConfig::Bound::kNone: e.pass = true; break;
      }
      if (!std::isfinite(e.measured)) e.pass = false;
      if (!complete) e.pass = e.pass && !accs[i].timing && accs[i].last_tick < m.tick;
      out.push_back(e);
    }
  };
  results(m.scenario.expectations, m.expectations, r.expectations);
  results(m.scenario.metrics, m.metrics, r.metrics);
  for (const auto& e : r.expectations) all = all && e.pass;
  r.ok = all;
  for (std::size_t i = 0; i < m.swaps.size(); ++i) {
    const SwapSlot& slot = *m.swaps[i];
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
  for (const auto& t : m.tasks) {
    std::string plugins = t->config.plugin;
    for (const auto& slot : m.swaps) {
      if (slot->done && slot->config.instance == t->config.instance) plugins += ">" + slot->config.plugin;
    }
    r.timing.push_back({t->config.instance, plugins,
                        m.scenario.rate_hz / static_cast<double>(t->divisor), t->timing});
  }
  r.timing.push_back({"plant", m.plant->config.plugin, m.scenario.rate_hz, m.plant->timing});
  r.timing.push_back({"tick", "", m.scenario.rate_hz, m.tick_timing});
  if (m.clock->paced()) r.timing.push_back({"wakeup", "", m.scenario.rate_hz, m.wakeup_timing});
  return r;
}

std::string summary_json(const Scenario& s, const RunSummary& r) {
  JsonWriter j;
  j.begin_object();
  j.value("ok", r.ok);
  j.value("scenario", s.name);
  j.value("scenario_file", s.file);
  j.value("seed", s.seed);
  j.value("clock", s.clock);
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
    j.value("scale", s.clock == "scaled" ? s.realtime.scale : 1.0);
    j.value("overrun", s.realtime.overrun);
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
      j.value("stat", e.config.stat);
      if (e.config.stat == "settling_time") j.value("band", e.config.band);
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
