// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// The Simbody model of the tilt-rotor quadrotor (simbody_vehicle.hpp).
// Compiled as C++17 without NDEBUG, in its own static library: the only
// translation unit of the plant that includes Simbody.
//
// Bodies and frames (docs/vehicle.md): base B, FLU, on a free mobilizer from
// the ground W. Arm group i is a rigid body A_i whose frame has its origin
// at the group's centre of mass c a_i (c = arm_group_com) and, at zero tilt,
// the axes x = a_i (along the arm), y = z x a_i (across), z = z_B (up):
// R_BA(0) = Rz(theta_i). Its pin mobilizer turns A_i about a_i: the pin's
// inboard frame F on B and outboard frame M on A_i share their z axis, which
// is A_i's x axis (R_AM maps z to x), so the pin angle q_i is a right-handed
// rotation about +a_i and
//   R_BA(q_i) = Rz(theta_i) Rx(q_i),   A_i's z axis in B = cos(q_i) z + sin(q_i) t_i = n_i,
// the thrust direction of the allocation (t_i = a_i x z). q_i = alpha_i.
// Rotor i's centre is on A_i's x axis at r - c from the group's CoM.

#include "simbody_vehicle.hpp"

#include <Simbody.h>

#include "omniexec/format.hpp"
#include "omniexec/scratch.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>

#ifdef NDEBUG
#error "simbody_vehicle.cpp must be compiled without NDEBUG (Debian's Simbody has asserts on)"
#endif

namespace omniexec::simbody_plant {
namespace {

using SimTK::Real;

// Simbody's temporaries per realisation are one Vector (2 blocks, under
// 200 bytes): 64 KiB is ample, for the Integrators' per-step temporaries too.
constexpr std::size_t kScratchBytes = 64 * 1024;
// The own stepper's bound on the steps of one advance (a period is a whole
// number of steps; a stray one more would be a bug, not a reason to spin).
constexpr long kMaxStepsPerAdvance = 1000000;

using omniexec::format_double;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

void require_positive(double v, const char* name, const char* unit) {
  require(std::isfinite(v) && v > 0.0, std::string(name) + " = " + format_double(v) + " " + unit +
                                           " must be finite and > 0");
}

// The discrete state variable of a period (owned by VehicleForces, read
// by the tilt motions): omega_cmd[4], alpha_cmd[4], tilt udot[4].
using PeriodValue = SimTK::Vec<12>;
constexpr int kUdotOffset = 2 * kArms;

struct PeriodVariable {
  const SimTK::GeneralForceSubsystem* subsystem = nullptr;
  SimTK::DiscreteVariableIndex index;
  const PeriodValue& get(const SimTK::State& s) const {
    return SimTK::Value<PeriodValue>::downcast(subsystem->getDiscreteVariable(s, index)).get();
  }
  PeriodValue& upd(SimTK::State& s) const {
    return SimTK::Value<PeriodValue>::updDowncast(subsystem->updDiscreteVariable(s, index)).upd();
  }
};

// The tilt joint i, driven by the servo model through prescribed motion at
// the acceleration level: udot_i = the period's mean servo acceleration,
// read from the State's discrete variable (so the motion depends on the
// State only); q_i and u_i are set from the servo model at every period's
// start (VehicleModel::begin_period).
class TiltMotion final : public SimTK::Motion::Custom::Implementation {
 public:
  TiltMotion(const PeriodVariable& period, int arm) : period_(period), arm_(arm) {}
  TiltMotion* clone() const override { return new TiltMotion(*this); }
  SimTK::Motion::Level getLevel(const SimTK::State&) const override {
    return SimTK::Motion::Acceleration;
  }
  void calcPrescribedAcceleration(const SimTK::State& s, int nu, Real* udot) const override {
    if (nu > 0) udot[0] = period_.get(s)[kUdotOffset + arm_];
  }

 private:
  const PeriodVariable& period_;
  int arm_;
};

// Rotor thrust and drag on the arm bodies, the Drive's loads on the base;
// owner of the period's discrete state variable.
class VehicleForces final : public SimTK::Force::Custom::Implementation {
 public:
  VehicleForces(const Drive& drive, PeriodVariable& period, const SimTK::MobilizedBody& base,
                const std::array<SimTK::MobilizedBody, kArms>& arms, const SimTK::Vec3& rotor_A,
                const SimTK::Vec3& tip_B, double base_weight, double arm_weight)
      : drive_(drive), period_(period), base_(base), arms_(arms), rotor_A_(rotor_A),
        tip_B_(tip_B), base_weight_(0, 0, -base_weight), arm_weight_(0, 0, -arm_weight) {}

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {
    const double t = s.getTime();
    double thrust[kArms];
    double drag[kArms];
    drive_.rotors(t, thrust, drag);
    for (int i = 0; i < kArms; ++i) {
      const SimTK::MobilizedBody& arm = arms_[static_cast<std::size_t>(i)];
      // n_i = A_i's z axis in W: thrust f_i n_i at the rotor centre, drag
      // torque s_i k_m f_i n_i, both on the arm body.
      const SimTK::Vec3 n_W = arm.getBodyRotation(s).z().asVec3();
      arm.applyForceToBodyPoint(s, rotor_A_, thrust[i] * n_W, body_forces);
      arm.applyBodyTorque(s, drag[i] * n_W, body_forces);
      // Gravity at the arm group's centre of mass, its body origin.
      body_forces[arm.getMobilizedBodyIndex()][1] += arm_weight_;
    }
    BodyKinematics kin;
    const SimTK::Transform& X_WB = base_.getBodyTransform(s);
    const SimTK::SpatialVec& V_WB = base_.getBodyVelocity(s);
    const SimTK::Vec3 w_B = ~X_WB.R() * V_WB[0];
    for (int r = 0; r < 3; ++r) {
      kin.p_WB[r] = X_WB.p()[r];
      kin.v_WB_W[r] = V_WB[1][r];
      kin.w_WB_B[r] = w_B[r];
      for (int c = 0; c < 3; ++c) kin.R_WB[3 * r + c] = X_WB.R()[r][c];
    }
    BaseLoads loads{};
    drive_.base_loads(t, kin, loads);
    // The base's loads at its origin, its centre of mass: plus its weight.
    const SimTK::Vec3 f_W =
        SimTK::Vec3(loads.force_W[0], loads.force_W[1], loads.force_W[2]) + base_weight_;
    const SimTK::Vec3 tau_W(loads.torque_W[0], loads.torque_W[1], loads.torque_W[2]);
    const SimTK::Vec3 f_tip_W(loads.tip_force_W[0], loads.tip_force_W[1], loads.tip_force_W[2]);
    base_.applyBodyTorque(s, tau_W, body_forces);
    base_.applyForceToBodyPoint(s, SimTK::Vec3(0), f_W, body_forces);
    base_.applyForceToBodyPoint(s, tip_B_, f_tip_W, body_forces);
  }

  Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

  // The period's variable (held command, tilt accelerations). It
  // invalidates Stage::Time: a change discards every cached result of the
  // State, so nothing computed with the last period's values is reused.
  void realizeTopology(SimTK::State& s) const override {
    period_.index = period_.subsystem->allocateDiscreteVariable(
        s, SimTK::Stage::Time, new SimTK::Value<PeriodValue>(PeriodValue(0)));
  }

 private:
  const Drive& drive_;
  PeriodVariable& period_;
  SimTK::MobilizedBody base_;
  std::array<SimTK::MobilizedBody, kArms> arms_;
  SimTK::Vec3 rotor_A_;
  SimTK::Vec3 tip_B_;
  SimTK::Vec3 base_weight_;  // N, W: -m g z on each body at its centre of mass
  SimTK::Vec3 arm_weight_;
};

}  // namespace

struct VehicleModel::Impl {
  Impl(const VehicleModelConfig& c, const SolverConfig& s, const Drive& d)
      : config(c), solver(s), drive(d), matter(system), forces(system) {}

  // Simbody's temporaries on the real-time path (simbody_vehicle.hpp).
  // First member: destroyed last, after the Simbody objects whose blocks
  // may come from it.
  omniexec::ScratchArena scratch{kScratchBytes};

  VehicleModelConfig config;
  SolverConfig solver;
  const Drive& drive;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter;
  SimTK::GeneralForceSubsystem forces;
  SimTK::MobilizedBody::Free base;
  std::array<SimTK::MobilizedBody::Pin, kArms> arms;
  PeriodVariable period;  // filled in when the topology is realised
  // Semi-explicit Euler is omniexec's own loop over Simbody's realisations
  // (own_state, qdot); the other methods are Simbody's Integrators.
  std::unique_ptr<SimTK::Integrator> integrator;
  SimTK::State own_state;
  SimTK::Vector qdot;
  int base_q0 = 0;  // the base quaternion's first index in q
  long own_steps = 0;
  long own_realizations = 0;
  bool initialized = false;
  char error[512] = "";

  bool own_stepper() const { return !integrator; }
  const SimTK::State& state() const { return integrator ? integrator->getState() : own_state; }
  SimTK::State& upd_state() { return integrator ? integrator->updAdvancedState() : own_state; }

  void fail(const char* what) noexcept {
    std::snprintf(error, sizeof(error), "simbody plant at t = %.9g: %s",
                  initialized ? state().getTime() : 0.0, what);
  }

  // One semi-explicit Euler step of h from the State's time t:
  //   u(t+h) = u + h u'(t, q, u),   q(t+h) = q + h N(q) u(t+h),
  // the base quaternion renormalised (Simbody's SemiExplicitEulerIntegrator
  // takes the same step, and projects the quaternion only past a tolerance).
  void own_step(double h, double t_end) {
    SimTK::State& s = own_state;
    system.realize(s, SimTK::Stage::Acceleration);
    ++own_realizations;
    // (Contiguous raw data: SimTK's checked element access costs more than
    // the arithmetic.)
    const double* udot = s.getUDot().getContiguousScalarData();  // before updU() invalidates it
    SimTK::Vector& u = s.updU();
    double* up = u.updContiguousScalarData();
    for (int i = 0, n = u.size(); i < n; ++i) up[i] += h * udot[i];
    matter.multiplyByN(s, false, u, qdot);  // Stage::Position is still valid
    SimTK::Vector& q = s.updQ();
    double* qp = q.updContiguousScalarData();
    const double* qdp = qdot.getContiguousScalarData();
    for (int i = 0, n = q.size(); i < n; ++i) qp[i] += h * qdp[i];
    double* quat = qp + base_q0;
    const double inv =
        1.0 / std::sqrt(quat[0] * quat[0] + quat[1] * quat[1] + quat[2] * quat[2] + quat[3] * quat[3]);
    for (int i = 0; i < 4; ++i) quat[i] *= inv;
    s.updTime() = t_end;
    ++own_steps;
  }

  // The tilt joints' q and u from the servo model at the State's time.
  void set_tilt_from_drive(SimTK::State& s) const {
    const double t = s.getTime();
    for (int i = 0; i < kArms; ++i) {
      double a = 0, ad = 0;
      drive.tilt(i, t, a, ad);
      const SimTK::MobilizedBody::Pin& pin = arms[static_cast<std::size_t>(i)];
      pin.setOneQ(s, 0, a);
      pin.setOneU(s, 0, ad);
    }
  }
};

VehicleModel::VehicleModel(const VehicleModelConfig& c, const SolverConfig& solver,
                           const Drive& drive) {
  require_positive(c.base_mass, "body_mass", "kg");
  require_positive(c.arm_group_mass, "arm_group_mass", "kg");
  for (int k = 0; k < 3; ++k) {
    require_positive(c.base_inertia[k], "body_inertia", "kg m^2");
    require_positive(c.arm_group_inertia[k], "arm_group_inertia", "kg m^2");
    require(std::isfinite(c.stick_tip_B[k]), "stick tip " + format_double(c.stick_tip_B[k]) +
                                                 " m is not finite");
  }
  require(std::isfinite(c.rotor_distance) && std::isfinite(c.arm_group_com),
          "arm_length = " + format_double(c.rotor_distance) + " m, arm_group_com = " +
              format_double(c.arm_group_com) + " m must be finite");
  require(std::isfinite(c.gravity) && c.gravity >= 0.0,
          "gravity = " + format_double(c.gravity) + " m/s^2 must be finite and >= 0");
  require_positive(solver.step, "integrator step", "s");
  for (double th : c.arm_angle) require(std::isfinite(th), "arm angle " + format_double(th) + " rad");

  auto impl = std::make_unique<Impl>(c, solver, drive);
  Impl& m = *impl;
  try {
    using namespace SimTK;
    const MassProperties base_mass(c.base_mass, Vec3(0),
                                   Inertia(c.base_inertia[0], c.base_inertia[1], c.base_inertia[2]));
    m.base = MobilizedBody::Free(m.matter.Ground(), Transform(), Body::Rigid(base_mass), Transform());

    // R_AM: M's x, y, z are A's y, z, x (a cyclic permutation, a rotation):
    // the pin's z axis is A's x axis, the arm axis.
    Mat33 m_AM(0, 0, 1,
               1, 0, 0,
               0, 1, 0);
    const Rotation R_AM(m_AM, true);
    const MassProperties arm_mass(
        c.arm_group_mass, Vec3(0),
        Inertia(c.arm_group_inertia[0], c.arm_group_inertia[1], c.arm_group_inertia[2]));
    std::array<MobilizedBody, kArms> arm_handles;
    m.period.subsystem = &m.forces;
    for (int i = 0; i < kArms; ++i) {
      const double th = c.arm_angle[i];
      const Rotation R_BA(th, ZAxis);  // arm frame at zero tilt
      const Vec3 a_B(std::cos(th), std::sin(th), 0.0);
      // X_BF: origin at the group's CoM c a_i, z along a_i; X_AM: at A's origin.
      MobilizedBody::Pin pin(m.base, Transform(R_BA * R_AM, c.arm_group_com * a_B),
                             Body::Rigid(arm_mass), Transform(R_AM, Vec3(0)));
      Motion::Custom(pin, new TiltMotion(m.period, i));
      m.arms[static_cast<std::size_t>(i)] = pin;
      arm_handles[static_cast<std::size_t>(i)] = pin;
    }
    // Gravity is applied by VehicleForces, at each body's centre of mass
    // (its frame origin): the same loads as a Force::Gravity element, which
    // cost 10 % of a realisation for its own cache bookkeeping. The
    // subsystem owns the implementation.
    Force::Custom(m.forces, new VehicleForces(drive, m.period, m.base, arm_handles,
                                              Vec3(c.rotor_distance - c.arm_group_com, 0, 0),
                                              Vec3(c.stick_tip_B[0], c.stick_tip_B[1],
                                                   c.stick_tip_B[2]),
                                              c.base_mass * c.gravity,
                                              c.arm_group_mass * c.gravity));
    m.system.realizeTopology();

    switch (solver.integrator) {
      case IntegratorKind::kSemiExplicitEuler:
        break;  // omniexec's own loop (Impl::own_step)
      case IntegratorKind::kRungeKutta2:
        m.integrator = std::make_unique<RungeKutta2Integrator>(m.system);
        break;
      case IntegratorKind::kRungeKutta3:
        m.integrator = std::make_unique<RungeKutta3Integrator>(m.system);
        break;
      case IntegratorKind::kRungeKuttaMerson:
        m.integrator = std::make_unique<RungeKuttaMersonIntegrator>(m.system);
        break;
    }
    if (m.integrator) {
      // Fixed steps (initial = minimum = maximum step: error control, where a
      // method has it, can neither shrink nor grow it), no interpolation: every
      // stepTo(t1) ends on t1 exactly, with the last step shortened to reach it.
      m.integrator->setFixedStepSize(solver.step);
      m.integrator->setAllowInterpolation(false);
      m.integrator->setProjectInterpolatedStates(false);
      m.integrator->setAccuracy(1e-6);
      // Quaternion normalisation is the model's only constraint: project when
      // the norm has drifted by 1e-6 (as the cvode plant renormalises). The
      // rotation is built from q / |q| and q' is linear in q, so the drift
      // changes nothing else; projecting at every step (a tolerance of 1e-9)
      // cost 2 us per advance more for the same trajectory.
      m.integrator->setConstraintTolerance(1e-6);
    }
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("simbody: cannot build the vehicle model: ") + e.what());
  }
  impl_ = impl.release();
}

VehicleModel::~VehicleModel() { delete impl_; }

void VehicleModel::reset(double t0, const BodyState& x0) {
  Impl& m = *impl_;
  try {
    using namespace SimTK;
    State s = m.system.getDefaultState();
    s.updTime() = t0;
    const Quaternion q(x0.q_WB[0], x0.q_WB[1], x0.q_WB[2], x0.q_WB[3]);  // normalises
    const Rotation R_WB(q);
    m.base.setQToFitTransform(s, Transform(R_WB, Vec3(x0.p_WB[0], x0.p_WB[1], x0.p_WB[2])));
    const Vec3 w_W = R_WB * Vec3(x0.w_WB_B[0], x0.w_WB_B[1], x0.w_WB_B[2]);
    m.base.setUToFitVelocity(s, SpatialVec(w_W, Vec3(x0.v_WB_W[0], x0.v_WB_W[1], x0.v_WB_W[2])));
    m.set_tilt_from_drive(s);  // at rest until the first period sets udot
    if (m.integrator) {
      m.integrator->initialize(s);
    } else {
      m.own_state = s;
      m.base_q0 = m.base.getFirstQIndex(m.own_state);
      m.qdot.resize(m.own_state.getNQ());
      m.own_steps = 0;
      m.own_realizations = 0;
      // Realise once here, so every cache entry exists before the real-time
      // path runs (later realisations only refill them).
      m.system.realize(m.own_state, Stage::Acceleration);
    }
    m.initialized = true;
    m.error[0] = '\0';
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("simbody: cannot start the vehicle model: ") + e.what());
  }
}

void VehicleModel::begin_period(double t1, const double* omega_cmd,
                                const double* alpha_cmd) noexcept {
  Impl& m = *impl_;
  try {
    SimTK::State& s = m.upd_state();
    const double t0 = s.getTime();
    PeriodValue& v = m.period.upd(s);
    for (int i = 0; i < kArms; ++i) {
      v[i] = omega_cmd[i];
      v[kArms + i] = alpha_cmd[i];
      double a0 = 0, ad0 = 0, a1 = 0, ad1 = 0;
      m.drive.tilt(i, t0, a0, ad0);
      m.drive.tilt(i, t1, a1, ad1);
      // udot_i = (alpha_i'(t1) - alpha_i'(t0)) / (t1 - t0): the mean servo
      // acceleration; q_i, u_i = alpha_i(t0), alpha_i'(t0).
      v[kUdotOffset + i] = t1 > t0 ? (ad1 - ad0) / (t1 - t0) : 0.0;
      const SimTK::MobilizedBody::Pin& pin = m.arms[static_cast<std::size_t>(i)];
      pin.setOneQ(s, 0, a0);
      pin.setOneU(s, 0, ad0);
    }
    // Nothing else to re-prescribe: the motion is at the acceleration level,
    // and the integrator realises the State from Time on at its step's start.
  } catch (const std::exception& e) {
    m.fail(e.what());  // advance_to() reports it
  }
}

bool VehicleModel::advance_to(double t1) noexcept {
  Impl& m = *impl_;
  if (m.error[0] != '\0') return false;
  try {
    if (m.own_stepper()) {
      // Simbody's temporaries (2 blocks per realisation) come from the
      // scratch arena, not the heap. (Simbody's Integrators keep blocks
      // alive from one step to the next, which would keep the arena from
      // rewinding: they allocate from the heap, README.md "Allocations".)
      omniexec::ScratchScope scratch(m.scratch);
      // Fixed steps of `step`; the last one ends on t1 exactly (shortened,
      // or absorbing a remainder below 1e-9 of a step).
      double t = m.own_state.getTime();
      long steps = 0;
      while (t < t1) {
        const double h = m.solver.step;
        const bool last = t1 - t <= h * (1.0 + 1e-9);
        m.own_step(last ? t1 - t : h, last ? t1 : t + h);
        t = m.own_state.getTime();
        if (++steps > kMaxStepsPerAdvance) {
          m.fail("the integrator did not reach the end of the period");
          return false;
        }
      }
    } else {
      // stepTo() returns early at the start of a continuous interval (after
      // initialize) without advancing: loop until t1 is reached. Fixed steps:
      // at most ceil((t1 - t) / h) steps, plus that first return.
      const double t0 = m.integrator->getTime();
      const long max_calls = 3 + static_cast<long>(std::ceil((t1 - t0) / m.solver.step));
      long calls = 0;
      while (m.integrator->getTime() < t1) {
        m.integrator->stepTo(t1);
        if (++calls > max_calls) {
          m.fail("the integrator did not reach the end of the period");
          return false;
        }
      }
    }
  } catch (const std::exception& e) {
    m.fail(e.what());
    return false;
  }
  const SimTK::Vector& y = m.state().getY();
  for (int i = 0; i < y.size(); ++i) {
    if (!std::isfinite(y[i])) {
      char what[96];
      std::snprintf(what, sizeof(what), "non-finite state variable y[%d] = %g", i, y[i]);
      m.fail(what);
      return false;
    }
  }
  return true;
}

double VehicleModel::time() const noexcept { return impl_->state().getTime(); }

void VehicleModel::body_state(BodyState& out) const noexcept {
  const Impl& m = *impl_;
  const SimTK::State& s = m.state();
  const SimTK::Vec7& q = m.base.getQ(s);  // quaternion (w, x, y, z), then p_WB
  const double qn = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (int i = 0; i < 4; ++i) out.q_WB[i] = q[i] / qn;
  const SimTK::Vec6& u = m.base.getU(s);  // w_WB_W, then v_WB_W
  const SimTK::Rotation R_WB(SimTK::Quaternion(q[0], q[1], q[2], q[3]));
  const SimTK::Vec3 w_B = ~R_WB * SimTK::Vec3(u[0], u[1], u[2]);
  for (int i = 0; i < 3; ++i) {
    out.p_WB[i] = q[4 + i];
    out.v_WB_W[i] = u[3 + i];
    out.w_WB_B[i] = w_B[i];
  }
}

void VehicleModel::tilt_joints(double* alpha, double* alpha_dot) const noexcept {
  const Impl& m = *impl_;
  for (int i = 0; i < kArms; ++i) {
    alpha[i] = m.arms[static_cast<std::size_t>(i)].getOneQ(m.state(), 0);
    alpha_dot[i] = m.arms[static_cast<std::size_t>(i)].getOneU(m.state(), 0);
  }
}

void VehicleModel::period_variable(double* omega_cmd, double* alpha_cmd,
                                   double* tilt_udot) const noexcept {
  const Impl& m = *impl_;
  const PeriodValue& v = m.period.get(m.state());
  for (int i = 0; i < kArms; ++i) {
    omega_cmd[i] = v[i];
    alpha_cmd[i] = v[kArms + i];
    tilt_udot[i] = v[kUdotOffset + i];
  }
}

void VehicleModel::central_momentum(double* L_W, double* P_W) const {
  const Impl& m = *impl_;
  m.system.realize(m.state(), SimTK::Stage::Velocity);
  const SimTK::SpatialVec h = m.matter.calcSystemCentralMomentum(m.state());
  for (int i = 0; i < 3; ++i) {
    L_W[i] = h[0][i];
    P_W[i] = h[1][i];
  }
}

long VehicleModel::realizations() const noexcept {
  return impl_->integrator ? impl_->integrator->getNumRealizations() : impl_->own_realizations;
}
long VehicleModel::steps() const noexcept {
  return impl_->integrator ? impl_->integrator->getNumStepsTaken() : impl_->own_steps;
}
const char* VehicleModel::method_name() const noexcept {
  return impl_->integrator ? impl_->integrator->getMethodName() : "SemiExplicitEuler";
}
ScratchUse VehicleModel::scratch_use() const noexcept {
  const omniexec::ScratchArena::Stats st = impl_->scratch.stats();
  return {static_cast<long>(st.allocations), static_cast<long>(st.overflows),
          static_cast<long>(st.high_water), static_cast<long>(st.capacity)};
}
const char* VehicleModel::last_error() const noexcept { return impl_->error; }

}  // namespace omniexec::simbody_plant
