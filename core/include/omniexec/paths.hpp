// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Where this omniexec keeps its data, found at run time beside the
// libomniexec in use, so that the build tree and any install tree (moved or
// not) work the same, whatever the working folder: <lib>/../share/omniexec.
// The build tree mirrors the install tree ($B/share/omniexec holds the same
// files as <prefix>/share/omniexec). Non-real-time.
#pragma once

#include <string>

namespace omniexec {

/// <prefix>/share/omniexec of the libomniexec in use, "" when it is missing.
std::string data_dir();
/// The shipped Cyclone DDS configuration, data_dir()/dds/loopback.xml (loopback
/// only, no multicast; core/dds/README.md), "" when it is not there. For a
/// plugin or tool that creates its own DDS participant (omniexec/dds_domain.hpp).
std::string default_dds_config();

}  // namespace omniexec
