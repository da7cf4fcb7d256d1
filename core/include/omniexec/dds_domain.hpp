// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// For plugins and tools that create Cyclone DDS participants inside an
// omniexec process (the DDS bridge, the dds_joystick task): Cyclone reads
// its configuration (CYCLONEDDS_URI) once per domain and process, when the
// domain's first participant is created; later participants on that domain
// share it, whatever CYCLONEDDS_URI then says. So each omniexec component
// records the URI it brought a domain up with, and a later one that wants
// another URI for the same domain can refuse instead of running with a
// configuration it was not given: select() before the participant,
// record() after it.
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

/// What select() chose.
struct Selection {
  std::string uri;        ///< the CYCLONEDDS_URI the participant will run with ("": nothing to run with)
  std::string conflict;   ///< non-empty: `wanted` cannot apply, the domain runs with this URI (uri is "")
  bool was_running = false;  ///< the domain had a participant in this process already
};

/// Before creating a participant on `domain`, choose its configuration:
/// `wanted` (the component's own file, as "file://<absolute path>", or "")
/// > the URI the domain already runs with in this process (when an omniexec
/// component recorded it) > the user's CYCLONEDDS_URI > `fallback` (the
/// shipped loopback.xml as a URI, or "" when it is not installed). Sets
/// CYCLONEDDS_URI when it chooses `wanted` or `fallback`. A `wanted` that
/// differs from the URI in force is a conflict: nothing is set, and the
/// caller refuses with its own error naming both.
inline Selection select(long domain, const std::string& wanted, const std::string& fallback) {
  Selection s;
  s.was_running = dds_lookup_participant(static_cast<dds_domainid_t>(domain), nullptr, 0) > 0;
  const char* rec = s.was_running ? std::getenv(record_name(domain).c_str()) : nullptr;
  const std::string in_force = rec != nullptr ? rec : "";
  if (!wanted.empty()) {
    if (!in_force.empty() && in_force != wanted) {
      s.conflict = in_force;
      return s;
    }
    s.uri = wanted;
  } else if (!in_force.empty()) {
    return s.uri = in_force, s;
  } else if (const char* env = std::getenv("CYCLONEDDS_URI"); env != nullptr && *env != '\0') {
    return s.uri = env, s;
  } else {
    s.uri = fallback;
  }
  if (!s.uri.empty()) setenv("CYCLONEDDS_URI", s.uri.c_str(), 1);
  return s;
}

/// After creating the participant with `s.uri`: record it as the domain's,
/// unless the domain already ran (its first URI stays in force).
inline void record(long domain, const Selection& s) {
  if (!s.was_running) setenv(record_name(domain).c_str(), s.uri.c_str(), 1);
}

}  // namespace omniexec::dds_domain
