// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// Test plant "integrator": x(t + dt) = x(t) + u dt, exact for a held u.
// Optionally fails (advance() returns false) at a given time, or writes an
// infinite x at a given time without saying so (a plant that does not check
// its own state).
#include <cmath>

#include "omniexec/plugin.hpp"

namespace {
class Integrator final : public omniexec::Plant {
 public:
  static void describe(omniexec::PluginSpec& spec) {
    spec.description("test plant: x' = u");
    spec.input<omniexec::Scalar>("u", "rate of x", true);
    spec.output<omniexec::Scalar>("x", "integral of u");
    spec.param_double("x0", 0.0).doc("initial value");
    spec.param_double("fail_at", -1.0).unit("s").doc("advance() fails from this time (< 0: never)");
    spec.param_double("inf_at", -1.0).unit("s").doc("x becomes +inf from this time, advance() still succeeds (< 0: never)");
  }
  void configure(const omniexec::Params& p, const omniexec::Ports& ports,
                 const omniexec::ConfigContext&) override {
    x0_ = p.get_double("x0");
    fail_at_ = p.get_double("fail_at");
    inf_at_ = p.get_double("inf_at");
    u_ = &ports.input<omniexec::Scalar>("u");
    x_ = &ports.output<omniexec::Scalar>("x");
  }
  void activate(const omniexec::StepContext&) override { x_->value = x0_; }
  bool advance(const omniexec::StepContext& ctx) noexcept override {
    if (fail_at_ >= 0 && ctx.t >= fail_at_) return false;
    x_->value += u_->value * ctx.dt;
    if (inf_at_ >= 0 && ctx.t >= inf_at_) {
      x_->value = HUGE_VAL;
      return true;
    }
    return std::isfinite(x_->value);
  }
  std::string failure_reason() const override { return "integrator told to fail"; }

 private:
  double x0_ = 0, fail_at_ = -1, inf_at_ = -1;
  const omniexec::Scalar* u_ = nullptr;
  omniexec::Scalar* x_ = nullptr;
};
}  // namespace

OMNIEXEC_REGISTER_PLANT(Integrator, "integrator", "0.1.0")
