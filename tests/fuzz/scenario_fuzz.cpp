// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Fuzz harness "scenario": the scenario loader and the executive's
// validation, without running, exactly as `omniexec check` does them:
// load_scenario() with the input as the scenario file (written to a
// temporary file, beside a copy of scenarios/vehicles/ so that the shipped
// scenarios' `vehicle: vehicles/omniquad.yaml` resolves), then the Executive
// constructor (plugins loaded, parameters validated against the vehicle file,
// signals wired, tasks ordered, plugins configured, expressions compiled),
// its read-only reports, and with Cyclone DDS the dds: section's checks
// (dds_check(), on the loopback-only configuration). Never start() or run().
//
// Input lines "#set key=value" are also passed as --set overrides, in order
// (YAML reads them as comments).
//
// A refusal is fine: ScenarioError, LoadError or ConfigError. Any other
// exception, a crash, a leak, undefined behaviour or a hang is a bug.
//
// Plugins: the real ones of this build (OMNIEXEC_FUZZ_PLUGIN_DIR, copied
// there by tests/fuzz/CMakeLists.txt), all but the two drivers whose
// configure() does I/O (serial_joystick opens a device, dds_joystick joins a
// DDS domain): those are refused as not found.

#include <array>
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
#if defined(OMNIEXEC_FUZZ_WITH_DDS)
#include <dds/dds.h>

#include "dds_bridge.hpp"
#include "omniexec/dds_domain.hpp"
#include "omniexec/paths.hpp"
#endif

namespace {

namespace fs = std::filesystem;
using omniexec::fuzz::PendingBug;

constexpr const char* kHarness = "scenario";

// Exceptions of bugs that are being fixed elsewhere (docs/fuzzing.md,
// "Pending"): none now. An entry {type, part of what(), input} lets a
// matching exception pass unless OMNIEXEC_FUZZ_STRICT=1; its input goes to
// tests/fuzz/regressions/scenario/ and PENDING there.
constexpr std::array<PendingBug, 0> kPending{};

struct Setup {
  fs::path dir;
  fs::path scenario;
  omniexec::PluginLoader* loader = nullptr;
};

const Setup& setup() {
  static const Setup s = [] {
    Setup out;
    // The layout of the repository's scenarios/: the shipped scenarios name
    // vehicles/omniquad.yaml, the tests' ../scenarios/vehicles/omniquad.yaml.
    out.dir = omniexec::fuzz::temp_dir(kHarness) / "scenarios";
    out.scenario = out.dir / "scenario.yaml";
    fs::create_directories(out.dir / "vehicles");
    fs::copy_file(fs::path(OMNIEXEC_SOURCE_DIR) / "scenarios/vehicles/omniquad.yaml",
                  out.dir / "vehicles/omniquad.yaml", fs::copy_options::overwrite_existing);
    // One loader for the whole run (as one `omniexec check` has): plugins
    // stay loaded, as the loader caches them.
    out.loader = new omniexec::PluginLoader(std::vector<std::string>{OMNIEXEC_FUZZ_PLUGIN_DIR});
#if defined(OMNIEXEC_FUZZ_WITH_DDS)
    // DDS domain 0 up once, on the shipped loopback-only configuration:
    // dds_check() then creates no participant for it (it does for another
    // domain, and refuses another configuration on this one).
    unsetenv("CYCLONEDDS_URI");
    const auto sel = omniexec::dds_domain::select(0, "", "file://" + omniexec::default_dds_config());
    if (dds_create_participant(0, nullptr, nullptr) < 0) omniexec::fuzz::fail(kHarness, "no DDS participant");
    omniexec::dds_domain::record(0, sel);
#endif
    return out;
  }();
  return s;
}

std::vector<std::string> overrides_of(std::string_view text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(start, end - start);
    if (line.starts_with("#set ")) out.emplace_back(line.substr(5));
    start = end + 1;
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const Setup& s = setup();
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  omniexec::fuzz::write_file(kHarness, s.scenario, text);
  try {
    omniexec::Scenario scenario = omniexec::load_scenario(s.scenario.string(), overrides_of(text));
    omniexec::Executive exec(std::move(scenario), *s.loader);
    (void)exec.swap_refusals();
    (void)exec.describe_wiring();
    (void)exec.log_columns();
    (void)exec.task_order();
#if defined(OMNIEXEC_FUZZ_WITH_DDS)
    // The dds: section's checks, as `omniexec check` makes them.
    if (exec.scenario().dds.enabled) (void)omniexec::dds_check(exec, exec.scenario().dds, exec.scenario().file);
#endif
  } catch (const omniexec::ScenarioError& e) {
    omniexec::fuzz::refused(e);
  } catch (const omniexec::LoadError& e) {
    omniexec::fuzz::refused(e);
  } catch (const omniexec::ConfigError& e) {
    omniexec::fuzz::refused(e);
  } catch (const std::exception& e) {
    if (!omniexec::fuzz::pending(kPending, e)) omniexec::fuzz::unexpected_exception(kHarness, e);
  } catch (...) {
    omniexec::fuzz::fail(kHarness, "an exception that is not a std::exception escaped");
  }
  return 0;
}
