// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Fuzz harness "vehicle": the vehicle-file reader of the OmniQuad plugins,
// end to end. The input is a vehicle file, written to a temporary file; a
// fixed scenario names it (`vehicle: vehicle.yaml`) with the OmniQuad stack
// of scenarios/hover_step.yaml: the cvode plant (every vehicle key: mass
// properties, geometry, rotor, servo, end_effector; its contact law, drag
// and actuator models), the momentum estimator, the impedance controller
// and the omni_static allocator. load_scenario() reads and checks the file
// (a regular file, its size, YAML, a map), the Executive constructor
// validates every plugin's parameters against it (validate_params, the
// vehicle keys) and configures the plugins, which read them back
// (read_vehicle_params, read_contact_params, read_drag_and_noise, the
// actuator models) and refuse what is inconsistent. Never start() or run().
//
// A refusal is fine: ScenarioError, LoadError or ConfigError. Any other
// exception, a crash, a leak, undefined behaviour or a hang is a bug.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "executive.hpp"
#include "fuzz_support.hpp"
#include "loader.hpp"
#include "scenario.hpp"

namespace {

namespace fs = std::filesystem;

constexpr const char* kHarness = "vehicle";

constexpr std::string_view kScenario = R"(name: vehicle_fuzz
duration: 1.0
rate: 1000
vehicle: vehicle.yaml
initial_state:
  p_WB: [0, 0, 1.0]
plant:
  plugin: cvode
signals:
  reference:
    type: reference
    init: {p_WB: [0, 0, 1.0]}
  external_wrench:
    type: wrench
    init: {frame: 0}
tasks:
  estimator:
    plugin: momentum
  controller:
    plugin: impedance
  allocator:
    plugin: omni_static
record:
  rate: 100
)";

struct Setup {
  fs::path scenario;
  fs::path vehicle;
  omniexec::PluginLoader* loader = nullptr;
};

const Setup& setup() {
  static const Setup s = [] {
    Setup out;
    const fs::path dir = omniexec::fuzz::temp_dir(kHarness);
    out.scenario = dir / "scenario.yaml";
    out.vehicle = dir / "vehicle.yaml";
    omniexec::fuzz::write_file(kHarness, out.scenario, kScenario);
    out.loader = new omniexec::PluginLoader(std::vector<std::string>{OMNIEXEC_FUZZ_PLUGIN_DIR});
    return out;
  }();
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const Setup& s = setup();
  omniexec::fuzz::write_file(kHarness, s.vehicle, std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    omniexec::Scenario scenario = omniexec::load_scenario(s.scenario.string());
    omniexec::Executive exec(std::move(scenario), *s.loader);
    (void)exec.describe_wiring();
  } catch (const omniexec::ScenarioError& e) {
    omniexec::fuzz::refused(e);
  } catch (const omniexec::LoadError& e) {
    omniexec::fuzz::refused(e);
  } catch (const omniexec::ConfigError& e) {
    omniexec::fuzz::refused(e);
  } catch (const std::exception& e) {
    omniexec::fuzz::unexpected_exception(kHarness, e);
  } catch (...) {
    omniexec::fuzz::fail(kHarness, "an exception that is not a std::exception escaped");
  }
  return 0;
}
