// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// Test plugin "broken_controller": a deliberately broken controller stage.
// It passes a controller's wrench through (wrench_in -> wrench_cmd) until
// nan_at, then writes NaN in every force and torque component: a controller
// whose arithmetic broke in flight (tests/scenarios/failsafe_nan.yaml).
#include <limits>

#include "omniexec/plugin.hpp"

namespace {
class BrokenController final : public omniexec::Task {
 public:
  static void describe(omniexec::PluginSpec& spec) {
    spec.description("test controller stage: wrench_cmd = wrench_in, NaN from nan_at on");
    spec.input<omniexec::Wrench>("wrench_in", "a controller's command");
    spec.output<omniexec::Wrench>("wrench_cmd", "the same, NaN from nan_at");
    spec.param_double("nan_at", 5.0).unit("s").doc("NaN from this time on (< 0: never)");
  }
  void configure(const omniexec::Params& p, const omniexec::Ports& ports, const omniexec::ConfigContext&) override {
    nan_at_ = p.get_double("nan_at");
    in_ = &ports.input<omniexec::Wrench>("wrench_in");
    out_ = &ports.output<omniexec::Wrench>("wrench_cmd");
  }
  void step(const omniexec::StepContext& ctx) noexcept override {
    *out_ = *in_;
    if (nan_at_ >= 0 && ctx.t >= nan_at_) {
      for (int i = 0; i < 3; ++i) out_->f[i] = out_->tau[i] = std::numeric_limits<double>::quiet_NaN();
    }
  }

 private:
  double nan_at_ = -1;
  const omniexec::Wrench* in_ = nullptr;
  omniexec::Wrench* out_ = nullptr;
};
}  // namespace

OMNIEXEC_REGISTER_TASK(BrokenController, "broken_controller", "controller", "0.1.0")
