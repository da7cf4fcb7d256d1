// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Plant "simbody": the omnidirectional tilt-rotor quadrotor as a Simbody
// multibody system (simbody_vehicle.hpp): the base on a free mobilizer and
// the four arm groups on pin mobilizers about the arm axes, the tilts driven
// by the shared servo model through prescribed motion, the rotor thrust and
// drag torque on the arm bodies, gravity, and on the base the external
// wrench, linear drag and the wall contact at the stick tip. Interchangeable
// with the "cvode" plant: same ports, parameters (bar the solver's), vehicle
// parameters, actuator models, contact law and sensor noise, so a scenario
// changes plant with `plant: simbody` or `--set plant.plugin=simbody`.
//
// Newton-Euler for the five bodies, which Simbody solves in O(n) (the
// paper's eq. 1 with the arm groups as bodies of their own):
//
//   M(q) u' + C(q, u) = sum_i J_Ai^T [ tau_i ; f_i ] + J_B^T [ tau_B ; f_B ] + G(q),
//   u_tilt,i' = (alpha_i'(t_k+1) - alpha_i'(t_k)) / T over each period, with
//   q_tilt,i, u_tilt,i = alpha_i(t_k), alpha_i'(t_k) at its start
//                  (prescribed: the servo model; Simbody adds the joint
//                   torque this needs, whose reaction acts on B)
//
// with, on arm body A_i: thrust f_i = k_f omega_i(t)^2 along its tilted z
// axis n_i at the rotor centre and the drag torque s_i k_m f_i n_i; on the
// base: f_ext (frame per the input), drag -D_t v_B and -D_r w_B, the contact
// force f_c_W at the stick tip L e_x (omniquad/contact.hpp), the ground at the
// landing gear's feet (the same law) as a wrench about the origin; gravity on every
// body. omega_i(t) is the exact value of the shared omniquad::ActuatorModels
// at the integrator's own times, alpha_i and alpha_i' at the period's ends.
// See README.md for the parameters, the tilt drive, the integrators and the
// measured cost.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <memory>
#include <sstream>
#include <string>

#include "omniexec/format.hpp"
#include "omniexec/plugin.hpp"
#include "omniquad/actuators.hpp"
#include "omniquad/contact.hpp"
#include "omniquad/sensor_noise.hpp"
#include "omniquad/plant_interface.hpp"
#include "omniquad/plugin_util.hpp"
#include "omniquad/vehicle.hpp"
#include "simbody_vehicle.hpp"

namespace omniexec::plugins {
namespace {

using omniquad::kRotors;
using omniquad::Mat3;
using omniquad::Vec3;
using ConstMap3 = Eigen::Map<const Eigen::Vector3d>;
using ConstMapR = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>;
namespace sb = simbody_plant;

static_assert(sb::kArms == kRotors, "the Simbody model has one arm group per rotor");

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxStepsPerTick = 1000;

using omniexec::format_double;

// What drives the multibody model, on the shared models: the actuator
// values of omniquad::ActuatorModels (the cvode plant's own code), the held
// external wrench, linear drag and omniquad::wall_contact. Real-time.
struct VehicleDrive final : sb::Drive {
  const omniquad::VehicleParams* vehicle = nullptr;
  const omniquad::ActuatorModels* actuators = nullptr;
  const omniquad::ContactParams* contact = nullptr;
  const omniquad::GroundParams* ground = nullptr;
  Vec3 drag_translational = Vec3::Zero();  // D_t, B axes [N s/m]
  Vec3 drag_rotational = Vec3::Zero();     // D_r, B axes [N m s/rad]
  // External wrench held over the period, in its own frame, about the origin.
  Vec3 ext_f = Vec3::Zero();
  Vec3 ext_tau = Vec3::Zero();
  bool ext_in_body = false;

  // f_i = k_f omega_i |omega_i| along n_i, drag torque s_i k_m f_i along n_i.
  void rotors(double t, double* thrust, double* drag_torque) const noexcept override {
    for (int i = 0; i < kRotors; ++i) {
      const double f = vehicle->rotor.thrust(actuators->rotor(i).speed(t));
      thrust[i] = f;
      drag_torque[i] = vehicle->spin[static_cast<std::size_t>(i)] * vehicle->rotor.k_m * f;
    }
  }

  void tilt(int i, double t, double& alpha, double& alpha_dot) const noexcept override {
    double alpha_ddot = 0.0;
    double setpoint = 0.0;
    actuators->servo(i).evaluate(t, alpha, alpha_dot, alpha_ddot, setpoint);
  }

  void base_loads(double, const sb::BodyKinematics& k, sb::BaseLoads& out) const noexcept override {
    const Mat3 R_WB = ConstMapR(k.R_WB);
    const ConstMap3 p_W(k.p_WB);
    const ConstMap3 v_W(k.v_WB_W);
    const ConstMap3 w_B(k.w_WB_B);
    // External wrench at the origin, into W with R_WB at this evaluation.
    Vec3 f_W = ext_in_body ? Vec3(R_WB * ext_f) : ext_f;
    Vec3 tau_W = ext_in_body ? Vec3(R_WB * ext_tau) : ext_tau;
    // Linear drag: f_drag_B = -D_t R_WB^T v_WB_W, tau_drag_B = -D_r w_WB_B.
    f_W -= R_WB * drag_translational.cwiseProduct(R_WB.transpose() * v_W);
    tau_W -= R_WB * drag_rotational.cwiseProduct(w_B);
    // Wall contact: f_c_W acts on the stick tip L e_x (applied there by the
    // model: the same torque (L e_x) x f_c_B as the cvode plant's).
    Vec3 f_tip_W = Vec3::Zero();
    if (contact->enabled) f_tip_W = omniquad::wall_contact(*contact, p_W, R_WB, v_W, w_B).force_W;
    // Ground at the landing gear's feet, as a wrench about the origin (the
    // cvode plant's law and code), only while a foot touches.
    if (ground->enabled) {
      const omniquad::GroundResult g = omniquad::ground_contact(*ground, p_W, R_WB, v_W, w_B);
      if (g.feet_in_contact > 0) {
        f_W += g.force_W;
        tau_W += R_WB * g.torque_B;
      }
    }
    for (int i = 0; i < 3; ++i) {
      out.force_W[i] = f_W[i];
      out.torque_W[i] = tau_W[i];
      out.tip_force_W[i] = f_tip_W[i];
    }
  }
};

class SimbodyPlant final : public Plant {
 public:
  /// Non-real-time: parameters and ports (those of the cvode plant, with
  /// Simbody's integrator settings in place of CVODE's).
  static void describe(PluginSpec& spec) {
    spec.description(
        "Omnidirectional tilt-rotor quadrotor as a Simbody multibody system (base on a free "
        "mobilizer, four arm groups on pin mobilizers, tilts prescribed by the shared servo "
        "model), with the shared rotor and servo models, contact law and sensor noise");
    omniquad::declare_plant_interface(spec);
    spec.param_string("integrator", "semi_explicit_euler")
        .one_of({"semi_explicit_euler", "runge_kutta_2", "runge_kutta_3", "runge_kutta_merson"})
        .doc("Simbody fixed-step integrator: semi_explicit_euler (1 evaluation per step), "
             "runge_kutta_2 (2), runge_kutta_3 (3) or runge_kutta_merson (5); see README");
    spec.param_int("steps_per_tick", 1).unit("1").range(1, kMaxStepsPerTick)
        .doc("fixed integrator steps per base period (step = period / steps_per_tick)");
  }

  /// Non-real-time. Builds the multibody system once. Throws ConfigError
  /// with the offending values.
  void configure(const Params& params, const Ports& ports, const ConfigContext& ctx) override {
    vehicle_ = omniquad::read_vehicle_params(params, omniquad::kAll);
    if (!(ctx.base_rate_hz > 0.0) || !std::isfinite(ctx.base_rate_hz))
      throw ConfigError("base rate " + format_double(ctx.base_rate_hz) + " Hz must be finite and > 0");
    period_ = 1.0 / ctx.base_rate_hz;
    actuators_.configure(vehicle_.rotor, vehicle_.servo, period_);  // throws for a long dead time

    const double gravity = params.get_double("gravity");
    if (!std::isfinite(gravity) || gravity < 0.0)
      throw ConfigError("gravity = " + format_double(gravity) + " m/s^2 must be finite and >= 0");
    drive_.vehicle = &vehicle_;
    drive_.actuators = &actuators_;
    const omniquad::DragAndNoise drag_and_noise = omniquad::read_drag_and_noise(params);
    drive_.drag_translational = drag_and_noise.drag_translational;
    drive_.drag_rotational = drag_and_noise.drag_rotational;
    contact_ = omniquad::read_contact_params(params);
    drive_.contact = &contact_;
    ground_ = omniquad::read_ground_params(params, vehicle_);
    drive_.ground = &ground_;

    noise_ = drag_and_noise.noise;
    noise_seed_ = ctx.stream_seed("noise");

    start_at_hover_ = params.get_bool("start_at_hover");
    // Hover: four vertical rotors carry the whole vehicle: 4 k_f omega^2 = m g.
    const double mass = vehicle_.total_mass();
    hover_speed_ = std::sqrt(mass * gravity / (4.0 * vehicle_.rotor.k_f));
    if (start_at_hover_ && hover_speed_ > vehicle_.rotor.omega_max) {
      throw ConfigError("start_at_hover: the hover speed sqrt(m g / (4 k_f)) = " +
                        format_double(hover_speed_) + " rad/s (m = " + format_double(mass) + " kg, g = " +
                        format_double(gravity) + " m/s^2, k_f = " + format_double(vehicle_.rotor.k_f) +
                        ") exceeds rotor_omega_max = " + format_double(vehicle_.rotor.omega_max) +
                        " rad/s");
    }

    sb::SolverConfig solver;
    static constexpr sb::IntegratorKind kIntegrators[] = {  // in the order of the declaration's one_of
        sb::IntegratorKind::kSemiExplicitEuler, sb::IntegratorKind::kRungeKutta2, sb::IntegratorKind::kRungeKutta3,
        sb::IntegratorKind::kRungeKuttaMerson};
    solver.integrator = kIntegrators[params.get_choice("integrator")];
    const std::int64_t steps = params.get_int("steps_per_tick");  // in [1, kMaxStepsPerTick], declared
    solver.step = period_ / static_cast<double>(steps);

    sb::VehicleModelConfig model;
    model.base_mass = vehicle_.body_mass;
    model.rotor_distance = vehicle_.arm_length;
    model.arm_group_mass = vehicle_.arm_group_mass;
    model.arm_group_com = vehicle_.arm_group_com;
    for (int k = 0; k < 3; ++k) {
      model.base_inertia[k] = vehicle_.body_inertia[k];
      model.arm_group_inertia[k] = vehicle_.arm_group_inertia[k];
    }
    for (int i = 0; i < kRotors; ++i)
      model.arm_angle[i] = vehicle_.arm_angle[static_cast<std::size_t>(i)];
    model.gravity = gravity;
    model.stick_tip_B[0] = contact_.stick_length;  // the contact law's tip, L e_x
    model.stick_tip_B[1] = 0.0;
    model.stick_tip_B[2] = 0.0;
    try {
      model_ = std::make_unique<sb::VehicleModel>(model, solver, drive_);
    } catch (const std::exception& e) {
      throw ConfigError(e.what());
    }

    cmd_ = &ports.input<ActuatorCommand>("actuator_cmd");
    ext_ = ports.connected("external_wrench") ? &ports.input<Wrench>("external_wrench") : nullptr;
    state_out_ = &ports.output<State>("state");
    state_true_out_ = &ports.output<State>("state_true");
    outputs_.bind(ports);

    // Initial body state: the scenario's, else the origin at rest, level.
    x0_ = sb::BodyState{};
    x0_.q_WB[0] = 1.0;
    if (ctx.initial_state != nullptr) {
      const State& s = *ctx.initial_state;
      for (int i = 0; i < 3; ++i) {
        x0_.p_WB[i] = check_finite("p_WB", i, s.p_WB[i]);
        x0_.v_WB_W[i] = check_finite("v_WB_W", i, s.v_WB_W[i]);
        x0_.w_WB_B[i] = check_finite("w_WB_B", i, s.w_WB_B[i]);
      }
      for (int i = 0; i < 4; ++i) x0_.q_WB[i] = check_finite("q_WB", i, s.q_WB[i]);
      const double qn = std::sqrt(x0_.q_WB[0] * x0_.q_WB[0] + x0_.q_WB[1] * x0_.q_WB[1] +
                                  x0_.q_WB[2] * x0_.q_WB[2] + x0_.q_WB[3] * x0_.q_WB[3]);
      if (!(qn > 1e-6))
        throw ConfigError("initial_state.q_WB = [" + format_double(x0_.q_WB[0]) + ", " +
                          format_double(x0_.q_WB[1]) + ", " + format_double(x0_.q_WB[2]) + ", " +
                          format_double(x0_.q_WB[3]) + "] has norm " + format_double(qn) + ": not a rotation");
      for (double& q : x0_.q_WB) q /= qn;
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
        omega0[static_cast<std::size_t>(i)] = std::isfinite(cmd_->omega[i]) ? cmd_->omega[i] : 0.0;
        alpha0[static_cast<std::size_t>(i)] = std::isfinite(cmd_->alpha[i]) ? cmd_->alpha[i] : 0.0;
      }
    }
    actuators_.reset(ctx.t, omega0.data(), alpha0.data());
    read_wrench();
    try {
      model_->reset(ctx.t, x0_);
    } catch (const std::exception& e) {
      throw ConfigError(e.what());
    }
    noise_gen_.reseed(noise_seed_);
    nonfinite_commands_ = 0;
    nonfinite_wrenches_ = 0;
    failure_[0] = '\0';
    write_outputs();
  }

  /// Real-time: integrate [t, t + dt] with the command held, then write the
  /// outputs for t + dt.
  bool advance(const StepContext& ctx) noexcept override {
    const double t0 = model_->time();
    const double t1 = ctx.t + ctx.dt;
    nonfinite_commands_ += actuators_.begin_tick(t0, cmd_->omega, cmd_->alpha);
    read_wrench();
    // The held command as the actuator models hold it (clipped; a
    // non-finite entry keeps the previous one) goes into the Simbody State.
    std::array<double, kRotors> omega_held;
    std::array<double, kRotors> alpha_held;
    for (int i = 0; i < kRotors; ++i) {
      omega_held[static_cast<std::size_t>(i)] = actuators_.rotor(i).command();
      alpha_held[static_cast<std::size_t>(i)] = actuators_.servo(i).command();
    }
    model_->begin_period(t1, omega_held.data(), alpha_held.data());
    if (!model_->advance_to(t1)) return fail(model_->last_error());
    actuators_.advance(t1);
    write_outputs();
    return true;
  }

  std::string failure_reason() const override {
    return failure_[0] != '\0' ? std::string(failure_) : std::string("simbody plant failed");
  }

 private:
  static double check_finite(const char* field, int i, double v) {
    if (!std::isfinite(v))
      throw ConfigError(std::string("initial_state.") + field + "[" + std::to_string(i) +
                        "] = " + format_double(v) + " is not finite");
    return v;
  }

  // The external wrench for the coming period, in its own frame. A
  // non-finite component or a frame other than 0 or 1 makes it no wrench
  // (counted).
  void read_wrench() noexcept {
    Vec3 f = Vec3::Zero();
    Vec3 tau = Vec3::Zero();
    bool in_body = false;
    if (ext_ != nullptr && !omniquad::wrench_as_given(*ext_, f, tau, in_body)) ++nonfinite_wrenches_;
    drive_.ext_f = f;
    drive_.ext_tau = tau;
    drive_.ext_in_body = in_body;
  }

  void write_outputs() noexcept {
    sb::BodyState b;
    model_->body_state(b);
    State& s = *state_true_out_;
    for (int i = 0; i < 3; ++i) {
      s.p_WB[i] = b.p_WB[i];
      s.v_WB_W[i] = b.v_WB_W[i];
      s.w_WB_B[i] = b.w_WB_B[i];
    }
    for (int i = 0; i < 4; ++i) s.q_WB[i] = b.q_WB[i];
    omniquad::add_state_noise(noise_, noise_gen_, s, *state_out_);

    // actuator_state, truth_wrench (external input + drag + contact, in B)
    // and the contact outputs, at the end state.
    outputs_.write(s, actuators_, model_->time(), drive_.ext_f, drive_.ext_tau, drive_.ext_in_body,
                   drive_.drag_translational, drive_.drag_rotational, contact_, ground_);
  }

  bool fail(const char* why) noexcept {
    std::snprintf(failure_, sizeof(failure_), "%s", why);
    return false;
  }

  omniquad::VehicleParams vehicle_;
  omniquad::ActuatorModels actuators_;
  omniquad::ContactParams contact_;
  omniquad::GroundParams ground_;
  VehicleDrive drive_;
  std::unique_ptr<sb::VehicleModel> model_;
  double period_ = 1e-3;
  double hover_speed_ = 0.0;
  bool start_at_hover_ = true;
  omniquad::StateNoiseParams noise_;
  omniquad::NoiseGenerator noise_gen_;
  std::uint64_t noise_seed_ = 0;
  sb::BodyState x0_{};
  long nonfinite_commands_ = 0;
  long nonfinite_wrenches_ = 0;
  char failure_[600] = "";
  const ActuatorCommand* cmd_ = nullptr;
  const Wrench* ext_ = nullptr;
  State* state_out_ = nullptr;
  State* state_true_out_ = nullptr;
  omniquad::PlantOutputs outputs_;
};

}  // namespace
}  // namespace omniexec::plugins

OMNIEXEC_REGISTER_PLANT(omniexec::plugins::SimbodyPlant, "simbody", "1.0.0")
