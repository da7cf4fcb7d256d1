// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// `omniexec-omniquad envelope`: the wrench envelope of the tilt-rotor quadrotor through
// its real allocator plugin (docs/envelope.md).
#pragma once

#include <cstdint>
#include <string>

namespace omniexec::cli {

struct EnvelopeArgs {
  std::string vehicle;                 // VEHICLE.yaml
  std::string allocator = "omni_static";
  std::string params = "{}";           // allocator parameters, a YAML map
  std::string compare;                 // a second allocator, side by side ("" = none)
  std::string compare_params = "{}";
  int samples = 20000;                 // random commanded wrenches per set
  std::uint64_t seed = 1;
  std::string out;                     // "" = out/envelope
  bool no_plots = false;
};

/// Exit code 0 (written), 2 (bad vehicle file, allocator or arguments).
int envelope(const EnvelopeArgs& args);

}  // namespace omniexec::cli
