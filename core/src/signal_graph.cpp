// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "signal_graph.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <sstream>

#include "event_log.hpp"
#include "omniexec/format.hpp"

namespace omniexec {

// ---- FiniteGuard -------------------------------------------------------

void FiniteGuard::add(std::size_t slot_offset, SignalType type) {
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

namespace {
// A double is NaN or infinite when its exponent bits are all ones. Adding
// one to the exponent field carries into the sign bit exactly then, so
// OR-ing (bits & exponent) + (1 << 52) over a range tests it with integer
// operations that the compiler vectorises (no branch per element).
constexpr std::uint64_t kExp = 0x7FF0000000000000ull;
constexpr std::uint64_t kExpOne = 0x0010000000000000ull;
std::uint64_t bits(const double* p) noexcept {
  std::uint64_t b;
  std::memcpy(&b, p, sizeof b);
  return b;
}
bool is_inf_bits(std::uint64_t b) noexcept { return (b & ~(1ull << 63)) == kExp; }
}  // namespace

bool FiniteGuard::ok(const double* bus) const noexcept {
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

std::int64_t FiniteGuard::first_bad(const double* bus) const noexcept {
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

// ---- names -------------------------------------------------------------

std::string SignalSlot::producer_text() const {
  switch (producer) {
    case Producer::kScenario: return "scenario";
    case Producer::kPlant: return "plant";
    case Producer::kTask: return "task " + producer_instance->config.instance;
    case Producer::kNone: break;
  }
  return "";
}

std::string Instance::describe() const {
  return (is_plant ? std::string("plant") : "task " + config.instance) + " (plugin " + plugin_now() + ")";
}

namespace {

bool is_delayed(const PluginConfig& config, const std::string& port) {
  return std::any_of(config.delayed.begin(), config.delayed.end(),
                     [&](const Located<std::string>& d) { return d.value == port; });
}

std::string signal_of(const PluginConfig& config, const std::string& port) {
  auto it = config.remap.find(port);
  return it == config.remap.end() ? port : it->second.value;
}

bool declares(const std::vector<PortSpec>& ports, const std::string& name) {
  return std::any_of(ports.begin(), ports.end(), [&](const PortSpec& p) { return p.name == name; });
}

}  // namespace

// ---- building ----------------------------------------------------------

SignalGraph::SignalGraph(const Scenario& scenario, PluginLoader& loader, bool check_finite)
    : scenario_(scenario) {
  plant_ = std::make_unique<Instance>();
  plant_->is_plant = true;
  plant_->config = scenario.plant;
  load(*plant_, loader, true);
  for (const auto& tc : scenario.tasks) {
    auto inst = std::make_unique<Instance>();
    inst->config = tc;
    load(*inst, loader, false);
    tasks_.push_back(std::move(inst));
  }
  wire();
  order_tasks();
  allocate_and_bind(check_finite);
}

ParamSet SignalGraph::validate(const LoadedPlugin& lib, const PluginConfig& config) const {
  // The plant is the vehicle; the tasks know it through the model (scenario
  // `model:`, the vehicle itself without one).
  const bool plant = lib.descriptor().kind == PluginKind::Plant;
  return validate_params(lib.spec(), config.plugin, config.params,
                         plant ? &scenario_.vehicle : &scenario_.task_vehicle());
}

ConfigContext SignalGraph::context_for(const std::string& instance, std::int64_t divisor) const {
  ConfigContext ctx;
  ctx.instance = instance;
  ctx.base_rate_hz = scenario_.rate_hz;
  ctx.rate_hz = scenario_.rate_hz / static_cast<double>(divisor);
  ctx.seed = scenario_.seed;
  ctx.scenario_file = scenario_.file;
  ctx.vehicle_file = instance == "plant" ? scenario_.vehicle_file : scenario_.task_vehicle_file();
  ctx.initial_state = &scenario_.initial_state;
  if (events_ != nullptr) ctx.events = events_->sink_for(instance);
  return ctx;
}

void SignalGraph::load(Instance& inst, PluginLoader& loader, bool is_plant) {
  const PluginConfig& c = inst.config;
  try {
    inst.lib = loader.load(c.plugin);
  } catch (const LoadError& e) {
    c.plugin_src.fail(e.what());
  }
  const auto& d = inst.lib->descriptor();
  if (is_plant && d.kind != PluginKind::Plant) {
    c.plugin_src.fail("plugin '" + c.plugin + "' is a " + d.category + " (task) plugin; the plant needs a plant plugin");
  }
  if (!is_plant && d.kind != PluginKind::Task) {
    c.plugin_src.fail("plugin '" + c.plugin + "' is a plant plugin; tasks need task plugins");
  }
  inst.params = validate(*inst.lib, c);
  inst.supervisor = !is_plant && std::string_view(d.category) == "supervisor";
  inst.divisor = rate_divisor(scenario_.rate_hz, c.rate_hz);
  if (inst.divisor == 0) {
    c.rate_src.fail("task '" + c.instance + "' rate " + format_double(c.rate_hz) + " Hz does not divide the base rate " +
              format_double(scenario_.rate_hz) + " Hz (use base/n, e.g. " + format_double(scenario_.rate_hz / 2) +
              " or " + format_double(scenario_.rate_hz / 4) + " Hz)");
  }
  inst.dt = static_cast<double>(inst.divisor) / scenario_.rate_hz;
  inst.ports.set_owner(inst.describe());
  const PluginSpec& spec = inst.lib->spec();
  for (const auto& port : c.delayed) {
    if (!declares(spec.inputs(), port.value)) {
      port.src.fail("plugin " + c.plugin + " has no input port '" + port.value + "'");
    }
  }
  for (const auto& [port, sig] : c.remap) {
    if (!declares(spec.inputs(), port) && !declares(spec.outputs(), port)) {
      sig.src.fail("plugin " + c.plugin + " has no port '" + port + "'");
    }
  }
}

void SignalGraph::wire() {
  auto add_producer = [&](const std::string& name, SignalType type, SignalSlot::Producer producer,
                          const Instance* inst, const std::string& port, const Source& where) {
    if (const SignalSlot* s = find(name)) {
      SignalSlot other{name, type, 0, producer, inst, port, {}};
      where.fail("signal '" + name + "' has two producers: " + s->producer_text() +
                 (s->producer_port.empty() ? "" : " (port " + s->producer_port + ")") + " and " +
                 other.producer_text() + (port.empty() ? "" : " (port " + port + ")") +
                 "; remap one of the outputs to another signal name");
    }
    slots_.push_back(SignalSlot{name, type, 0, producer, inst, port, {}});
  };
  for (const auto& d : scenario_.signals) {
    add_producer(d.name, d.type, SignalSlot::Producer::kScenario, nullptr, "", d.src);
  }
  auto outputs = [&](const Instance& inst, SignalSlot::Producer producer) {
    for (const auto& p : inst.lib->spec().outputs()) {
      add_producer(signal_of(inst.config, p.name), p.type, producer, &inst, p.name, inst.config.src);
    }
  };
  outputs(*plant_, SignalSlot::Producer::kPlant);
  for (auto& t : tasks_) outputs(*t, SignalSlot::Producer::kTask);

  auto inputs = [&](const Instance& inst) {
    for (const auto& p : inst.lib->spec().inputs()) {
      const std::string sig = signal_of(inst.config, p.name);
      auto* s = const_cast<SignalSlot*>(find(sig));
      const std::string consumer = inst.describe();
      if (s == nullptr) {
        if (p.optional) continue;
        std::string list;
        for (const auto& sl : slots_) list += (list.empty() ? "" : ", ") + sl.name;
        inst.config.src.fail(consumer + " input '" + p.name + "' reads signal '" + sig +
                             "', which has no producer (signals produced: " + list +
                             "); add a task that outputs it, declare it under 'signals:', or remap the port");
      }
      if (s->type != p.type) {
        inst.config.src.fail(consumer + " input '" + p.name + "' expects type " + signal_type_info(p.type).name +
                             " but signal '" + sig + "' from " + s->producer_text() + " is type " +
                             signal_type_info(s->type).name);
      }
      s->consumers.push_back(inst.config.instance + "." + p.name +
                             (is_delayed(inst.config, p.name) ? " (delayed)" : ""));
    }
  };
  inputs(*plant_);
  for (auto& t : tasks_) inputs(*t);
}

void SignalGraph::order_tasks() {
  // Kahn's algorithm over task -> task edges (producer before consumer);
  // among ready tasks the smallest name first. Plant outputs and scenario
  // signals are sources; plant inputs are sinks.
  const std::size_t n = tasks_.size();
  std::map<const Instance*, std::size_t> index;
  for (std::size_t i = 0; i < n; ++i) index[tasks_[i].get()] = i;
  std::vector<std::set<std::size_t>> out(n);
  std::vector<std::size_t> indeg(n, 0);
  std::map<std::pair<std::size_t, std::size_t>, std::string> edge_signal;
  for (std::size_t i = 0; i < n; ++i) {
    for (const auto& p : tasks_[i]->lib->spec().inputs()) {
      if (is_delayed(tasks_[i]->config, p.name)) continue;  // reads the previous tick: no edge
      const SignalSlot* s = find(signal_of(tasks_[i]->config, p.name));
      if (s == nullptr || s->producer != SignalSlot::Producer::kTask) continue;
      const std::size_t from = index.at(s->producer_instance);
      if (out[from].insert(i).second) {
        ++indeg[i];
        edge_signal[{from, i}] = s->name;
      }
    }
  }
  std::set<std::pair<std::string, std::size_t>> ready;
  for (std::size_t i = 0; i < n; ++i) {
    if (indeg[i] == 0) ready.insert({tasks_[i]->config.instance, i});
  }
  std::vector<std::size_t> order;
  while (!ready.empty()) {
    auto [name, i] = *ready.begin();
    ready.erase(ready.begin());
    order.push_back(i);
    for (std::size_t j : out[i]) {
      if (--indeg[j] == 0) ready.insert({tasks_[j]->config.instance, j});
    }
  }
  if (order.size() != n) {
    std::string cycle;
    for (const auto& [e, sig] : edge_signal) {
      if (indeg[e.first] > 0 && indeg[e.second] > 0) {
        cycle += (cycle.empty() ? "" : ", ") + tasks_[e.first]->config.instance + " -> " +
                 tasks_[e.second]->config.instance + " (signal " + sig + ")";
      }
    }
    scenario_.tasks_src.fail("wiring cycle between tasks: " + cycle +
                             "; a task's input must not depend on its own output within a tick");
  }
  std::vector<std::unique_ptr<Instance>> sorted;
  for (std::size_t i : order) sorted.push_back(std::move(tasks_[i]));
  tasks_ = std::move(sorted);
}

void SignalGraph::allocate_and_bind(bool check_finite) {
  // Unconnected optional inputs and delayed inputs get storage of their own.
  std::vector<Instance*> all{plant_.get()};
  for (auto& t : tasks_) all.push_back(t.get());
  auto private_name = [](const Instance& inst, const PortSpec& p) { return inst.config.instance + "." + p.name; };
  for (Instance* inst : all) {
    for (const auto& p : inst->lib->spec().inputs()) {
      if (find(signal_of(inst->config, p.name)) == nullptr || is_delayed(inst->config, p.name)) {
        slots_.push_back(SignalSlot{private_name(*inst, p), p.type, 0, SignalSlot::Producer::kNone, nullptr, "", {}});
      }
    }
  }
  std::size_t total = 0;
  for (auto& s : slots_) {
    s.offset = total;
    total += signal_type_info(s.type).doubles;
  }
  bus_.assign(total, 0.0);
  // Quaternion fields start as identity, not as the zero quaternion.
  for (auto& s : slots_) {
    for (const auto& f : signal_type_info(s.type).fields) {
      if (f.kind == FieldKind::Quaternion) bus_[s.offset + f.offset] = 1.0;
    }
  }
  for (const auto& d : scenario_.signals) {
    const SignalSlot* s = find(d.name);
    for (const auto& a : d.init) {
      const FieldInfo* f = find_field(signal_type_info(d.type), a.field);
      std::copy(a.values.begin(), a.values.end(),
                bus_.begin() + static_cast<std::ptrdiff_t>(s->offset + f->offset + a.first));
    }
  }
  for (Instance* inst : all) {
    for (const auto& p : inst->lib->spec().inputs()) {
      const SignalSlot* s = find(signal_of(inst->config, p.name));
      const bool connected = s != nullptr;
      if (!connected || is_delayed(inst->config, p.name)) {
        const SignalSlot* source = s;
        for (const auto& sl : slots_) {
          if (sl.internal() && sl.name == private_name(*inst, p)) s = &sl;
        }
        if (source != nullptr) delay_copies_.push_back({source->offset, s->offset, signal_type_info(p.type).doubles});
      }
      inst->ports.bind(p.name, p.type, true, bus_.data() + s->offset, connected);
    }
    for (const auto& p : inst->lib->spec().outputs()) {
      const SignalSlot* s = find(signal_of(inst->config, p.name));
      inst->ports.bind(p.name, p.type, false, bus_.data() + s->offset, true);
      if (check_finite) inst->outputs_guard.add(s->offset, p.type);
      inst->output_ranges.push_back({static_cast<std::uint32_t>(s->offset),
                                     static_cast<std::uint32_t>(signal_type_info(p.type).doubles)});
    }
  }
}

void SignalGraph::configure(PluginLoader& loader, EventLog* events) {
  events_ = events;
  auto configure_one = [&](Instance& inst) {
    const ConfigContext ctx = context_for(inst.config.instance, inst.divisor);
    try {
      if (inst.is_plant) {
        inst.plant = inst.lib->create_plant();
        inst.plant->configure(inst.params, inst.ports, ctx);
      } else {
        inst.task = inst.lib->create_task();
        inst.task->configure(inst.params, inst.ports, ctx);
      }
    } catch (const ScenarioError&) {
      throw;
    } catch (const std::exception& e) {
      inst.config.src.fail("plugin " + inst.config.plugin + " refused its configuration: " + e.what());
    }
  };
  configure_one(*plant_);
  for (auto& t : tasks_) configure_one(*t);
  for (const auto& pc : scenario_.swaps) prepare_swap(pc, loader);
}

void SignalGraph::prepare_swap(const PluginConfig& pc, PluginLoader& loader) {
  auto slot = std::make_unique<SwapSlot>();
  slot->config = pc;
  Instance* old = find_instance(pc.instance);
  slot->target = old;
  try {
    slot->lib = loader.load(pc.plugin);
  } catch (const LoadError& e) {
    pc.plugin_src.fail(e.what());
  }
  if (slot->lib->descriptor().kind != PluginKind::Task) {
    pc.plugin_src.fail("plugin '" + pc.plugin + "' is a plant plugin; a task swaps to a task plugin");
  }
  slot->params = validate(*slot->lib, pc);
  // The replacement produces exactly what the task produced, and reads only
  // what is there before the task's place in the order.
  const auto& old_out = old->lib->spec().outputs();
  const auto& new_out = slot->lib->spec().outputs();
  bool same = old_out.size() == new_out.size();
  for (const auto& o : old_out) {
    same = same && std::any_of(new_out.begin(), new_out.end(),
                               [&](const PortSpec& n) { return n.name == o.name && n.type == o.type; });
  }
  if (!same) {
    pc.plugin_src.fail("plugin '" + pc.plugin + "' cannot replace task '" + pc.instance + "' (plugin " +
                       old->config.plugin + "): its output ports differ; a swap keeps the outputs");
  }
  std::size_t position = 0;
  for (std::size_t t = 0; t < tasks_.size(); ++t) {
    if (tasks_[t].get() == old) position = t;
  }
  slot->ports.set_owner("task " + pc.instance + " (plugin " + pc.plugin + ", swapped in)");
  const auto& old_in = old->lib->spec().inputs();
  for (const auto& p : slot->lib->spec().inputs()) {
    if (std::any_of(old_in.begin(), old_in.end(),
                    [&](const PortSpec& q) { return q.name == p.name && q.type == p.type; })) {
      // The same input: the same storage (signal, delayed copy or zeros).
      slot->ports.bind(p.name, p.type, true, old->ports.data(p.name, p.type, true), old->ports.connected(p.name));
      continue;
    }
    const SignalSlot* s = find(signal_of(old->config, p.name));
    if (s == nullptr || s->type != p.type) {
      pc.plugin_src.fail("plugin '" + pc.plugin + "' input '" + p.name + "' has no signal of type " +
                         signal_type_info(p.type).name + " to read in this scenario");
    }
    bool before = s->producer != SignalSlot::Producer::kTask;
    for (std::size_t t = 0; t < position && !before; ++t) before = tasks_[t].get() == s->producer_instance;
    if (!before) {
      pc.plugin_src.fail("plugin '" + pc.plugin + "' input '" + p.name + "' reads signal '" + s->name +
                         "', produced by " + s->producer_text() + " after task '" + pc.instance + "' in the order");
    }
    slot->ports.bind(p.name, p.type, true, bus_.data() + s->offset, true);
  }
  for (const auto& p : new_out) {
    slot->ports.bind(p.name, p.type, false, old->ports.data(p.name, p.type, false), true);
  }
  try {
    slot->task = slot->lib->create_task();
    slot->task->configure(slot->params, slot->ports, context_for(pc.instance, old->divisor));
  } catch (const std::exception& e) {
    // Refused before the swap time: the old plugin keeps running.
    slot->refused = "plugin " + pc.plugin + " refused its configuration: " + e.what();
    slot->task.reset();
  }
  swaps_.push_back(std::move(slot));
}

void SignalGraph::deactivate_all() noexcept {
  for (auto& t : tasks_) {
    if (t->task) t->task->deactivate();
  }
  for (auto& slot : swaps_) {
    if (slot->task) slot->task->deactivate();
  }
  if (plant_->plant) plant_->plant->deactivate();
}

void SignalGraph::copy_delayed() noexcept {
  for (const auto& c : delay_copies_) {
    std::copy(bus_.data() + c.from, bus_.data() + c.from + c.n, bus_.data() + c.to);
  }
}

// ---- lookups -----------------------------------------------------------

Instance* SignalGraph::find_instance(std::string_view name) {
  if (name == "plant") return plant_.get();
  for (auto& t : tasks_) {
    if (t->config.instance == name) return t.get();
  }
  return nullptr;
}

const SignalSlot* SignalGraph::find(std::string_view name) const {
  for (const auto& s : slots_) {
    if (s.name == name && !s.internal()) return &s;
  }
  return nullptr;
}

std::string SignalGraph::signal_list() const {
  std::vector<std::string> names;
  for (const auto& s : slots_) {
    if (!s.internal()) names.push_back(s.name);
  }
  std::sort(names.begin(), names.end());
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  return list;
}

std::optional<ExprBinding> SignalGraph::resolve(std::string_view name) const {
  auto dot = name.find('.');
  if (dot == std::string_view::npos) return std::nullopt;
  const SignalSlot* s = find(name.substr(0, dot));
  if (s == nullptr) return std::nullopt;
  std::string_view rest = name.substr(dot + 1);
  std::string_view comp;
  if (auto d2 = rest.find('.'); d2 != std::string_view::npos) {
    comp = rest.substr(d2 + 1);
    rest = rest.substr(0, d2);
  }
  const FieldInfo* f = find_field(signal_type_info(s->type), rest);
  if (f == nullptr) return std::nullopt;
  const double* base = bus_.data() + s->offset + f->offset;
  if (comp.empty()) return ExprBinding{base, f->count};
  char buf[8];
  for (int i = 0; i < f->count; ++i) {
    if (component_name(*f, i, buf) == comp) return ExprBinding{base + i, 1};
  }
  return std::nullopt;
}

std::string SignalGraph::bus_name(std::int64_t index) const {
  for (const auto& s : slots_) {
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

std::string SignalGraph::describe_signals() const {
  std::ostringstream o;
  for (const auto& s : slots_) {
    if (s.internal()) continue;
    o << "  " << s.name << " (" << signal_type_info(s.type).name << ") from " << s.producer_text() << " -> ";
    if (s.consumers.empty()) o << "(recorded only)";
    for (std::size_t i = 0; i < s.consumers.size(); ++i) o << (i ? ", " : "") << s.consumers[i];
    o << "\n";
  }
  return o.str();
}

}  // namespace omniexec

namespace omniexec {

const SignalSlot* SignalGraph::slot_at(std::int64_t index) const noexcept {
  if (index < 0) return nullptr;
  const auto i = static_cast<std::size_t>(index);
  for (const auto& sl : slots_) {
    if (i >= sl.offset && i < sl.offset + signal_type_info(sl.type).doubles) return &sl;
  }
  return nullptr;
}

void Instance::save_outputs(const double* bus) noexcept {
  double* out = last_good.data();
  for (const auto& r : output_ranges) {
    std::copy(bus + r.offset, bus + r.offset + r.n, out);
    out += r.n;
  }
}

void Instance::restore_outputs(double* bus) const noexcept {
  const double* in = last_good.data();
  for (const auto& r : output_ranges) {
    std::copy(in, in + r.n, bus + r.offset);
    in += r.n;
  }
}

}  // namespace omniexec
