// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Task "dryden" (disturbance): the wind on the vehicle, as the external
// wrench the plants already take (README.md has the model, parameters and
// sources). Wind in W = mean + turbulence + gusts; the force is quadratic
// drag on the air velocity relative to the vehicle:
//
//   v_air = w_wind - v_WB_W,  f_W = 1/2 rho C_d A |v_air| v_air
//
// Turbulence: the Dryden forms of MIL-F-8785C (low altitude, frozen field
// carried past the vehicle at V = max(|mean wind|, v_min)), driven by unit
// white noise, each discretised by the bilinear transform at this task's
// period:
//   H_u(s) = sigma_u sqrt(2 L_u / (pi V)) / (1 + (L_u / V) s)
//   H_v(s) = sigma_v sqrt(L_v / (pi V)) (1 + sqrt(3) (L_v / V) s) / (1 + (L_v / V) s)^2   (v, w alike)
// u along the mean wind, v across it (horizontal), w vertical.
// Gust: a 1-cosine pulse of amplitude A and length d (m) along the mean
// wind's direction (or x_W without mean wind) at t_gust.

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <numbers>

#include "omniexec/plugin.hpp"
#include "omniquad/plugin_util.hpp"
#include "omniquad/sensor_noise.hpp"

namespace omniexec::plugins {
namespace {

using Vec3 = Eigen::Vector3d;

/// A second-order section y = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2) x.
struct Biquad {
  double b0 = 0, b1 = 0, b2 = 0, a1 = 0, a2 = 0;
  double x1 = 0, x2 = 0, y1 = 0, y2 = 0;
  double step(double x) noexcept {
    const double y = b0 * x + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
    x2 = x1;
    x1 = x;
    y2 = y1;
    y1 = y;
    return y;
  }
  void clear() noexcept { x1 = x2 = y1 = y2 = 0; }
  /// Bilinear transform of (n0 + n1 s + n2 s^2) / (d0 + d1 s + d2 s^2) at period T.
  void set(double n0, double n1, double n2, double d0, double d1, double d2, double T) {
    const double k = 2.0 / T;
    const double A0 = d0 + d1 * k + d2 * k * k, A1 = 2 * d0 - 2 * d2 * k * k, A2 = d0 - d1 * k + d2 * k * k;
    const double B0 = n0 + n1 * k + n2 * k * k, B1 = 2 * n0 - 2 * n2 * k * k, B2 = n0 - n1 * k + n2 * k * k;
    b0 = B0 / A0;
    b1 = B1 / A0;
    b2 = B2 / A0;
    a1 = A1 / A0;
    a2 = A2 / A0;
  }
};

constexpr double kFeet = 0.3048;  // m per ft (MIL-F-8785C gives its lengths in ft)

class Dryden final : public Task {
 public:
  static void describe(PluginSpec& spec) {
    spec.description("wind on the vehicle: mean wind, Dryden turbulence (MIL-F-8785C, low altitude), 1-cosine "
                     "gusts; quadratic drag on the relative air velocity; output an external wrench in W");
    spec.param_array("mean_wind", {0.0, 0.0, 0.0}).unit("m/s").range(-60.0, 60.0).doc("mean wind in W");
    spec.param_double("wind_at_6m", 0.0).unit("m/s").range(0.0, 60.0)
        .doc("W20, the wind speed at 20 ft that sets the turbulence intensity: sigma_w = 0.1 W20 (0: no turbulence)");
    spec.param_double("altitude", 2.0).unit("m").range(0.5, 300.0)
        .doc("height for the turbulence scales (MIL-F-8785C low altitude, below 1000 ft)");
    spec.param_double("min_airspeed", 1.0).unit("m/s").positive()
        .doc("the speed V that carries the frozen turbulence past a hovering vehicle, at least this");
    spec.param_double("gust_amplitude", 0.0).unit("m/s").range(-60.0, 60.0).doc("1-cosine gust amplitude");
    spec.param_double("gust_length", 10.0).unit("m").positive().doc("1-cosine gust length d (the gust lasts d / V)");
    spec.param_double("gust_at", -1.0).unit("s").doc("when the gust starts (< 0: none)");
    spec.param_double("air_density", 1.225).unit("kg/m^3").positive().doc("rho");
    spec.param_double("drag_area", 0.05).unit("m^2").nonnegative()
        .doc("C_d A of the vehicle (isotropic; a 0.5 m multirotor: about 0.02 to 0.1 m^2, assumption)");
    spec.input<State>("state", "the vehicle's velocity v_WB_W (the plant's true state)");
    spec.output<Wrench>("external_wrench", "drag force of the wind in W [N] (frame 0), no torque");
    spec.output<Wrench>("wind", "the wind velocity in W in .f [m/s] (frame 0), for the log");
  }

  void configure(const Params& params, const Ports& ports, const ConfigContext& ctx) override {
    const auto m = params.get_array("mean_wind");
    mean_ = Vec3(m[0], m[1], m[2]);
    const double w20 = params.get_double("wind_at_6m");
    const double h_ft = params.get_double("altitude") / kFeet;
    // MIL-F-8785C low altitude: L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2 (ft);
    // sigma_w = 0.1 W20, sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4.
    const double c = 0.177 + 0.000823 * h_ft;
    const double L_w = h_ft * kFeet;
    const double L_uv = h_ft / std::pow(c, 1.2) * kFeet;
    sigma_w_ = 0.1 * w20;
    sigma_uv_ = sigma_w_ / std::pow(c, 0.4);
    V_ = std::max(mean_.norm(), params.get_double("min_airspeed"));
    const double T = 1.0 / ctx.rate_hz;
    const double tu = L_uv / V_, tw = L_w / V_;
    // The forms are normalised for white noise of one-sided spectral density
    // 1 per rad/s: sampled at T that is variance pi / T (each form's output
    // variance is then its sigma^2; README derives it).
    hu_.set(sigma_uv_ * std::sqrt(2.0 * L_uv / (std::numbers::pi * V_)), 0, 0, 1, tu, 0, T);
    const double kv = sigma_uv_ * std::sqrt(L_uv / (std::numbers::pi * V_));
    hv_.set(kv, kv * std::sqrt(3.0) * tu, 0, 1, 2 * tu, tu * tu, T);
    const double kw = sigma_w_ * std::sqrt(L_w / (std::numbers::pi * V_));
    hw_.set(kw, kw * std::sqrt(3.0) * tw, 0, 1, 2 * tw, tw * tw, T);
    noise_scale_ = std::sqrt(std::numbers::pi / T);
    // Axes of the turbulence: u along the mean wind (horizontal part), v across, w up.
    Vec3 u = Vec3(mean_.x(), mean_.y(), 0.0);
    u = u.norm() > 1e-9 ? Vec3(u.normalized()) : Vec3::UnitX();
    u_axis_ = u;
    v_axis_ = Vec3::UnitZ().cross(u);
    gust_amp_ = params.get_double("gust_amplitude");
    gust_len_ = params.get_double("gust_length");
    gust_at_ = params.get_double("gust_at");
    half_rho_cda_ = 0.5 * params.get_double("air_density") * params.get_double("drag_area");
    seed_ = ctx.stream_seed("turbulence");
    state_ = &ports.input<State>("state");
    out_ = &ports.output<Wrench>("external_wrench");
    wind_out_ = &ports.output<Wrench>("wind");
  }

  void activate(const StepContext&) override {
    rng_.reseed(seed_);
    hu_.clear();
    hv_.clear();
    hw_.clear();
    *out_ = Wrench{};
    *wind_out_ = Wrench{};
  }

  void step(const StepContext& ctx) noexcept override {
    Vec3 wind = mean_;
    if (sigma_w_ > 0) {
      const double u = hu_.step(noise_scale_ * rng_.normal());
      const double v = hv_.step(noise_scale_ * rng_.normal());
      const double w = hw_.step(noise_scale_ * rng_.normal());
      wind += u * u_axis_ + v * v_axis_ + w * Vec3::UnitZ();
    }
    if (gust_at_ >= 0 && gust_amp_ != 0) {
      const double s = (ctx.t - gust_at_) * V_;  // distance travelled into the gust
      if (s >= 0 && s <= gust_len_) wind += gust_amp_ / 2 * (1 - std::cos(std::numbers::pi * s / (gust_len_ / 2))) * u_axis_;
    }
    Vec3 v = Vec3::Zero();
    if (omniquad::finite3(state_->v_WB_W)) v = Vec3(state_->v_WB_W[0], state_->v_WB_W[1], state_->v_WB_W[2]);
    const Vec3 air = wind - v;
    const Vec3 f = half_rho_cda_ * air.norm() * air;
    for (int i = 0; i < 3; ++i) {
      out_->f[i] = f[i];
      out_->tau[i] = 0;
      wind_out_->f[i] = wind[i];
      wind_out_->tau[i] = 0;
    }
    out_->frame = kWrenchInWorld;
    wind_out_->frame = kWrenchInWorld;
  }

 private:
  Vec3 mean_ = Vec3::Zero(), u_axis_ = Vec3::UnitX(), v_axis_ = Vec3::UnitY();
  double sigma_w_ = 0, sigma_uv_ = 0, V_ = 1, noise_scale_ = 1;
  Biquad hu_, hv_, hw_;
  double gust_amp_ = 0, gust_len_ = 10, gust_at_ = -1, half_rho_cda_ = 0;
  std::uint64_t seed_ = 0;
  omniquad::NoiseGenerator rng_;
  const State* state_ = nullptr;
  Wrench* out_ = nullptr;
  Wrench* wind_out_ = nullptr;
};

}  // namespace
}  // namespace omniexec::plugins

OMNIEXEC_REGISTER_TASK(omniexec::plugins::Dryden, "dryden", "disturbance", "1.0.0")
