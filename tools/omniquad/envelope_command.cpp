// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// `omniexec-omniquad envelope VEHICLE.yaml`: which body wrenches the vehicle reaches
// through its allocator, within rotor-speed and servo-angle limits.
//
// Three sets, each a 3D slice of the 6D wrench space (docs/envelope.md):
//   force             F sampled, M = 0
//   torque            M sampled, F = 0
//   torque_at_hover   M sampled, F = (0, 0, m g)   (the authority in flight)
// For each: `samples` commanded wrenches uniform in a ball larger than the
// vehicle can reach (seeded mt19937_64: deterministic), each allocated by
// the real plugin (loaded by the real loader, parameters validated against
// the vehicle file) and kept when the allocator did not saturate AND
// omniquad::wrench_from_actuators(omega, alpha) reproduces the command; the
// maximum along each axis in both directions by bisection on the magnitude;
// and the envelope's boundary along samples/10 random directions (bisection
// again), coloured in the plots by the efficiency index
//   eta_f = |sum_i f_i| / sum_i |f_i|,  eta_m = |sum_i m_i| / sum_i |m_i|
// (Allenspach et al. 2020), f_i = k_f omega_i^2 n_i(alpha_i) the rotor force,
// m_i = p_i x f_i + s_i k_m f_i its moment about the body origin.
#include "envelope_command.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "output.hpp"
#include "gnuplot.hpp"
#include "omniexec/plugin_harness.hpp"
#include "omniquad/vehicle.hpp"
#include "params.hpp"
#include "yaml_reader.hpp"

namespace omniexec::cli {
namespace fs = std::filesystem;

namespace {

using omniquad::Vec3;
using omniquad::Vec6;

constexpr int kBisectionSteps = 60;
// An allocator that reads the actual actuators (omni_prio: tilts move at most
// rate x horizon from where they are) reaches a static request over several
// periods: each request starts from rest (activate) and runs up to this
// many periods, the servos following the command exactly, until the command
// reproduces the request or stops improving.
constexpr int kSettlePeriods = 300;
// ... or stops improving: no better than its best for this many periods (a
// rotor at no thrust turns towards the preferred tilt slowly, without any
// effect on the wrench until it spins up).
constexpr int kStallPeriods = 60;
constexpr double kGravity = 9.81;  // m/s^2, as the plants use it

std::string num(double v, const char* fmt = "%.6g") {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

// Quote a string for a gnuplot single-quoted literal.

std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      o += ' ';
      continue;
    }
    o += c;
  }
  return o + "\"";
}

struct Result {
  bool reachable = false;
  double eta_f = std::nan("");
  double eta_m = std::nan("");
  double error = 0;  // |reproduced - commanded|
  bool saturated = false;  // the allocator's flag
};

class Envelope {
 public:
  Envelope(const std::string& allocator, const std::string& params, const std::string& vehicle_file,
           const omniquad::VehicleParams& v)
      : vehicle_(v),
        harness_(allocator, params, options(vehicle_file)),
        tol_(1e-5 * omniquad::kRotors * v.rotor.max_thrust()) {
    for (const auto& p : harness_.spec().inputs()) settles_ = settles_ || p.name == "actuator_state";
    harness_.configure();
    harness_.activate(0.0);
  }

  Result allocate(const Vec6& w) {
    auto& in = harness_.input<Wrench>("wrench_cmd");
    for (int k = 0; k < 3; ++k) {
      in.f[k] = w[k];
      in.tau[k] = w[3 + k];
    }
    in.frame = kWrenchInBody;
    const auto& out = harness_.output<ActuatorCommand>("actuator_cmd");
    const double exact = 1e-6 * (1.0 + w.norm());
    double error = INFINITY;
    int best = 0;
    if (settles_) {
      harness_.activate(0.0);  // from rest: no path through earlier requests
      auto& actual = harness_.input<ActuatorState>("actuator_state");
      actual = ActuatorState{};
      actual.count = omniquad::kRotors;
      for (int p = 0; p < kSettlePeriods; ++p) {
        harness_.step();
        for (int i = 0; i < omniquad::kRotors; ++i) {
          actual.omega[i] = out.omega[i];
          actual.alpha[i] = out.alpha[i];
        }
        const double e = (omniquad::wrench_from_actuators(vehicle_, out.omega, out.alpha) - w).norm();
        if (e < error - 1e-9 * (1.0 + w.norm())) {
          error = e;
          best = p;
        }
        if (e <= exact || p - best >= kStallPeriods) break;
      }
    } else {
      harness_.step();
    }
    const Vec6 made = omniquad::wrench_from_actuators(vehicle_, out.omega, out.alpha);
    Result r;
    r.error = (made - w).norm();
    // Within the limits and really made: the allocator clipped nothing and
    // the reproduced wrench equals the command to rounding; or it flagged a
    // clip whose effect on the wrench is below tol_ (the vehicle file's
    // servo range +-3.14159 misses +-pi by 2.65e-6 rad, so a rotor turned
    // exactly upside down is "clipped" by that much: docs/envelope.md).
    r.saturated = out.saturated != 0.0;
    // A settling allocator (omni_prio) regularises towards its preferred
    // solution, which leaves a residual of ~1e-5 relative when it converges:
    // it is held to tol_ as a flagged clip is.
    r.reachable = r.error <= (r.saturated || settles_ ? tol_ : exact) && within_limits(out);
    Vec3 f_sum = Vec3::Zero(), m_sum = Vec3::Zero();
    double f_abs = 0, m_abs = 0;
    for (int i = 0; i < omniquad::kRotors; ++i) {
      const Vec3 f = vehicle_.rotor.thrust(out.omega[i]) * vehicle_.thrust_direction(i, out.alpha[i]);
      const Vec3 m = vehicle_.rotor_position(i).cross(f) + vehicle_.spin[i] * vehicle_.rotor.k_m * f;
      f_sum += f;
      m_sum += m;
      f_abs += f.norm();
      m_abs += m.norm();
    }
    if (f_abs > 1e-9) r.eta_f = f_sum.norm() / f_abs;
    if (m_abs > 1e-9) r.eta_m = m_sum.norm() / m_abs;
    return r;
  }

  /// Our own check, whatever the allocator says: every rotor speed and tilt
  /// within the vehicle's limits (to rounding).
  bool within_limits(const ActuatorCommand& c) const {
    const auto& r = vehicle_.rotor;
    const auto& sv = vehicle_.servo;
    for (int i = 0; i < omniquad::kRotors; ++i) {
      if (!(c.omega[i] >= r.omega_min - 1e-9 && c.omega[i] <= r.omega_max * (1 + 1e-12))) return false;
      if (!(c.alpha[i] >= sv.alpha_min - 1e-12 && c.alpha[i] <= sv.alpha_max + 1e-12)) return false;
    }
    return true;
  }

  /// Largest s in [0, hi] with base + s * dir reachable (bisection; assumes
  /// the reachable part of the ray is an interval from s = 0).
  double max_along(const Vec6& base, const Vec6& dir, double hi) {
    if (allocate(base + hi * dir).reachable) return hi;
    double lo = 0;
    for (int k = 0; k < kBisectionSteps; ++k) {
      const double mid = 0.5 * (lo + hi);
      (allocate(base + mid * dir).reachable ? lo : hi) = mid;
    }
    return lo;
  }

 private:
  static omniexec::HarnessOptions options(const std::string& vehicle) {
    omniexec::HarnessOptions o;
    o.vehicle_file = vehicle;
    return o;
  }
  omniquad::VehicleParams vehicle_;
  omniexec::PluginHarness harness_;
  bool settles_ = false;  // the allocator reads actuator_state: settle over periods

 public:
  const double tol_;  ///< N or N m: wrench error accepted when the allocator flags a clip
};

struct SetResult {
  std::string name;        // force, torque, torque_at_hover
  std::string quantity;    // F or M
  std::string unit;        // N or N m
  std::string eta_name;    // eta_f or eta_m
  int offset = 0;          // 0: sample the force, 3: the torque
  Vec6 base = Vec6::Zero();
  double radius = 0;
  std::array<double, 6> axis_max{};  // +x -x +y -y +z -z
  int reachable = 0;
  int flagged = 0;  // of those, flagged saturated by the allocator (clip below tolerance)
  int samples = 0;
  double eta_min = INFINITY, eta_max = -INFINITY;           // over reachable samples
  double boundary_eta_min = INFINITY, boundary_eta_max = -INFINITY;
  std::vector<std::array<double, 4>> boundary;  // x y z eta
};

const char* kAxisNames[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};

void run_set(Envelope& env, SetResult& s, int samples, std::mt19937_64& rng) {
  for (int a = 0; a < 6; ++a) {
    Vec6 dir = Vec6::Zero();
    dir[s.offset + a / 2] = (a % 2 == 0) ? 1.0 : -1.0;
    s.axis_max[a] = env.max_along(s.base, dir, s.radius);
  }
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  auto direction = [&] {
    Vec3 d;
    do {
      d = Vec3(normal(rng), normal(rng), normal(rng));
    } while (d.norm() < 1e-9);
    return Vec3(d.normalized());
  };
  s.samples = samples;
  for (int k = 0; k < samples; ++k) {
    const Vec3 d = direction();
    const double r = s.radius * std::cbrt(uniform(rng));  // uniform in the ball
    Vec6 w = s.base;
    w.segment<3>(s.offset) += r * d;
    const Result res = env.allocate(w);
    if (!res.reachable) continue;
    ++s.reachable;
    if (res.saturated) ++s.flagged;
    const double eta = s.offset == 0 ? res.eta_f : res.eta_m;
    if (std::isfinite(eta)) {
      s.eta_min = std::min(s.eta_min, eta);
      s.eta_max = std::max(s.eta_max, eta);
    }
  }
  const int directions = std::max(50, samples / 10);
  for (int k = 0; k < directions; ++k) {
    const Vec3 d = direction();
    Vec6 dir = Vec6::Zero();
    dir.segment<3>(s.offset) = d;
    const double m = env.max_along(s.base, dir, s.radius);
    const Result res = env.allocate(s.base + m * dir);
    const double eta = s.offset == 0 ? res.eta_f : res.eta_m;
    if (std::isfinite(eta)) {
      s.boundary_eta_min = std::min(s.boundary_eta_min, eta);
      s.boundary_eta_max = std::max(s.boundary_eta_max, eta);
    }
    const Vec3 p = m * d;
    s.boundary.push_back({p[0], p[1], p[2], eta});
  }
}

struct Paper {
  double force_xy = 30, force_z = 50, torque_xy = 5.8, torque_z = 10.3;
  double eta_f[2] = {0.69, 0.99}, eta_m[2] = {0.72, 1.0};
};

std::string json_set(const SetResult& s) {
  std::ostringstream o;
  o << "  " << json_string(s.name) << ": {\n";
  o << "    \"commanded\": " << json_string(s.quantity + " sampled, " +
                                             (s.offset == 0 ? "M" : "F") + " = [" + num(s.base[s.offset == 0 ? 3 : 0]) + ", " +
                                             num(s.base[s.offset == 0 ? 4 : 1]) + ", " +
                                             num(s.base[s.offset == 0 ? 5 : 2]) + "]") << ",\n";
  o << "    \"unit\": " << json_string(s.unit) << ",\n";
  o << "    \"ball_radius\": " << num(s.radius) << ",\n";
  o << "    \"axis_max\": {";
  for (int a = 0; a < 6; ++a) o << (a ? ", " : "") << json_string(kAxisNames[a]) << ": " << num(s.axis_max[a]);
  o << "},\n";
  o << "    \"samples\": " << s.samples << ",\n    \"reachable\": " << s.reachable
    << ",\n    \"reachable_flagged_saturated\": " << s.flagged << ",\n";
  o << "    \"" << s.eta_name << "\": [" << num(s.eta_min) << ", " << num(s.eta_max) << "],\n";
  o << "    \"" << s.eta_name << "_boundary\": [" << num(s.boundary_eta_min) << ", "
    << num(s.boundary_eta_max) << "],\n";
  o << "    \"boundary_points\": " << s.boundary.size() << "\n  }";
  return o.str();
}

bool write_plot(const SetResult& s, const fs::path& out, std::string& error) {
  std::ostringstream data;
  for (const auto& p : s.boundary) {
    data << num(p[0], "%.5g") << " " << num(p[1], "%.5g") << " " << num(p[2], "%.5g") << " "
         << (std::isfinite(p[3]) ? num(p[3], "%.4f") : std::string("NaN")) << "\n";
  }
  const fs::path dat = out / (s.name + "_boundary.dat");
  if (!write_file_atomic(dat, data.str(), error)) return false;
  std::ostringstream gpl;
  const std::string u = s.unit;
  // gnuplot runs in OUT/plots: file names relative to it.
  const std::string png = s.name + "_envelope.png";
  gpl << "set terminal pngcairo size 900,800 noenhanced\n"
      << "set output " << gnuplot_quote(png) << "\n"
      << "set title " << gnuplot_quote(s.name + " envelope (boundary along random directions), coloured by " +
                                       s.eta_name) << "\n"
      << "set xlabel " << gnuplot_quote(s.quantity + "x [" + u + "]") << "\nset ylabel "
      << gnuplot_quote(s.quantity + "y [" + u + "]") << "\nset zlabel "
      << gnuplot_quote(s.quantity + "z [" + u + "]") << " rotate parallel\n"
      << "set view 60, 35\nset view equal xy\nset ticslevel 0\nset grid\n"
      << "set palette defined (0 'dark-blue', 0.5 'cyan', 0.75 'yellow', 1 'red')\n"
      << "set cbrange [0.4:1]\nset cblabel " << gnuplot_quote(s.eta_name) << "\n"
      << "splot " << gnuplot_quote("../" + dat.filename().string())
      << " using 1:2:3:4 with points pt 7 ps 0.6 palette notitle\n";
  std::error_code ec;
  fs::create_directories(out / "plots", ec);
  return run_gnuplot(out / "plots", out / "plots" / (s.name + "_envelope.gp"), gpl.str(), error) &&
         png_complete(out / "plots" / png, error);
}

std::string pct(double ours, double paper) { return num(100.0 * (ours - paper) / paper, "%+.0f %%"); }

// The three sets (force, torque, torque at hover) through one allocator,
// the same samples for the same seed.
std::vector<SetResult> compute_sets(Envelope& env, const omniquad::VehicleParams& vehicle, int samples,
                                    std::uint64_t seed) {
  const double f_max = vehicle.rotor.max_thrust();
  const double lever = vehicle.arm_length + vehicle.rotor.k_m;
  const double weight = vehicle.total_mass() * kGravity;
  std::vector<SetResult> sets(3);
  sets[0].name = "force";
  sets[0].quantity = "F";
  sets[0].unit = "N";
  sets[0].eta_name = "eta_f";
  sets[0].offset = 0;
  sets[0].radius = 1.25 * omniquad::kRotors * f_max;
  sets[1].name = "torque";
  sets[1].quantity = "M";
  sets[1].unit = "N m";
  sets[1].eta_name = "eta_m";
  sets[1].offset = 3;
  sets[1].radius = 1.25 * omniquad::kRotors * f_max * lever;
  sets[2] = sets[1];
  sets[2].name = "torque_at_hover";
  sets[2].base[2] = weight;
  std::mt19937_64 rng(seed);
  for (auto& s : sets) run_set(env, s, samples, rng);
  return sets;
}

// The table's quantities of a result: +z, -z, x/y force, x/y torque, z
// torque, x/y torque at hover, z torque at hover.
std::array<double, 7> headline(const std::vector<SetResult>& sets) {
  const SetResult& F = sets[0];
  const SetResult& M = sets[1];
  const SetResult& H = sets[2];
  return {F.axis_max[4],
          F.axis_max[5],
          std::min({F.axis_max[0], F.axis_max[1], F.axis_max[2], F.axis_max[3]}),
          std::min({M.axis_max[0], M.axis_max[1], M.axis_max[2], M.axis_max[3]}),
          std::min(M.axis_max[4], M.axis_max[5]),
          std::min({H.axis_max[0], H.axis_max[1], H.axis_max[2], H.axis_max[3]}),
          std::min(H.axis_max[4], H.axis_max[5])};
}
const char* kHeadlineNames[7] = {"max force +z (M = 0) [N]", "max force -z (M = 0) [N]",
                                 "max force x, y (M = 0) [N]", "max torque x, y (F = 0) [N m]",
                                 "max torque z (F = 0) [N m]", "max torque x, y (F = m g z, hover) [N m]",
                                 "max torque z (F = m g z, hover) [N m]"};

}  // namespace

int envelope(const EnvelopeArgs& args) {
  if (args.samples < 1 || args.samples > 10000000) {
    std::fprintf(stderr, "omniexec-omniquad: envelope: --samples %d is outside [1, 10000000]\n", args.samples);
    return kExitBadInput;
  }
  // The vehicle file: YAML errors with file:line:col, then every vehicle
  // parameter validated as the scenario loader does (file:line:col of a bad value).
  omniquad::VehicleParams vehicle;
  std::unique_ptr<Envelope> env, other;
  try {
    const ConfigNode root = load_config_file(args.vehicle, "vehicle file");
    if (!root.is_map()) throw ConfigError(args.vehicle + ":1:1: a vehicle file is a YAML map");
    PluginSpec spec;
    omniquad::declare_vehicle_params(spec, omniquad::kAll);
    ConfigNode no_params;
    no_params.src = Source{"--params", "params", ""};
    const ParamSet ps = validate_params(spec, "envelope", no_params, &root);
    vehicle = omniquad::read_vehicle_params(ps, omniquad::kAll);
    env = std::make_unique<Envelope>(args.allocator, args.params, args.vehicle, vehicle);
    if (!args.compare.empty()) other = std::make_unique<Envelope>(args.compare, args.compare_params, args.vehicle, vehicle);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "omniexec-omniquad: envelope: %s\n", e.what());
    return kExitBadInput;
  }
  const fs::path out = args.out.empty() ? fs::path("out") / "envelope" : fs::path(args.out);
  std::error_code ec;
  fs::create_directories(out / "plots", ec);
  if (ec) {
    std::fprintf(stderr, "omniexec-omniquad: envelope: cannot create %s: %s\n", out.c_str(), ec.message().c_str());
    return kExitBadInput;
  }

  const double f_max = vehicle.rotor.max_thrust();
  const double weight = vehicle.total_mass() * kGravity;
  const std::vector<SetResult> sets = compute_sets(*env, vehicle, args.samples, args.seed);
  std::vector<SetResult> compared;
  if (other) compared = compute_sets(*other, vehicle, args.samples, args.seed);

  const Paper paper;
  const SetResult& F = sets[0];
  const SetResult& M = sets[1];
  const SetResult& H = sets[2];
  const double fxy = std::min({F.axis_max[0], F.axis_max[1], F.axis_max[2], F.axis_max[3]});
  const double mxy = std::min({M.axis_max[0], M.axis_max[1], M.axis_max[2], M.axis_max[3]});
  const double mz = std::min(M.axis_max[4], M.axis_max[5]);
  const double hxy = std::min({H.axis_max[0], H.axis_max[1], H.axis_max[2], H.axis_max[3]});
  const double hz = std::min(H.axis_max[4], H.axis_max[5]);

  // envelope.json
  std::ostringstream j;
  j << "{\n  \"vehicle\": " << json_string(args.vehicle) << ",\n  \"allocator\": "
    << json_string(args.allocator) << ",\n  \"allocator_params\": " << json_string(args.params)
    << ",\n  \"seed\": " << args.seed << ",\n  \"samples_per_set\": " << args.samples << ",\n";
  j << "  \"rotor_max_thrust_N\": " << num(f_max) << ",\n  \"weight_N\": " << num(weight) << ",\n";
  for (const auto& s : sets) j << json_set(s) << ",\n";
  if (other) {
    j << "  \"compared\": {\n  \"allocator\": " << json_string(args.compare) << ",\n  \"allocator_params\": "
      << json_string(args.compare_params) << ",\n";
    for (const auto& s : compared) j << json_set(s) << ",\n";
    j << "  \"same_seed_and_samples\": true\n  },\n";
  }
  j << "  \"paper\": {\"force_z\": 50, \"force_xy\": 30, \"torque_xy\": 5.8, \"torque_z\": 10.3, "
       "\"eta_f\": [0.69, 0.99], \"eta_m\": [0.72, 1]}\n}\n";

  // envelope.md
  std::ostringstream md;
  md << "# Wrench envelope: " << args.vehicle << "\n\n"
     << "Allocator `" << args.allocator << "` (params `" << args.params << "`), seed " << args.seed
     << ", " << args.samples << " random commanded wrenches per set, axis maxima by bisection "
     << "(both directions, the smaller given where the two differ). Reachable = the allocator "
     << "clipped no rotor speed or tilt and `wrench_from_actuators` reproduces the command (a clip "
     << "flagged by the allocator is accepted when the reproduced wrench is within " << num(env->tol_, "%.2g")
     << " N or N m of the command: the servo range +-3.14159 misses +-pi). "
     << "See docs/envelope.md for why ours and the paper's differ.\n\n"
     << "| quantity | ours | paper | difference |\n|---|---:|---:|---:|\n"
     << "| max force +z (M = 0) [N] | " << num(F.axis_max[4], "%.2f") << " | 50 | " << pct(F.axis_max[4], 50) << " |\n"
     << "| max force -z (M = 0) [N] | " << num(F.axis_max[5], "%.2f") << " | - | |\n"
     << "| max force x, y (M = 0) [N] | " << num(fxy, "%.2f") << " | 30 | " << pct(fxy, 30) << " |\n"
     << "| max torque x, y (F = 0) [N m] | " << num(mxy, "%.2f") << " | 5.8 | " << pct(mxy, 5.8) << " |\n"
     << "| max torque z (F = 0) [N m] | " << num(mz, "%.2f") << " | 10.3 | " << pct(mz, 10.3) << " |\n"
     << "| max torque x, y (F = m g z, hover) [N m] | " << num(hxy, "%.2f") << " | 5.8 | " << pct(hxy, 5.8) << " |\n"
     << "| max torque z (F = m g z, hover) [N m] | " << num(hz, "%.2f") << " | 10.3 | " << pct(hz, 10.3) << " |\n"
     << "| eta_f, reachable force samples | [" << num(F.eta_min, "%.2f") << ", " << num(F.eta_max, "%.2f")
     << "] | [0.69, 0.99] | |\n"
     << "| eta_f, on the force envelope's boundary | [" << num(F.boundary_eta_min, "%.2f") << ", "
     << num(F.boundary_eta_max, "%.2f") << "] | [0.69, 0.99] | |\n"
     << "| eta_m, reachable torque samples (F = 0) | [" << num(M.eta_min, "%.2f") << ", " << num(M.eta_max, "%.2f")
     << "] | [0.72, 1] | |\n"
     << "| eta_m, on the torque envelope's boundary (F = 0) | [" << num(M.boundary_eta_min, "%.2f") << ", "
     << num(M.boundary_eta_max, "%.2f") << "] | [0.72, 1] | |\n"
     << "| eta_m, reachable torque samples at hover | [" << num(H.eta_min, "%.2f") << ", " << num(H.eta_max, "%.2f")
     << "] | [0.72, 1] | |\n\n"
     << "Per axis (both directions):\n\n| set | +x | -x | +y | -y | +z | -z | reachable samples (of which flagged saturated, clip within tolerance) |\n"
     << "|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& s : sets) {
    md << "| " << s.name << " [" << s.unit << "] |";
    for (double v : s.axis_max) md << " " << num(v, "%.2f") << " |";
    md << " " << s.reachable << " / " << s.samples << " (" << s.flagged << " flagged) |\n";
  }
  if (other) {
    const auto a = headline(sets);
    const auto b = headline(compared);
    md << "\nAllocators side by side (the same " << args.samples << " samples per set, seed " << args.seed
       << "; reachable as above, through each allocator):\n\n| quantity | `" << args.allocator << "` | `"
       << args.compare << "` | difference |\n|---|---:|---:|---:|\n";
    for (int q = 0; q < 7; ++q) {
      md << "| " << kHeadlineNames[q] << " | " << num(a[q], "%.2f") << " | " << num(b[q], "%.2f") << " | "
         << (a[q] > 0 ? pct(b[q], a[q]) : std::string("")) << " |\n";
    }
    for (std::size_t k = 0; k < sets.size(); ++k) {
      md << "| reachable samples, " << sets[k].name << " | " << sets[k].reachable << " / " << sets[k].samples << " | "
         << compared[k].reachable << " / " << compared[k].samples << " | |\n";
    }
  }
  md << "\nOne rotor's largest thrust k_f omega_max^2 = " << num(f_max, "%.3f") << " N; weight m g = "
     << num(weight, "%.2f") << " N.\n";
  if (!args.no_plots) {
    md << "\n![force envelope](plots/force_envelope.png)\n![torque envelope](plots/torque_envelope.png)\n"
       << "![torque envelope at hover](plots/torque_at_hover_envelope.png)\n";
  }
  std::string error;
  if (!write_file_atomic(out / "envelope.json", j.str(), error) ||
      !write_file_atomic(out / "envelope.md", md.str(), error)) {
    std::fprintf(stderr, "omniexec-omniquad: envelope: %s\n", error.c_str());
    return kExitFailed;
  }
  if (!args.no_plots) {
    for (const auto& s : sets) {
      if (!write_plot(s, out, error)) {
        std::fprintf(stderr, "omniexec-omniquad: envelope: %s\n", error.c_str());
        return kExitFailed;
      }
    }
  }
  std::printf("%s\nwrote %s and %s\n", md.str().c_str(), (out / "envelope.md").c_str(),
              (out / "envelope.json").c_str());
  return kExitOk;
}

}  // namespace omniexec::cli
