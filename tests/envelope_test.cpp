// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// `omniexec-omniquad envelope` end to end through the real binary: exit codes, the
// outputs, determinism for a seed, the +z force of four rotors at omega_max,
// refusals of a bad vehicle file with file:line (docs/envelope.md).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "support.hpp"

namespace omniexec {
namespace {

namespace fs = std::filesystem;

const std::string kVehicle = test::source_path("scenarios/vehicles/omniquad.yaml");

TEST(Envelope, WritesTablesJsonAndPlots) {
  const auto dir = test::temp_dir("envelope_run");
  auto r = test::run_omniquad({"envelope", kVehicle, "--samples", "3000", "--out", dir.string()}, "envelope");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const YAML::Node j = YAML::LoadFile((dir / "envelope.json").string());
  EXPECT_EQ(j["allocator"].as<std::string>(), "omni_static");
  EXPECT_EQ(j["samples_per_set"].as<int>(), 3000);
  // +z: four upright rotors at omega_max, 4 k_f omega_max^2 (YAML: read the file).
  const YAML::Node v = YAML::LoadFile(kVehicle);
  const double w = v["rotor"]["omega_max"].as<double>();
  const double fz = 4 * v["rotor"]["k_f"].as<double>() * w * w;
  EXPECT_NEAR(j["force"]["axis_max"]["+z"].as<double>(), fz, 2e-5 * fz);  // bisection within the 5e-4 N clip tolerance
  EXPECT_NEAR(j["force"]["axis_max"]["+z"].as<double>(), 50.0, 0.005 * 50.0);  // the paper's 50 N
  // The X layout is symmetric: +-x, +-y alike; the eta ranges inside [0, 1].
  const double fx = j["force"]["axis_max"]["+x"].as<double>();
  for (const char* a : {"-x", "+y", "-y"}) EXPECT_NEAR(j["force"]["axis_max"][a].as<double>(), fx, 1e-6 * fx) << a;
  EXPECT_GT(fx, 20.0);
  EXPECT_LT(fx, fz);
  for (const char* set : {"force", "torque", "torque_at_hover"}) {
    EXPECT_GT(j[set]["reachable"].as<int>(), 0) << set;
    EXPECT_LT(j[set]["reachable"].as<int>(), 3000) << set;  // the ball reaches past the envelope
  }
  for (const auto& [set, eta] : {std::pair<const char*, const char*>{"force", "eta_f"}, {"torque", "eta_m"}}) {
    const double lo = j[set][eta][0].as<double>(), hi = j[set][eta][1].as<double>();
    EXPECT_GT(lo, 0.5) << set;
    EXPECT_LE(hi, 1.0 + 1e-9) << set;
    EXPECT_LT(lo, hi) << set;
  }
  const std::string md = test::read_file(dir / "envelope.md");
  for (const char* part : {"| max force +z (M = 0) [N] | 50.01 | 50 |", "| 30 |", "| 5.8 |", "| 10.3 |",
                           "[0.69, 0.99]", "[0.72, 1]"}) {
    EXPECT_NE(md.find(part), std::string::npos) << part << "\n" << md;
  }
  for (const char* png : {"force_envelope.png", "torque_envelope.png", "torque_at_hover_envelope.png"}) {
    const std::string data = test::read_file(dir / "plots" / png);
    ASSERT_GT(data.size(), 1000u) << png;
    EXPECT_EQ(data.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << png;
  }
}

// omni_prio beside omni_static on the same samples: it settles over periods
// (its tilts move at most rate x horizon from where they are), and every
// sample it is credited with is checked against the vehicle's limits and
// the forward model by the tool itself. With equal weights it reaches every
// axis maximum of omni_static and more yaw torque (it uses the rotors'
// drag and the tilts together); the default priority weights shrink its
// roll/pitch torque at F = 0 (docs/envelope.md, "Allocators side by side").
TEST(Envelope, ThePrioritisedAllocatorBesideTheStaticOne) {
  const auto dir = test::temp_dir("envelope_compare");
  auto r = test::run_omniquad({"envelope", kVehicle, "--samples", "200", "--no-plots", "--compare", "omni_prio",
                               "--compare-params", "{weights: [1, 1, 1, 1, 1, 1]}", "--out", dir.string()},
                              "envelope");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const YAML::Node j = YAML::LoadFile((dir / "envelope.json").string());
  EXPECT_EQ(j["compared"]["allocator"].as<std::string>(), "omni_prio");
  for (const char* set : {"force", "torque", "torque_at_hover"}) {
    for (const char* a : {"+x", "-x", "+y", "-y", "+z", "-z"}) {
      const double old_max = j[set]["axis_max"][a].as<double>();
      const double new_max = j["compared"][set]["axis_max"][a].as<double>();
      EXPECT_GE(new_max, old_max * (1 - 1e-4)) << set << " " << a;
    }
  }
  EXPECT_GT(j["compared"]["torque"]["axis_max"]["+z"].as<double>(),
            1.01 * j["torque"]["axis_max"]["+z"].as<double>());
  const std::string md = test::read_file(dir / "envelope.md");
  EXPECT_NE(md.find("| quantity | `omni_static` | `omni_prio` | difference |"), std::string::npos) << md;
  EXPECT_NE(md.find("| reachable samples, force | "), std::string::npos) << md;
  // The default weights: its roll/pitch torque at F = 0 is below omni_static's.
  r = test::run_omniquad({"envelope", kVehicle, "--samples", "50", "--no-plots", "--allocator", "omni_prio", "--out",
                          (dir / "default").string()},
                         "envelope");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const YAML::Node d = YAML::LoadFile((dir / "default" / "envelope.json").string());
  EXPECT_LT(d["torque"]["axis_max"]["+x"].as<double>(), 0.9 * j["torque"]["axis_max"]["+x"].as<double>());
  // An unknown allocator to compare with is bad input.
  r = test::run_omniquad({"envelope", kVehicle, "--compare", "no_such_allocator", "--out", (dir / "bad").string()},
                         "envelope");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no_such_allocator"), std::string::npos) << r.err;
}

TEST(Envelope, DeterministicForASeed) {
  const auto dir = test::temp_dir("envelope_seed");
  std::string json[3];
  for (int i = 0; i < 3; ++i) {
    const std::string seed = i < 2 ? "5" : "6";
    auto r = test::run_omniquad({"envelope", kVehicle, "--samples", "1000", "--seed", seed, "--no-plots",
                            "--out", (dir / std::to_string(i)).string()}, "envelope");
    ASSERT_EQ(r.code, 0) << r.err;
    json[i] = test::read_file(dir / std::to_string(i) / "envelope.json");
    EXPECT_FALSE(fs::exists(dir / std::to_string(i) / "plots" / "force_envelope.png"));
  }
  EXPECT_EQ(json[0], json[1]);
  EXPECT_NE(json[0], json[2]);  // another seed, other samples
  EXPECT_EQ(test::read_file(dir / "0" / "force_boundary.dat"), test::read_file(dir / "1" / "force_boundary.dat"));
}

TEST(Envelope, BadInputExitsTwo) {
  const auto dir = test::temp_dir("envelope_bad");
  std::string text = test::read_file(kVehicle);
  const auto pos = text.find("  k_f: 2.585e-6");
  ASSERT_NE(pos, std::string::npos);
  const int line = static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n')) + 1;
  text.replace(pos, 15, "  k_f: -1");
  const std::string bad = test::write_file(dir / "bad.yaml", text);
  auto r = test::run_omniquad({"envelope", bad, "--out", (dir / "out").string()}, "envelope");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(bad + ":" + std::to_string(line) + ":8: rotor.k_f: -1 is outside"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "envelope.json"));
  const std::string broken = test::write_file(dir / "broken.yaml", "rotor: [1,\n  k_f: 2\n");
  r = test::run_omniquad({"envelope", broken}, "envelope");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(broken + ":3:1: "), std::string::npos) << r.err;
  r = test::run_omniquad({"envelope", (dir / "none.yaml").string()}, "envelope");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("cannot open vehicle file"), std::string::npos) << r.err;
  r = test::run_omniquad({"envelope", kVehicle, "--allocator", "no_such_plugin"}, "envelope");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no_such_plugin"), std::string::npos) << r.err;
  r = test::run_omniquad({"envelope", kVehicle, "--params", "{k_yaw: 3}"}, "envelope");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("k_yaw"), std::string::npos) << r.err;
  EXPECT_EQ(test::run_omniquad({"envelope"}, "envelope").code, 2);
  EXPECT_EQ(test::run_omniquad({"envelope", kVehicle, "--samples", "0"}, "envelope").code, 2);
}

}  // namespace
}  // namespace omniexec
