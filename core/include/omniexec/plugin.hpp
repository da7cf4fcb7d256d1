// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// The plugin SDK: what a task or plant plugin implements and how it declares
// itself. See docs/plugins.md for a walk-through that writes a plugin from
// scratch, out of tree.
//
// Lifecycle and the real-time boundary (after ros2_control):
//
//   describe()   static, non-real-time: declares parameters and ports.
//   configure()  non-real-time: reads parameters, binds ports, allocates,
//                may throw ConfigError (the executive adds file and line).
//   activate()   non-real-time: last call before the first tick; resets
//                internal state to the start time. A plant writes its
//                outputs for the start time here.
//   step()       REAL-TIME (tasks): noexcept, no allocation, no lock, no I/O,
//                no exception. Called at the task's own rate.
//   advance()    REAL-TIME (plants): as step(); integrates one base period
//                with the inputs as they are and writes the outputs.
//   deactivate() non-real-time: after the last tick, also after a failure.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "omniexec/signals.hpp"

namespace omniexec {

/// Bumped whenever a change to this header or to signals.hpp breaks binary
/// compatibility of plugins. The loader refuses any other value.
inline constexpr std::uint32_t kAbiVersion = 4;

/// Thrown by configure() (and by Params accessors) for bad configuration.
/// The message should carry the offending values; the executive prefixes
/// the task name and the scenario location.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class PluginKind : std::uint8_t { Task, Plant };
enum class ParamType : std::uint8_t { Double, Int, Bool, String, DoubleArray };

const char* to_string(PluginKind kind) noexcept;
const char* to_string(ParamType type) noexcept;

/// A declared parameter: type, unit, default, range, documentation. The
/// executive checks every value against it before configure() runs (type,
/// size, range, finiteness, choices), with the file and line of a bad value:
/// a plugin does not check its declared constraints again.
struct ParamSpec {
  std::string name;
  ParamType type = ParamType::Double;
  std::string unit = "1";
  std::string doc;
  bool has_default = false;
  std::vector<double> default_numbers;  ///< Double/Int/Bool (one) or DoubleArray
  std::string default_string;           ///< String
  double min = -std::numeric_limits<double>::infinity();  ///< inclusive, each element
  double max = std::numeric_limits<double>::infinity();   ///< inclusive, each element
  bool min_exclusive = false;  ///< the range is (min, max]: e.g. positive()
  bool finite = false;         ///< +-inf refused (a NaN is always refused)
  std::vector<std::string> choices;  ///< String: the allowed values (empty: any)
  std::size_t size = 1;     ///< DoubleArray: required element count (0 = any)
  std::string vehicle_key;  ///< when set, the vehicle file's value is the default
  bool tunable = false;     ///< may be changed at run time (timeline `param` event)
};

/// Fluent editor of one ParamSpec, returned by the PluginSpec declarators.
class ParamBuilder {
 public:
  explicit ParamBuilder(ParamSpec& spec) : spec_(&spec) {}
  ParamBuilder& unit(std::string u) { spec_->unit = std::move(u); return *this; }
  ParamBuilder& doc(std::string d) { spec_->doc = std::move(d); return *this; }
  /// Inclusive range of the value (each element of an array).
  ParamBuilder& range(double lo, double hi) { spec_->min = lo; spec_->max = hi; return *this; }
  /// > lo: the range's lower end excluded ((lo, max]).
  ParamBuilder& greater_than(double lo) {
    spec_->min = lo;
    spec_->min_exclusive = true;
    return *this;
  }
  /// > 0 (and finite): a period, a mass, a limit.
  ParamBuilder& positive() {
    spec_->min = 0;
    spec_->min_exclusive = true;
    spec_->finite = true;
    return *this;
  }
  /// >= 0 (and finite): a gain, a damping.
  ParamBuilder& nonnegative() {
    spec_->min = 0;
    spec_->finite = true;
    return *this;
  }
  /// Not +-inf (a NaN is never accepted).
  ParamBuilder& finite() { spec_->finite = true; return *this; }
  /// String parameters: the value must be one of `values`; read it as an
  /// index with Params::get_choice().
  ParamBuilder& one_of(std::vector<std::string> values) { spec_->choices = std::move(values); return *this; }
  /// Default from the vehicle file key (dot path, e.g. "rotor.k_f").
  ParamBuilder& vehicle(std::string key) { spec_->vehicle_key = std::move(key); return *this; }
  ParamBuilder& tunable() { spec_->tunable = true; return *this; }
  /// Remove the default: the scenario (or vehicle file) must give a value.
  ParamBuilder& required() { spec_->has_default = false; return *this; }

 private:
  ParamSpec* spec_;
};

/// A declared input or output port.
struct PortSpec {
  std::string name;
  SignalType type;
  bool optional = false;  ///< inputs only: may stay unconnected (reads zeros)
  std::string doc;
};

/// What a plugin declares about itself in its static describe().
class PluginSpec {
 public:
  ParamBuilder param_double(std::string name, double def);
  ParamBuilder param_double(std::string name);  ///< required
  ParamBuilder param_int(std::string name, std::int64_t def);
  ParamBuilder param_bool(std::string name, bool def);
  ParamBuilder param_string(std::string name, std::string def);
  ParamBuilder param_array(std::string name, std::vector<double> def);  ///< fixed size
  ParamBuilder param_array(std::string name, std::size_t size);         ///< required

  template <class T>
  void input(std::string name, std::string doc = {}, bool optional = false) {
    add_port(true, std::move(name), SignalTraits<T>::type, std::move(doc), optional);
  }
  template <class T>
  void output(std::string name, std::string doc = {}) {
    add_port(false, std::move(name), SignalTraits<T>::type, std::move(doc), false);
  }
  void description(std::string text) { description_ = std::move(text); }

  const std::vector<ParamSpec>& params() const { return params_; }
  const std::vector<PortSpec>& inputs() const { return inputs_; }
  const std::vector<PortSpec>& outputs() const { return outputs_; }
  const std::string& description() const { return description_; }

 private:
  ParamBuilder add(ParamSpec spec);
  void add_port(bool input, std::string name, SignalType type, std::string doc, bool optional);
  std::vector<ParamSpec> params_;
  std::vector<PortSpec> inputs_;
  std::vector<PortSpec> outputs_;
  std::string description_;
};

/// Validated parameter values handed to configure(). Non-real-time.
/// Accessors throw ConfigError for a name the plugin did not declare or a
/// type that does not match its declaration.
class Params {
 public:
  virtual ~Params() = default;
  virtual double get_double(std::string_view name) const = 0;
  virtual std::int64_t get_int(std::string_view name) const = 0;
  virtual bool get_bool(std::string_view name) const = 0;
  virtual const std::string& get_string(std::string_view name) const = 0;
  virtual std::span<const double> get_array(std::string_view name) const = 0;
  /// A String parameter declared one_of(...): the index of its value in the
  /// declared list (so a plugin maps it to its own enum, no string parsing).
  virtual std::size_t get_choice(std::string_view name) const = 0;
  /// Where the value came from, for error messages: "scenarios/x.yaml:14:7",
  /// "vehicle scenarios/vehicles/v.yaml:3:5", "--set ..." or "default".
  virtual std::string where(std::string_view name) const = 0;
};

/// Port binding handed to configure(): typed references into the executive's
/// preallocated signal storage, valid until deactivate(). Resolve them once
/// in configure() and keep the reference or pointer; reading and writing
/// through them on the real-time path costs nothing.
class Ports {
 public:
  virtual ~Ports() = default;
  template <class T>
  const T& input(std::string_view port) const {
    return *static_cast<const T*>(resolve(port, SignalTraits<T>::type, true));
  }
  template <class T>
  T& output(std::string_view port) const {
    return *static_cast<T*>(resolve(port, SignalTraits<T>::type, false));
  }
  /// False for an optional input that the scenario left unconnected.
  virtual bool connected(std::string_view port) const = 0;

 protected:
  /// Throws ConfigError for an undeclared port or a type that differs from
  /// the declaration.
  virtual void* resolve(std::string_view port, SignalType type, bool input) const = 0;
};

/// A discrete change of state that a task reports from step(): a
/// supervisor's mode change, a failsafe. The executive stamps it with the
/// tick, the time and the task, writes it to events.csv beside the log,
/// counts it in summary.json, publishes it on DDS (omniexec/events) and, in
/// real-time runs, prints it on stderr (all off the tick).
/// The strings must have static storage (string literals): only the
/// pointers are kept.
struct Event {
  const char* kind = "";    ///< what changed, e.g. "mode"
  const char* from = "";    ///< the state before, e.g. "free"
  const char* to = "";      ///< the state after, e.g. "hold"
  const char* reason = "";  ///< why, e.g. "link_lost"
  double value = 0;         ///< the measured value behind the reason (NaN: none)
  std::int32_t code = 0;    ///< a number for `to` (RunEvent.status on DDS)
};

/// Where a task reports its events (ConfigContext::events).
class EventSink {
 public:
  virtual ~EventSink() = default;
  /// Real-time: no allocation, no lock, no I/O. False when the run's event
  /// store is full (the event is counted as dropped in summary.json).
  virtual bool emit(const Event& event) noexcept = 0;
};

/// What the executive hands a supervisor task (descriptor category
/// "supervisor") when another task wrote a non-finite output: the run goes
/// on, the task's outputs are set back to their last finite values, and
/// every supervisor's fault() is called before the next task steps.
struct Fault {
  const char* task = "";    ///< the task's name in the scenario
  const char* signal = "";  ///< the signal it wrote
  double value = 0;         ///< the first value that was not finite
  std::int64_t tick = 0;
};

/// Non-real-time facts about the run, handed to configure().
struct ConfigContext {
  std::string instance;      ///< the task's name in the scenario ("plant" for the plant)
  double base_rate_hz = 0;   ///< executive base rate
  double rate_hz = 0;        ///< this plugin's own rate (the plant: base rate)
  std::uint64_t seed = 0;    ///< seed of the run; derive streams with stream_seed()
  std::string scenario_file; ///< path of the scenario
  std::string vehicle_file;  ///< path of the vehicle file, "" when none
  const State* initial_state = nullptr;  ///< plants: initial body state from the scenario
  /// Tasks: where step() reports events; never null (valid until deactivate()).
  EventSink* events = nullptr;

  /// A seed for a named random stream of this instance, derived from the
  /// run's seed, stable across runs and platforms.
  std::uint64_t stream_seed(std::string_view stream) const noexcept;
};

/// Handed to step()/advance(); real-time.
struct StepContext {
  std::int64_t tick = 0;  ///< base-rate tick index, 0 at start
  double t = 0;           ///< simulated time of this tick [s] = tick / base_rate
  double dt = 0;          ///< this plugin's own period [s]
};

/// A task plugin: estimator, haptic, controller, allocator, monitor, ...
class Task {
 public:
  virtual ~Task() = default;
  /// Non-real-time. May throw ConfigError.
  virtual void configure(const Params& params, const Ports& ports, const ConfigContext& ctx) = 0;
  /// Non-real-time. Reset internal state for a run starting at ctx.t.
  virtual void activate(const StepContext& ctx) { (void)ctx; }
  /// Real-time. Read inputs, write outputs.
  virtual void step(const StepContext& ctx) noexcept = 0;
  /// Non-real-time.
  virtual void deactivate() noexcept {}
  /// Real-time. Change a parameter declared tunable(); the executive has
  /// checked name, type and range at load. Return false to refuse.
  virtual bool set_param(std::string_view name, double value) noexcept {
    (void)name; (void)value;
    return false;
  }
  /// Real-time. A timeline `swap` event made this instance the task's plugin
  /// at tick ctx.tick, in place of another one; its step() follows at once.
  /// Initialise from the inputs as they are now (the current state and
  /// reference) so the output does not jump: reset integrators, set filters
  /// to the current input. The default does nothing (right for a plugin
  /// whose output is a function of its inputs).
  virtual void hand_over(const StepContext& ctx) noexcept { (void)ctx; }
  /// Real-time, supervisors only (category "supervisor"): another task's
  /// output was not finite at this tick (see Fault). The default ignores it.
  virtual void fault(const Fault& fault) noexcept { (void)fault; }
};

/// A plant plugin: the simulated (or real) vehicle.
class Plant {
 public:
  virtual ~Plant() = default;
  /// Non-real-time. May throw ConfigError.
  virtual void configure(const Params& params, const Ports& ports, const ConfigContext& ctx) = 0;
  /// Non-real-time. Reset to the initial state at ctx.t and write outputs.
  virtual void activate(const StepContext& ctx) = 0;
  /// Real-time. Advance from ctx.t to ctx.t + ctx.dt holding the inputs as
  /// they are now, then write the outputs for the new time. Return false on
  /// an unrecoverable failure (solver error, non-finite state): the executive
  /// ends the run with an error, keeping the log.
  virtual bool advance(const StepContext& ctx) noexcept = 0;
  /// Non-real-time.
  virtual void deactivate() noexcept {}
  /// Real-time. As Task::set_param.
  virtual bool set_param(std::string_view name, double value) noexcept {
    (void)name; (void)value;
    return false;
  }
  /// Non-real-time: a one-line reason for the last advance() failure.
  virtual std::string failure_reason() const { return "plant failed"; }
};

/// What a plugin library exports, through OMNIEXEC_REGISTER_TASK/PLANT.
struct PluginDescriptor {
  std::uint32_t abi_version;  ///< must stay the first member in every ABI version
  std::uint32_t signal_layout;
  const char* name;      ///< unique plugin name, e.g. "pid"
  const char* category;  ///< "controller", "estimator", "allocator", "plant", ...
  const char* version;   ///< the plugin's own version, e.g. "1.0.0"
  PluginKind kind;
  void (*describe)(PluginSpec&);
  Task* (*create_task)();
  Plant* (*create_plant)();
};

/// Name of the C entry symbol every plugin library exports.
inline constexpr const char* kPluginEntrySymbol = "omniexec_plugin_entry";

}  // namespace omniexec

#define OMNIEXEC_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))

/// Register a Task class. The class needs a public default constructor and
/// `static void describe(omniexec::PluginSpec&)`. One per shared library.
#define OMNIEXEC_REGISTER_TASK(Class, name, category, version)                  \
  OMNIEXEC_PLUGIN_EXPORT const ::omniexec::PluginDescriptor* omniexec_plugin_entry() { \
    static const ::omniexec::PluginDescriptor d{                                \
        ::omniexec::kAbiVersion, ::omniexec::signal_layout_hash(), name, category, version, \
        ::omniexec::PluginKind::Task, &Class::describe,                         \
        []() -> ::omniexec::Task* { return new Class(); }, nullptr};           \
    return &d;                                                                  \
  }

/// Register a Plant class, as OMNIEXEC_REGISTER_TASK.
#define OMNIEXEC_REGISTER_PLANT(Class, name, version)                           \
  OMNIEXEC_PLUGIN_EXPORT const ::omniexec::PluginDescriptor* omniexec_plugin_entry() { \
    static const ::omniexec::PluginDescriptor d{                                \
        ::omniexec::kAbiVersion, ::omniexec::signal_layout_hash(), name, "plant", version, \
        ::omniexec::PluginKind::Plant, &Class::describe, nullptr,               \
        []() -> ::omniexec::Plant* { return new Class(); }};                   \
    return &d;                                                                  \
  }
