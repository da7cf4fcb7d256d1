// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// For the DDS tests: every process of one test program (the test and the
// omniexec / omniexec-monitor children, which inherit the environment) uses
// core/dds/loopback.xml (sends on lo only; its receive sockets are bound to
// 0.0.0.0 all the same, docs/dds.md) and discovers only the others of the
// same test process: a Cyclone discovery tag made of this process's id keeps
// concurrent runs of the same tests apart (ctest -j, other worktrees on a
// shared machine), even on the same domain id. Without it a reader counted
// another run's samples (dds_test: "state 29696/20001").
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <string>

#include "omniexec/paths.hpp"
#include "dds_bridge.hpp"

namespace omniexec::test {

inline void use_isolated_loopback() {
  const std::string uri = "file://" + default_dds_config() + ",<Discovery><Tag>omniexec-test-" +
                          std::to_string(::getpid()) + "</Tag></Discovery>";
  ::setenv("CYCLONEDDS_URI", uri.c_str(), 1);
}

}  // namespace omniexec::test
