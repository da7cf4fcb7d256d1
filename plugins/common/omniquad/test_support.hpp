// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// Helpers shared by the OmniQuad plugins' GoogleTest programs: the vehicle
// file's numbers derived by hand, harness options, error capture and small
// conversions. Test code only.
#pragma once

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

#include "omniexec/plugin.hpp"
#include "omniexec/plugin_harness.hpp"

namespace omniquad::test {

inline const std::string kVehicleFile = OMNIEXEC_SOURCE_DIR "/scenarios/vehicles/omniquad.yaml";

/// From the vehicle file, by hand: m = m_body + 4 m_arm; J diagonal by the
/// parallel-axis theorem for the X layout (arms at +-45, +-135 deg, arm group
/// inertia diag(I_a, I_c, I_u) in (along, across, up) axes at d along the arm):
///   J_xx = J_body,x + 2 (I_a + I_c) + 2 m_arm d^2   (cos^2 = sin^2 = 1/2 at 45 deg)
///   J_yy = J_body,y + 2 (I_a + I_c) + 2 m_arm d^2
///   J_zz = J_body,z + 4 I_u + 4 m_arm d^2;
/// k_f of the rotor thrust k_f omega^2.
struct VehicleNumbers {
  double m = 0;
  Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
  double k_f = 0;
};

inline VehicleNumbers vehicle() {
  const YAML::Node y = YAML::LoadFile(kVehicleFile);
  const double m_body = y["body"]["mass"].as<double>();
  const double m_arm = y["arm_group"]["mass"].as<double>();
  const double d = y["arm_group"]["com_distance"].as<double>();
  const YAML::Node jb = y["body"]["inertia"];
  const YAML::Node ja = y["arm_group"]["inertia"];
  VehicleNumbers v;
  v.m = m_body + 4.0 * m_arm;
  const double lateral = 2.0 * (ja[0].as<double>() + ja[1].as<double>()) + 2.0 * m_arm * d * d;
  v.J.diagonal() << jb[0].as<double>() + lateral, jb[1].as<double>() + lateral,
      jb[2].as<double>() + 4.0 * ja[2].as<double>() + 4.0 * m_arm * d * d;
  v.k_f = y["rotor"]["k_f"].as<double>();
  return v;
}

/// Harness options reading the real vehicle file, at `rate_hz` (0 = base).
inline omniexec::HarnessOptions options(double rate_hz = 0.0) {
  omniexec::HarnessOptions o;
  o.vehicle_file = kVehicleFile;
  o.rate_hz = rate_hz;
  return o;
}

/// The ConfigError text of configuring `plugin` with `params_yaml`, or "<no error>".
inline std::string config_error(const std::string& plugin, const std::string& params_yaml,
                                double rate_hz = 0.0) {
  try {
    omniexec::PluginHarness h(plugin, params_yaml, options(rate_hz));
    h.configure();
  } catch (const omniexec::ConfigError& e) {
    return e.what();
  }
  return "<no error>";
}

inline void expect_contains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << text << "' lacks '" << part << "'";
}

/// ZYX roll, pitch, yaw.
inline Eigen::Quaterniond rpy(double roll, double pitch, double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

inline void set3(double (&dst)[3], const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) dst[i] = v[i];
}
inline void setq(double (&dst)[4], const Eigen::Quaterniond& q) {
  dst[0] = q.w();
  dst[1] = q.x();
  dst[2] = q.y();
  dst[3] = q.z();
}
inline Eigen::Vector3d get3(const double (&src)[3]) { return Eigen::Vector3d(src[0], src[1], src[2]); }

}  // namespace omniquad::test
