// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// For plugins and tools that create Cyclone DDS participants inside an
// omniexec process (the DDS bridge, the dds_joystick task): Cyclone reads
// its configuration (CYCLONEDDS_URI) once per domain and process, when the
// domain's first participant is created; later participants on that domain
// share it, whatever CYCLONEDDS_URI then says. So each omniexec component
// records the URI it brought a domain up with, and a later one that wants
// another URI for the same domain can refuse instead of running with a
// configuration it was not given.
//
// The record lives in the process environment (OMNIEXEC_DDS_URI_<domain>),
// the one store every library of the process shares without linking to each
// other. Configure side only (not thread-safe against concurrent setenv).
// Header-only; needs <dds/dds.h> (Cyclone DDS 0.10).
#pragma once

#include <dds/dds.h>

#include <cstdlib>
#include <string>

namespace omniexec::dds_domain {

inline std::string record_name(long domain) { return "OMNIEXEC_DDS_URI_" + std::to_string(domain); }

/// The CYCLONEDDS_URI that `domain` runs with in this process: "" when it
/// has no participant here, or when it was brought up by code that did not
/// record it (then nothing can be checked).
inline std::string uri_in_force(long domain) {
  if (dds_lookup_participant(static_cast<dds_domainid_t>(domain), nullptr, 0) <= 0) return {};
  const char* u = std::getenv(record_name(domain).c_str());
  return u != nullptr ? std::string(u) : std::string();
}

/// After creating a participant on `domain` with CYCLONEDDS_URI = `uri`:
/// record it, unless the domain already ran (its first URI stays in force).
inline void record(long domain, const std::string& uri, bool domain_was_running) {
  if (!domain_was_running) setenv(record_name(domain).c_str(), uri.c_str(), 1);
}

/// Whether `domain` has a participant in this process (call before creating one).
inline bool running(long domain) {
  return dds_lookup_participant(static_cast<dds_domainid_t>(domain), nullptr, 0) > 0;
}

}  // namespace omniexec::dds_domain
