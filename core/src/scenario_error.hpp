// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The error of bad input found while loading: a scenario, vehicle or sweep
// file, a --set override, a plugin or parameter the scenario names, the
// wiring. Non-real-time.
#pragma once

#include <stdexcept>

namespace omniexec {

/// A bad scenario, vehicle file or command-line value. The message starts
/// with the location ("scenarios/x.yaml:14:7: tasks.controller.rate: ...").
/// `omniexec run` and `check` exit with code 2 on it.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace omniexec
