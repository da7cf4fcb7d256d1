// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// Test plugin "watchdog": a minimal supervisor (category "supervisor") for
// the executive's tests. faults = the number of fault() calls so far,
// last_fault_tick = the tick of the last one; each step emits
// events_per_step events (kind "tick"); from nan_at on its own output is NaN.
#include <limits>

#include "omniexec/plugin.hpp"

namespace {
class Watchdog final : public omniexec::Task {
 public:
  static void describe(omniexec::PluginSpec& spec) {
    spec.description("test supervisor: counts the faults handed to it, emits events");
    spec.input<omniexec::Scalar>("in", "read, so it runs after its producer", true);
    spec.output<omniexec::Scalar>("faults", "fault() calls so far");
    spec.output<omniexec::Scalar>("last_fault_tick", "tick of the last fault() (-1: none)");
    spec.param_int("events_per_step", 0).range(0, 100).doc("events emitted by each step");
    spec.param_double("nan_at", -1.0).unit("s").doc("faults is NaN from this time on (< 0: never)");
  }
  void configure(const omniexec::Params& p, const omniexec::Ports& ports, const omniexec::ConfigContext& ctx) override {
    per_step_ = p.get_int("events_per_step");
    nan_at_ = p.get_double("nan_at");
    faults_ = &ports.output<omniexec::Scalar>("faults");
    last_ = &ports.output<omniexec::Scalar>("last_fault_tick");
    events_ = ctx.events;
  }
  void activate(const omniexec::StepContext&) override {
    count_ = 0;
    last_->value = -1;
  }
  void fault(const omniexec::Fault& f) noexcept override {
    ++count_;
    last_->value = static_cast<double>(f.tick);
    omniexec::Event e;
    e.kind = "fault_seen";
    e.from = f.task;    // the executive's strings outlive the run
    e.to = f.signal;
    e.value = f.value;
    events_->emit(e);
  }
  void step(const omniexec::StepContext& ctx) noexcept override {
    faults_->value = static_cast<double>(count_);
    for (std::int64_t i = 0; i < per_step_; ++i) {
      omniexec::Event e;
      e.kind = "tick";
      e.value = static_cast<double>(ctx.tick);
      events_->emit(e);
    }
    if (nan_at_ >= 0 && ctx.t >= nan_at_) faults_->value = std::numeric_limits<double>::quiet_NaN();
  }

 private:
  std::int64_t per_step_ = 0, count_ = 0;
  double nan_at_ = -1;
  omniexec::Scalar* faults_ = nullptr;
  omniexec::Scalar* last_ = nullptr;
  omniexec::EventSink* events_ = nullptr;
};
}  // namespace

OMNIEXEC_REGISTER_TASK(Watchdog, "watchdog", "supervisor", "0.1.0")
