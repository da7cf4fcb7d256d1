// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// A host for one plugin outside a scenario: loads it through the real loader
// (same search path as the executive), validates its parameters exactly as
// the scenario loader does (YAML text, vehicle file defaults, ranges), and
// binds its ports to storage of its own that the caller reads and writes.
// Used by every plugin's own test, by out-of-tree plugins' tests, and by
// programs that drive one plugin (omniexec-joystick drives the operator and
// haptic plugins, the vehicle tool's envelope drives the allocator).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "omniexec/plugin.hpp"

namespace omniexec {

struct HarnessOptions {
  double base_rate_hz = 1000.0;
  double rate_hz = 0.0;           ///< 0 = base rate
  std::uint64_t seed = 1;
  std::string vehicle_file;       ///< optional vehicle YAML file
  State initial_state{};          ///< plants only; q_WB defaults to identity
  bool has_initial_state = false;
};

/// An event a task reported through ConfigContext::events, with the tick
/// of the step that reported it.
struct HarnessEvent {
  std::int64_t tick = 0;
  double t = 0;
  Event event;
};

class PluginHarness {
 public:
  /// Load `plugin` (e.g. "pid") and validate `params_yaml` (a YAML map, e.g.
  /// "{kp: [1, 1, 1]}"). Throws omniexec::ConfigError with the loader's or
  /// the validator's message.
  explicit PluginHarness(std::string plugin, std::string params_yaml = "{}",
                         HarnessOptions options = {});
  ~PluginHarness();
  PluginHarness(const PluginHarness&) = delete;
  PluginHarness& operator=(const PluginHarness&) = delete;

  /// Storage behind an input port (write it before step()).
  template <class T>
  T& input(std::string_view port) {
    return *static_cast<T*>(storage(port, SignalTraits<T>::type, true));
  }
  /// Storage behind an output port.
  template <class T>
  const T& output(std::string_view port) const {
    return *static_cast<const T*>(
        const_cast<PluginHarness*>(this)->storage(port, SignalTraits<T>::type, false));
  }

  void configure();           ///< throws ConfigError
  void activate(double t0 = 0.0);
  /// One period of this plugin: Task::step or Plant::advance at the current
  /// time, then time moves on by the plugin's period. Returns the advance()
  /// result for plants, true for tasks.
  bool step();
  bool set_param(std::string_view name, double value);
  /// Tasks: hand them a Fault as the executive does for a supervisor (at
  /// the current tick), before the next step().
  void fault(const char* task, const char* signal, double value);
  /// The events the plugin reported so far (the first 4096).
  const std::vector<HarnessEvent>& events() const;

  double time() const;
  std::int64_t tick() const;
  const PluginSpec& spec() const;
  const PluginDescriptor& descriptor() const;
  Task* task();
  Plant* plant();

 private:
  void* storage(std::string_view port, SignalType type, bool input);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace omniexec
