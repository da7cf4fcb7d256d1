// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// Test plugin "relay": out = gain * in + offset + aux. Records its own step
// count so scheduler tests can check rates, order and holds. With nan_at >= 0
// it is a deliberately broken controller: out is NaN from that time on.
#include <limits>

#include "omniexec/plugin.hpp"

namespace {
class Relay final : public omniexec::Task {
 public:
  static void describe(omniexec::PluginSpec& spec) {
    spec.description("test task: out = gain * in + offset + aux");
    spec.input<omniexec::Scalar>("in", "input value");
    spec.input<omniexec::Scalar>("aux", "added to the output", true);
    spec.output<omniexec::Scalar>("out", "gain * in + offset + aux");
    spec.output<omniexec::Scalar>("steps", "number of step() calls");
    spec.param_double("gain", 1.0).unit("1").range(-10, 10).doc("multiplier");
    spec.param_double("offset", 1.0).unit("1").tunable().range(-100, 100).vehicle("body.offset").doc("added");
    spec.param_bool("fail_configure", false).doc("configure() throws when true");
    spec.param_int("count", 3).range(0, 10).tunable().doc("an int parameter (tunable, but set_param refuses it)");
    spec.param_string("label", "x").doc("a string parameter");
    spec.param_array("weights", std::vector<double>{1, 2, 3}).range(0, 5).doc("an array");
    spec.param_double("mass").unit("kg").vehicle("body.mass").range(0, 100).doc("from vehicle");
    spec.param_double("nan_at", -1.0).unit("s").doc("out is NaN from this time on (< 0: never)");
  }
  void configure(const omniexec::Params& p, const omniexec::Ports& ports,
                 const omniexec::ConfigContext&) override {
    if (p.get_bool("fail_configure")) {
      throw omniexec::ConfigError("relay refuses: fail_configure is true");
    }
    gain_ = p.get_double("gain");
    offset_ = p.get_double("offset");
    nan_at_ = p.get_double("nan_at");
    in_ = &ports.input<omniexec::Scalar>("in");
    aux_ = &ports.input<omniexec::Scalar>("aux");
    out_ = &ports.output<omniexec::Scalar>("out");
    steps_ = &ports.output<omniexec::Scalar>("steps");
  }
  void activate(const omniexec::StepContext&) override { steps_->value = 0; }
  void step(const omniexec::StepContext& ctx) noexcept override {
    out_->value = gain_ * in_->value + offset_ + aux_->value;
    if (nan_at_ >= 0 && ctx.t >= nan_at_) out_->value = std::numeric_limits<double>::quiet_NaN();
    steps_->value += 1;
  }
  bool set_param(std::string_view name, double value) noexcept override {
    if (name != "offset") return false;
    offset_ = value;
    return true;
  }

 private:
  double gain_ = 1, offset_ = 0, nan_at_ = -1;
  const omniexec::Scalar* in_ = nullptr;
  const omniexec::Scalar* aux_ = nullptr;
  omniexec::Scalar* out_ = nullptr;
  omniexec::Scalar* steps_ = nullptr;
};
}  // namespace

OMNIEXEC_REGISTER_TASK(Relay, "relay", "test", "0.1.0")
