// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// The signal graph: the plant and task plugins of a scenario, loaded,
// their parameters validated, their rates checked, their ports wired to
// signals, the tasks ordered (producer before consumer, ties by name), one
// preallocated bus of doubles holding every signal, every port bound into
// it, and the lookups the other layers use (signals by name, expression
// names, bus indices). The bottom layer of the executive:
//
//   scenario (plain data) -> SignalGraph -> Timeline, Measurements, LogLayout
//                                        -> Executive (start, tick, run, finish) -> summary
//
// Non-real-time, except FiniteGuard::ok() and the bus itself.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "expr.hpp"
#include "loader.hpp"
#include "params.hpp"
#include "port_table.hpp"
#include "scenario.hpp"
#include "timing.hpp"

namespace omniexec {

struct Instance;
class EventLog;

/// One signal's place on the bus.
struct SignalSlot {
  std::string name;
  SignalType type;
  std::size_t offset = 0;  ///< in doubles, into the bus
  /// Who writes it: the `signals:` section, the plant, or a task (nobody:
  /// the private storage of an unconnected optional input or a delayed copy).
  enum class Producer : std::uint8_t { kNone, kScenario, kPlant, kTask } producer = Producer::kNone;
  const Instance* producer_instance = nullptr;  ///< kPlant, kTask
  std::string producer_port;
  std::vector<std::string> consumers;  ///< "task.port"
  bool internal() const noexcept { return producer == Producer::kNone; }
  /// "scenario", "plant" or "task <name>" (for messages).
  std::string producer_text() const;
};

/// Parts of the bus (offsets and lengths in doubles) whose values must be
/// finite: the fields of a set of ports that declare no NaN meaning
/// (FieldInfo::nan). Fields with a NaN meaning may be NaN, never infinite.
struct FiniteGuard {
  struct Range {
    std::uint32_t offset = 0, n = 0;
  };
  std::vector<Range> finite;  ///< no NaN, no infinity
  std::vector<Range> no_inf;  ///< NaN allowed (it means something), no infinity

  void add(std::size_t slot_offset, SignalType type);
  bool empty() const noexcept { return finite.empty() && no_inf.empty(); }
  /// Real-time: true when every guarded value is as declared.
  bool ok(const double* bus) const noexcept;
  /// Real-time: bus index of the first value that is not as declared, or -1.
  std::int64_t first_bad(const double* bus) const noexcept;
};

/// The plant or a task: its plugin, configuration and place in the graph.
struct Instance {
  bool is_plant = false;
  std::shared_ptr<LoadedPlugin> lib;  // declared first: destroyed last
  std::unique_ptr<Task> task;
  std::unique_ptr<Plant> plant;
  PluginConfig config;
  ParamSet params;
  PortTable ports;
  std::int64_t divisor = 1;  ///< steps every `divisor` base ticks
  double dt = 0;             ///< its period, s
  Histogram timing;          ///< compute time per call
  FiniteGuard outputs_guard; ///< its outputs (tasks: after step; the plant: after advance)
  /// A supervisor (descriptor category "supervisor"): the executive hands it
  /// other tasks' non-finite outputs instead of failing the run.
  bool supervisor = false;
  /// Every output port's storage on the bus, and (in runs with a supervisor)
  /// their values after the last step whose outputs were all finite.
  std::vector<FiniteGuard::Range> output_ranges;
  std::vector<double> last_good;
  bool faulty = false;  ///< its last step wrote a non-finite output
  EventSink* events = nullptr;  ///< tasks: its events' sink (the executive's for it)
  /// Real-time: keep the outputs as they are now as the last good ones /
  /// put the last good ones back on the bus.
  void save_outputs(const double* bus) noexcept;
  void restore_outputs(double* bus) const noexcept;
  /// The plugin stepping now: config.plugin, or after a swap the swapped-in
  /// one's (a pointer, so the swap on the tick assigns no string).
  const std::string* running = nullptr;
  const std::string& plugin_now() const { return running ? *running : config.plugin; }
  /// "task controller (plugin pid)" or "plant (plugin cvode)".
  std::string describe() const;
};

/// A replacement plugin waiting for its timeline swap (configured at load).
struct SwapSlot {
  std::shared_ptr<LoadedPlugin> lib;  // declared first: destroyed last
  std::unique_ptr<Task> task;         // after the swap: the plugin it replaced
  ParamSet params;
  PortTable ports;
  PluginConfig config;
  Instance* target = nullptr;  ///< the task it replaces
  std::string refused;         ///< why configure() failed ("" = ready)
  bool done = false;
};

class SignalGraph {
 public:
  /// Load the plant and the tasks, validate parameters, rates and remaps,
  /// wire, order, allocate the bus and bind every port (a FiniteGuard on
  /// every output when `check_finite`). Throws ScenarioError.
  SignalGraph(const Scenario& scenario, PluginLoader& loader, bool check_finite);
  SignalGraph(const SignalGraph&) = delete;
  SignalGraph& operator=(const SignalGraph&) = delete;

  /// Create and configure() the plant, then every task in execution order,
  /// then the replacement plugins of swap events (a refusal there only
  /// cancels the swap). Throws ScenarioError for a refused configuration.
  void configure(PluginLoader& loader, EventLog* events);
  /// Every plugin's deactivate(): tasks, waiting replacements, plant.
  void deactivate_all() noexcept;

  Instance& plant() { return *plant_; }
  const Instance& plant() const { return *plant_; }
  /// Tasks in execution order.
  const std::vector<std::unique_ptr<Instance>>& tasks() const { return tasks_; }
  std::vector<std::unique_ptr<SwapSlot>>& swaps() { return swaps_; }
  const std::vector<std::unique_ptr<SwapSlot>>& swaps() const { return swaps_; }
  /// "plant" or a task by name; nullptr when unknown.
  Instance* find_instance(std::string_view name);

  double* bus() { return bus_.data(); }
  const double* bus() const { return bus_.data(); }
  /// The copies behind delayed inputs (offsets in doubles): made after the
  /// tasks of each tick, and once at the start.
  struct DelayCopy {
    std::size_t from, to, n;
  };
  void copy_delayed() noexcept;

  const std::vector<SignalSlot>& slots() const { return slots_; }
  /// A (non-internal) signal by name; nullptr when unknown.
  const SignalSlot* find(std::string_view name) const;
  /// Every (non-internal) signal name, sorted, comma separated ("a, b, c"),
  /// for the messages that list what exists.
  std::string signal_list() const;
  /// An expression name "signal.field" or "signal.field.component" bound to
  /// the bus; nullopt when there is no such signal, field or component.
  std::optional<ExprBinding> resolve(std::string_view name) const;
  /// Real-time: the signal (or internal storage) that holds a bus index;
  /// nullptr when none does.
  const SignalSlot* slot_at(std::int64_t index) const noexcept;
  /// "signal.field.component" of a bus index.
  std::string bus_name(std::int64_t index) const;
  /// The signals, producers and consumers, one line each (omniexec check).
  std::string describe_signals() const;

 private:
  void load(Instance& inst, PluginLoader& loader, bool is_plant);
  void wire();
  void order_tasks();
  void allocate_and_bind(bool check_finite);
  ConfigContext context_for(const std::string& instance, std::int64_t divisor) const;
  ParamSet validate(const LoadedPlugin& lib, const PluginConfig& config) const;
  void prepare_swap(const PluginConfig& pc, PluginLoader& loader);

  const Scenario& scenario_;
  EventLog* events_ = nullptr;  // set by configure()
  std::unique_ptr<Instance> plant_;
  std::vector<std::unique_ptr<Instance>> tasks_;  // execution order
  std::vector<std::unique_ptr<SwapSlot>> swaps_;  // as Scenario::swaps
  std::vector<SignalSlot> slots_;
  std::vector<double> bus_;
  std::vector<DelayCopy> delay_copies_;
};

}  // namespace omniexec
