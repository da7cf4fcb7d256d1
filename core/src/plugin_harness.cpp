// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include <cmath>
#include <map>

#include "loader.hpp"
#include "omniexec/plugin_harness.hpp"
#include "params.hpp"
#include "omniexec/format.hpp"
#include "port_table.hpp"
#include "yaml_reader.hpp"

namespace omniexec {

namespace {
class HarnessSink final : public EventSink {
 public:
  HarnessSink(const std::int64_t* tick, double base_rate) : tick_(tick), base_rate_(base_rate) { events.reserve(4096); }
  bool emit(const Event& e) noexcept override {
    if (events.size() >= events.capacity()) return false;
    events.push_back({*tick_, static_cast<double>(*tick_) / base_rate_, e});
    return true;
  }
  std::vector<HarnessEvent> events;

 private:
  const std::int64_t* tick_;
  double base_rate_;
};
}  // namespace

struct PluginHarness::Impl {
  std::unique_ptr<HarnessSink> sink;
  PluginLoader loader;
  std::shared_ptr<LoadedPlugin> lib;
  std::unique_ptr<Task> task;
  std::unique_ptr<Plant> plant;
  ParamSet params;
  PortTable ports;
  std::map<std::string, std::vector<double>> storage;  // per port
  HarnessOptions options;
  ConfigContext ctx;
  std::int64_t divisor = 1;
  std::int64_t tick = 0;
  ConfigNode vehicle;
};

PluginHarness::PluginHarness(std::string plugin, std::string params_yaml, HarnessOptions options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.options = std::move(options);
  try {
    m.lib = m.loader.load(plugin);
  } catch (const LoadError& e) {
    throw ConfigError(e.what());
  }
  try {
    const ConfigNode params = parse_config_text(params_yaml, "params", "params");
    if (!m.options.vehicle_file.empty()) m.vehicle = load_config_file(m.options.vehicle_file, "vehicle file");
    m.params = validate_params(m.lib->spec(), plugin, params, &m.vehicle);
  } catch (const ScenarioError& e) {
    throw ConfigError(e.what());
  }
  const double rate = m.options.rate_hz > 0 ? m.options.rate_hz : m.options.base_rate_hz;
  m.divisor = static_cast<std::int64_t>(std::llround(m.options.base_rate_hz / rate));
  if (m.divisor < 1 || std::abs(static_cast<double>(m.divisor) * rate - m.options.base_rate_hz) >
                           1e-9 * m.options.base_rate_hz) {
    throw ConfigError("harness: rate " + format_double(rate) + " Hz does not divide the base rate " +
                      format_double(m.options.base_rate_hz) + " Hz");
  }
  m.ports.set_owner("plugin " + plugin);
  for (const auto* list : {&m.lib->spec().inputs(), &m.lib->spec().outputs()}) {
    const bool input = list == &m.lib->spec().inputs();
    for (const auto& p : *list) {
      const SignalTypeInfo& info = signal_type_info(p.type);
      auto& data = m.storage[p.name];
      data.assign(info.doubles, 0.0);
      for (const auto& f : info.fields) {
        if (f.kind == FieldKind::Quaternion) data[f.offset] = 1.0;  // identity quaternions
      }
      m.ports.bind(p.name, p.type, input, data.data(), true);
    }
  }
  if (!m.options.has_initial_state) {
    m.options.initial_state = State{};
    m.options.initial_state.q_WB[0] = 1.0;
  }
  m.ctx.instance = plugin;
  m.ctx.base_rate_hz = m.options.base_rate_hz;
  m.ctx.rate_hz = rate;
  m.ctx.seed = m.options.seed;
  m.ctx.vehicle_file = m.options.vehicle_file;
  m.ctx.initial_state = &m.options.initial_state;
  m.sink = std::make_unique<HarnessSink>(&m.tick, m.options.base_rate_hz);
  m.ctx.events = m.sink.get();
}

void PluginHarness::fault(const char* task, const char* signal, double value) {
  if (impl_->task) impl_->task->fault(Fault{task, signal, value, impl_->tick});
}

const std::vector<HarnessEvent>& PluginHarness::events() const { return impl_->sink->events; }

PluginHarness::~PluginHarness() {
  if (impl_->task) impl_->task->deactivate();
  if (impl_->plant) impl_->plant->deactivate();
}

void* PluginHarness::storage(std::string_view port, SignalType type, bool input) {
  return impl_->ports.data(port, type, input);
}

void PluginHarness::configure() {
  Impl& m = *impl_;
  if (m.lib->descriptor().kind == PluginKind::Task) {
    m.task = m.lib->create_task();
    m.task->configure(m.params, m.ports, m.ctx);
  } else {
    m.plant = m.lib->create_plant();
    m.plant->configure(m.params, m.ports, m.ctx);
  }
}

void PluginHarness::activate(double t0) {
  Impl& m = *impl_;
  if (!m.task && !m.plant) configure();
  m.tick = static_cast<std::int64_t>(std::llround(t0 * m.options.base_rate_hz));
  StepContext ctx{m.tick, t0, static_cast<double>(m.divisor) / m.options.base_rate_hz};
  if (m.task) m.task->activate(ctx);
  if (m.plant) m.plant->activate(ctx);
}

bool PluginHarness::step() {
  Impl& m = *impl_;
  StepContext ctx{m.tick, static_cast<double>(m.tick) / m.options.base_rate_hz,
                  static_cast<double>(m.divisor) / m.options.base_rate_hz};
  bool ok = true;
  if (m.task) m.task->step(ctx);
  if (m.plant) ok = m.plant->advance(ctx);
  m.tick += m.divisor;
  return ok;
}

bool PluginHarness::set_param(std::string_view name, double value) {
  const std::string why =
      check_tunable(impl_->lib->spec(), impl_->lib->name(), std::string(name), value);
  if (!why.empty()) throw ConfigError(why);
  if (impl_->task) return impl_->task->set_param(name, value);
  if (impl_->plant) return impl_->plant->set_param(name, value);
  return false;
}

double PluginHarness::time() const {
  return static_cast<double>(impl_->tick) / impl_->options.base_rate_hz;
}
std::int64_t PluginHarness::tick() const { return impl_->tick; }
const PluginSpec& PluginHarness::spec() const { return impl_->lib->spec(); }
const PluginDescriptor& PluginHarness::descriptor() const { return impl_->lib->descriptor(); }
Task* PluginHarness::task() { return impl_->task.get(); }
Plant* PluginHarness::plant() { return impl_->plant.get(); }

}  // namespace omniexec
