// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Plant "cvode": the omnidirectional tilt-rotor quadrotor as one rigid body,
// integrated by SUNDIALS CVODE through omniexec::OdeIntegrator, driven by
// the shared actuator models (omniquad/actuators.hpp).
//
// Rigid-body dynamics (the paper's eq. 1, M v' + C v + g = tau_a + tau_ext,
// written out with the linear part in W and the angular part in B):
//
//   p_WB'   = v_WB_W
//   m v_WB_W' = R_WB (f_a_B + f_drag_B) + f_ext_W + f_c_W - m g e_z
//   J w_WB_B' = tau_a_B + tau_drag_B + tau_ext_B + tau_c_B - w_WB_B x (J w_WB_B)
//   q_WB'   = 1/2 q_WB (x) [0; w_WB_B]
//
// [f_a_B; tau_a_B] = omniquad::wrench_from_actuators(omega(t), alpha(t)):
// thrust f_i = k_f omega_i^2 along n_i(alpha_i), drag torque s_i k_m f_i n_i,
// with omega(t), alpha(t) the exact actuator values at the solver's time t
// inside the tick. Drag: f_drag_B = -D_t R_WB^T v_WB_W, tau_drag_B = -D_r w_WB_B.
// Wall contact (omniquad/contact.hpp, the law the Simbody plant shares):
// f_c_W on the stick tip p_WB + R_WB L e_x, tau_c_B = (L e_x) x R_WB^T f_c_W,
// evaluated at the solver's own state in every right-hand side; the ground
// (the same law at the landing gear's feet, plane z = ground_height) likewise,
// its force in f_c_W and its torque in tau_c_B.
// m and J: total mass and the inertia with all tilts at zero, constant: the
// standard approximation for a tilt-rotor as one rigid body (each arm
// group's CoM lies on its tilt axis, so tilting only turns its own small
// inertia about that axis: its across and up moments differ by 1e-4 kg m^2,
// J's entries are about 0.1). The Simbody plant models the moving arm groups.
// See README.md for parameters, ports and sources.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string>

#include "omniexec/format.hpp"
#include "omniexec/ode.hpp"
#include "omniexec/plugin.hpp"
#include "omniquad/actuators.hpp"
#include "omniquad/contact.hpp"
#include "omniquad/sensor_noise.hpp"
#include "omniquad/plant_interface.hpp"
#include "omniquad/plugin_util.hpp"
#include "omniquad/vehicle.hpp"

namespace omniexec::plugins {
namespace {

using omniquad::kRotors;
using omniquad::Mat3;
using omniquad::Vec3;
using omniquad::Vec6;
using ConstMap3 = Eigen::Map<const Eigen::Vector3d>;
using Map3 = Eigen::Map<Eigen::Vector3d>;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kStates = 13;  // p_WB (3), v_WB_W (3), q_WB (4: w x y z), w_WB_B (3)
// The outputs carry the quaternion normalised at every tick. The
// integrator's own copy is renormalised (a restart at the normalised state)
// only when its norm has drifted this far from 1: the dynamics do not depend
// on |q| (rhs() builds R_WB from q / |q|, and q' = 1/2 q (x) [0; w] is linear
// in q, so q / |q| evolves the same), while a restart costs about 5 us and
// CVODE's history. Measured: at 1e-9 the default run restarted 318 times in
// 20 s, at 1e-6 never.
constexpr double kQuaternionDrift = 1e-6;

constexpr std::array<const char*, kStates> kStateNames{
    "p_WB.x", "p_WB.y", "p_WB.z", "v_WB_W.x", "v_WB_W.y", "v_WB_W.z", "q_WB.w",
    "q_WB.x", "q_WB.y", "q_WB.z", "w_WB_B.x", "w_WB_B.y", "w_WB_B.z"};

using omniexec::format_double;

// The rigid body, x = (p_WB, v_WB_W, q_WB, w_WB_B). rhs() is real-time.
struct RigidBody final : OdeSystem {
  const omniquad::VehicleParams* vehicle = nullptr;
  const omniquad::ActuatorModels* actuators = nullptr;
  const omniquad::ContactParams* contact = nullptr;  // the wall (contact->enabled: there is one)
  const omniquad::GroundParams* ground = nullptr;    // the ground (ground->enabled: there is one)
  double mass = 1.0;
  double inv_mass = 1.0;
  double gravity = 9.81;
  Mat3 inertia = Mat3::Identity();      // J about the CoM = body origin, in B
  Mat3 inv_inertia = Mat3::Identity();
  Vec3 drag_translational = Vec3::Zero();  // D_t, B axes [N s/m]
  Vec3 drag_rotational = Vec3::Zero();     // D_r, B axes [N m s/rad]
  // External wrench held over the tick, in its own frame, about the origin.
  Vec3 ext_f = Vec3::Zero();
  Vec3 ext_tau = Vec3::Zero();
  bool ext_in_body = false;
  // Actuator wrench in B at time wrench_t (NaN: none; cleared at every tick).
  Vec6 wrench_a_B = Vec6::Zero();
  double wrench_t = std::numeric_limits<double>::quiet_NaN();
  // First failure inside rhs() (non-finite state or derivative).
  int bad_index = -1;
  bool bad_derivative = false;
  double bad_value = 0.0;
  double bad_t = 0.0;

  int rhs(double t, const double* x, double* xdot) noexcept override {
    for (int i = 0; i < kStates; ++i) {
      if (!std::isfinite(x[i])) return fail(t, i, x[i], false);
    }
    const ConstMap3 p_W(x);
    const ConstMap3 v_W(x + 3);
    const ConstMap3 w_B(x + 10);
    const double qw = x[6], qx = x[7], qy = x[8], qz = x[9];
    const double qn = std::sqrt(qw * qw + qx * qx + qy * qy + qz * qz);
    if (!(qn > 0.0)) return fail(t, 6, qn, false);
    const Mat3 R_WB = Eigen::Quaterniond(qw / qn, qx / qn, qy / qn, qz / qn).toRotationMatrix();

    // Actuator wrench from the exact rotor speeds and tilt angles at t. It
    // depends on t only (the command is held over the tick), and CVODE's
    // functional iteration evaluates several states at one t: keep the last.
    if (t != wrench_t) {
      std::array<double, kRotors> omega;
      std::array<double, kRotors> alpha;
      actuators->evaluate(t, omega.data(), alpha.data());
      wrench_a_B = omniquad::wrench_from_actuators(*vehicle, omega.data(), alpha.data());
      wrench_t = t;
    }

    Vec3 f_ext_W;
    Vec3 tau_ext_B;
    if (ext_in_body) {
      f_ext_W = R_WB * ext_f;
      tau_ext_B = ext_tau;
    } else {
      f_ext_W = ext_f;
      tau_ext_B = R_WB.transpose() * ext_tau;
    }
    // Linear drag: f_drag_B = -D_t v_B, tau_drag_B = -D_r w_B.
    const Vec3 f_drag_B = -drag_translational.cwiseProduct(R_WB.transpose() * v_W);
    const Vec3 tau_drag_B = -drag_rotational.cwiseProduct(w_B);
    // Wall contact at the solver's state (omniquad/contact.hpp): f_c_W on the
    // tip, tau_c_B = (L e_x) x R_WB^T f_c_W about the body origin.
    if (contact->enabled) {
      const omniquad::ContactResult c = omniquad::wall_contact(*contact, p_W, R_WB, v_W, w_B);
      f_ext_W += c.force_W;
      tau_ext_B += c.torque_B;
    }
    // Ground at the landing gear's feet (omniquad/contact.hpp): added only
    // while a foot touches, so a flight that never lands is unchanged.
    if (ground->enabled) {
      const omniquad::GroundResult g = omniquad::ground_contact(*ground, p_W, R_WB, v_W, w_B);
      if (g.feet_in_contact > 0) {
        f_ext_W += g.force_W;
        tau_ext_B += g.torque_B;
      }
    }

    Map3 p_dot(xdot);
    Map3 v_dot(xdot + 3);
    Map3 w_dot(xdot + 10);
    p_dot = v_W;  // p_WB' = v_WB_W
    // m v' = R_WB (f_a_B + f_drag_B) + f_ext_W + f_c_W - m g e_z
    v_dot = inv_mass * (R_WB * (wrench_a_B.head<3>() + f_drag_B) + f_ext_W);
    v_dot.z() -= gravity;
    // J w' = tau_a_B + tau_drag_B + tau_ext_B + tau_c_B - w x (J w)
    w_dot = inv_inertia *
            (wrench_a_B.tail<3>() + tau_drag_B + tau_ext_B - w_B.cross(inertia * w_B));
    // q' = 1/2 q (x) [0; w]  (Hamilton product, q = (w, x, y, z))
    xdot[6] = -0.5 * (qx * w_B.x() + qy * w_B.y() + qz * w_B.z());
    xdot[7] = 0.5 * (qw * w_B.x() + qy * w_B.z() - qz * w_B.y());
    xdot[8] = 0.5 * (qw * w_B.y() + qz * w_B.x() - qx * w_B.z());
    xdot[9] = 0.5 * (qw * w_B.z() + qx * w_B.y() - qy * w_B.x());
    for (int i = 0; i < kStates; ++i) {
      if (!std::isfinite(xdot[i])) return fail(t, i, xdot[i], true);
    }
    return 0;
  }

  int fail(double t, int index, double value, bool derivative) noexcept {
    if (bad_index < 0) {
      bad_index = index;
      bad_value = value;
      bad_derivative = derivative;
      bad_t = t;
    }
    return -1;  // abort: a non-finite state does not get better with a smaller step
  }
};

class CvodePlant final : public Plant {
 public:
  /// Non-real-time: parameters and ports.
  static void describe(PluginSpec& spec) {
    spec.description(
        "Omnidirectional tilt-rotor quadrotor as one rigid body (paper eq. 1, 13 states, "
        "CVODE), with the shared rotor and servo models and optional sensor noise");
    omniquad::declare_plant_interface(spec);
    spec.param_string("method", "adams").one_of({"adams", "bdf"})
        .doc("CVODE method: adams (Adams-Moulton, functional iteration; non-stiff) or bdf "
             "(BDF, dense Newton)");
    spec.param_double("rtol", 1e-6).unit("1").range(1e-14, 1e-2)
        .doc("CVODE relative tolerance");
    spec.param_double("atol", 1e-8).unit("m, m/s, 1, rad/s").range(1e-15, 1.0)
        .doc("CVODE absolute tolerance, all 13 states");
    spec.param_bool("restart_each_tick", false)
        .doc("restart CVODE (OdeIntegrator::reset) at every tick: its history then never "
             "straddles the tick's new command; false keeps it (the actuator outputs are "
             "continuous, so the right-hand side is too; see README for the measurements)");
    spec.param_bool("restart_on_wrench_change", true)
        .doc("restart CVODE when the external wrench input changed (a true jump of the "
             "right-hand side)");
  }

  /// Non-real-time. Throws ConfigError with the offending values.
  void configure(const Params& params, const Ports& ports, const ConfigContext& ctx) override {
    vehicle_ = omniquad::read_vehicle_params(params, omniquad::kAll);
    if (!(ctx.base_rate_hz > 0.0) || !std::isfinite(ctx.base_rate_hz))
      throw ConfigError("base rate " + format_double(ctx.base_rate_hz) + " Hz must be finite and > 0");
    period_ = 1.0 / ctx.base_rate_hz;
    actuators_.configure(vehicle_.rotor, vehicle_.servo, period_);  // throws for a long dead time

    const double gravity = params.get_double("gravity");
    if (!std::isfinite(gravity) || gravity < 0.0)
      throw ConfigError("gravity = " + format_double(gravity) + " m/s^2 must be finite and >= 0");
    body_.vehicle = &vehicle_;
    body_.actuators = &actuators_;
    body_.mass = vehicle_.total_mass();
    body_.inv_mass = 1.0 / body_.mass;
    body_.gravity = gravity;
    body_.inertia = vehicle_.total_inertia();
    body_.inv_inertia = body_.inertia.inverse();
    if (!body_.inv_inertia.allFinite())
      throw ConfigError("the vehicle's total inertia is singular");
    const omniquad::DragAndNoise drag_and_noise = omniquad::read_drag_and_noise(params);
    body_.drag_translational = drag_and_noise.drag_translational;
    body_.drag_rotational = drag_and_noise.drag_rotational;
    contact_ = omniquad::read_contact_params(params);
    body_.contact = &contact_;
    ground_ = omniquad::read_ground_params(params, vehicle_);
    body_.ground = &ground_;

    noise_ = drag_and_noise.noise;
    noise_seed_ = ctx.stream_seed("noise");

    restart_each_tick_ = params.get_bool("restart_each_tick");
    restart_on_wrench_change_ = params.get_bool("restart_on_wrench_change");
    start_at_hover_ = params.get_bool("start_at_hover");
    // Hover: four vertical rotors carry m g: 4 k_f omega^2 = m g.
    hover_speed_ = std::sqrt(body_.mass * gravity / (4.0 * vehicle_.rotor.k_f));
    if (start_at_hover_ && hover_speed_ > vehicle_.rotor.omega_max) {
      throw ConfigError("start_at_hover: the hover speed sqrt(m g / (4 k_f)) = " +
                        format_double(hover_speed_) + " rad/s (m = " + format_double(body_.mass) + " kg, g = " +
                        format_double(gravity) + " m/s^2, k_f = " + format_double(vehicle_.rotor.k_f) +
                        ") exceeds rotor_omega_max = " + format_double(vehicle_.rotor.omega_max) +
                        " rad/s");
    }

    OdeOptions options;
    options.method = params.get_choice("method") == 0 ? OdeOptions::Method::kAdams : OdeOptions::Method::kBdf;
    options.rtol = params.get_double("rtol");
    options.atol = params.get_double("atol");
    integrator_.configure(body_, kStates, options);  // throws ConfigError for bad tolerances

    cmd_ = &ports.input<ActuatorCommand>("actuator_cmd");
    ext_ = ports.connected("external_wrench") ? &ports.input<Wrench>("external_wrench") : nullptr;
    state_out_ = &ports.output<State>("state");
    state_true_out_ = &ports.output<State>("state_true");
    outputs_.bind(ports);

    // Initial body state: the scenario's, else the origin at rest, level.
    x0_.fill(0.0);
    x0_[6] = 1.0;
    if (ctx.initial_state != nullptr) {
      const State& s = *ctx.initial_state;
      for (int i = 0; i < 3; ++i) {
        x0_[i] = s.p_WB[i];
        x0_[3 + i] = s.v_WB_W[i];
        x0_[10 + i] = s.w_WB_B[i];
      }
      for (int i = 0; i < 4; ++i) x0_[6 + i] = s.q_WB[i];
      for (int i = 0; i < kStates; ++i) {
        if (!std::isfinite(x0_[i]))
          throw ConfigError(std::string("initial_state.") + kStateNames[i] + " = " +
                            format_double(x0_[i]) + " is not finite");
      }
      const double qn = std::sqrt(x0_[6] * x0_[6] + x0_[7] * x0_[7] + x0_[8] * x0_[8] +
                                  x0_[9] * x0_[9]);
      if (!(qn > 1e-6))
        throw ConfigError("initial_state.q_WB = [" + format_double(x0_[6]) + ", " + format_double(x0_[7]) + ", " +
                          format_double(x0_[8]) + ", " + format_double(x0_[9]) + "] has norm " + format_double(qn) +
                          ": not a rotation");
      for (int i = 6; i < 10; ++i) x0_[i] /= qn;
    }
  }

  /// Non-real-time: back to the initial state at ctx.t, outputs written.
  void activate(const StepContext& ctx) override {
    std::array<double, kRotors> omega0{};
    std::array<double, kRotors> alpha0{};
    if (start_at_hover_) {
      omega0.fill(hover_speed_);
    } else {
      for (int i = 0; i < kRotors; ++i) {  // the initial command (reset() clips it)
        omega0[i] = std::isfinite(cmd_->omega[i]) ? cmd_->omega[i] : 0.0;
        alpha0[i] = std::isfinite(cmd_->alpha[i]) ? cmd_->alpha[i] : 0.0;
      }
    }
    actuators_.reset(ctx.t, omega0.data(), alpha0.data());
    body_.wrench_t = std::numeric_limits<double>::quiet_NaN();
    body_.bad_index = -1;
    if (!integrator_.reset(ctx.t, x0_)) {
      throw ConfigError(std::string("cvode: cannot start the integrator: ") +
                        integrator_.last_error());
    }
    noise_gen_.reseed(noise_seed_);
    nonfinite_commands_ = 0;
    nonfinite_wrenches_ = 0;
    restarts_ = 0;
    failure_[0] = '\0';
    read_wrench();
    write_outputs();
  }

  /// Real-time: integrate [t, t + dt] with the command held, then write the
  /// outputs for t + dt.
  bool advance(const StepContext& ctx) noexcept override {
    const double t0 = integrator_.time();
    const double t1 = ctx.t + ctx.dt;
    nonfinite_commands_ += actuators_.begin_tick(t0, cmd_->omega, cmd_->alpha);
    body_.wrench_t = std::numeric_limits<double>::quiet_NaN();  // new command: new wrench
    const bool wrench_changed = read_wrench();
    if (restart_each_tick_ || (restart_on_wrench_change_ && wrench_changed)) {
      if (!restart()) return fail(integrator_.last_error());
    }
    if (!integrator_.advance_to(t1)) {
      if (body_.bad_index >= 0) return fail_nonfinite();
      return fail(integrator_.last_error());
    }
    actuators_.advance(t1);
    const auto x = integrator_.state();
    for (int i = 0; i < kStates; ++i) {
      if (!std::isfinite(x[static_cast<std::size_t>(i)])) {
        body_.fail(t1, i, x[static_cast<std::size_t>(i)], false);
        return fail_nonfinite();
      }
    }
    // Renormalise: the outputs always; the integrator's own copy when it drifted.
    const double qn = std::sqrt(x[6] * x[6] + x[7] * x[7] + x[8] * x[8] + x[9] * x[9]);
    if (std::abs(qn - 1.0) > kQuaternionDrift && !restart_each_tick_) {
      if (!restart()) return fail(integrator_.last_error());
    }
    write_outputs();
    return true;
  }

  std::string failure_reason() const override {
    return failure_[0] != '\0' ? std::string(failure_) : std::string("cvode plant failed");
  }

 private:
  // Restart CVODE at the current state with the quaternion normalised.
  bool restart() noexcept {
    std::array<double, kStates> x;
    const auto now = integrator_.state();
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = now[i];
    const double qn = std::sqrt(x[6] * x[6] + x[7] * x[7] + x[8] * x[8] + x[9] * x[9]);
    if (qn > 0.0) {
      for (std::size_t i = 6; i < 10; ++i) x[i] /= qn;
    }
    ++restarts_;
    return integrator_.reset(integrator_.time(), x);
  }

  // The external wrench for the coming period, in its own frame. A
  // non-finite component or a frame other than 0 or 1 makes it no wrench
  // (counted). Returns true when it differs from the last period's.
  bool read_wrench() noexcept {
    Vec3 f = Vec3::Zero();
    Vec3 tau = Vec3::Zero();
    bool in_body = false;
    if (ext_ != nullptr && !omniquad::wrench_as_given(*ext_, f, tau, in_body)) ++nonfinite_wrenches_;
    const bool changed = f != body_.ext_f || tau != body_.ext_tau || in_body != body_.ext_in_body;
    body_.ext_f = f;
    body_.ext_tau = tau;
    body_.ext_in_body = in_body;
    return changed;
  }

  void write_outputs() noexcept {
    const auto x = integrator_.state();
    State& s = *state_true_out_;
    for (int i = 0; i < 3; ++i) {
      s.p_WB[i] = x[static_cast<std::size_t>(i)];
      s.v_WB_W[i] = x[static_cast<std::size_t>(3 + i)];
      s.w_WB_B[i] = x[static_cast<std::size_t>(10 + i)];
    }
    const double qn = std::sqrt(x[6] * x[6] + x[7] * x[7] + x[8] * x[8] + x[9] * x[9]);
    for (int i = 0; i < 4; ++i) s.q_WB[i] = x[static_cast<std::size_t>(6 + i)] / qn;
    omniquad::add_state_noise(noise_, noise_gen_, s, *state_out_);

    // actuator_state, truth_wrench (external input + drag + contact, in B)
    // and the contact outputs, at the end state.
    outputs_.write(s, actuators_, integrator_.time(), body_.ext_f, body_.ext_tau, body_.ext_in_body,
                   body_.drag_translational, body_.drag_rotational, contact_, ground_);
  }

  bool fail(const char* why) noexcept {
    std::snprintf(failure_, sizeof(failure_), "cvode plant at t = %.9g: %s", integrator_.time(),
                  why);
    return false;
  }

  bool fail_nonfinite() noexcept {
    std::snprintf(failure_, sizeof(failure_),
                  "cvode plant at t = %.9g: non-finite %s %s = %g (integrator: %s)", body_.bad_t,
                  body_.bad_derivative ? "derivative of state" : "state",
                  kStateNames[static_cast<std::size_t>(body_.bad_index)], body_.bad_value,
                  integrator_.last_error());
    return false;
  }

  omniquad::VehicleParams vehicle_;
  omniquad::ActuatorModels actuators_;
  omniquad::ContactParams contact_;
  omniquad::GroundParams ground_;
  RigidBody body_;
  OdeIntegrator integrator_;
  double period_ = 1e-3;
  double hover_speed_ = 0.0;
  bool restart_each_tick_ = false;
  bool restart_on_wrench_change_ = true;
  bool start_at_hover_ = true;
  omniquad::StateNoiseParams noise_;
  omniquad::NoiseGenerator noise_gen_;
  std::uint64_t noise_seed_ = 0;
  std::array<double, kStates> x0_{};
  long nonfinite_commands_ = 0;
  long nonfinite_wrenches_ = 0;
  long restarts_ = 0;
  char failure_[512] = "";
  const ActuatorCommand* cmd_ = nullptr;
  const Wrench* ext_ = nullptr;
  State* state_out_ = nullptr;
  State* state_true_out_ = nullptr;
  omniquad::PlantOutputs outputs_;
};

}  // namespace
}  // namespace omniexec::plugins

OMNIEXEC_REGISTER_PLANT(omniexec::plugins::CvodePlant, "cvode", "1.0.0")
