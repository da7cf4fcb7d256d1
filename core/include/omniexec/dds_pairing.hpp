// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Pairing a joystick with one executive over Cyclone DDS (docs/dds.md,
// "One joystick, one executive"), for the DDS bridge, the dds_joystick task
// and omniexec-joystick, which all include it:
//
// - The vehicle id names a vehicle on a DDS domain, as a MAVLink system id
//   or a ROS 2 namespace does: every omniexec topic of that vehicle lives
//   under `omniexec/<id>/` (`omniexec/<id>/joystick/sticks`,
//   `omniexec/<id>/joystick/feedback`, `omniexec/<id>/events`,
//   `omniexec/<id>/state`, ...). A joystick and an executive talk only when
//   their ids are the same. The default id "" keeps the plain names
//   (`omniexec/joystick/sticks`, `omniexec/state`).
// - Who is who: every pairing endpoint (the task's sticks reader and
//   feedback writer, the joystick's sticks writer and feedback reader)
//   carries an identity in its DDS USER_DATA, "omniexec-pairing role=<r>
//   vehicle=<id> since=<ns> pid=<pid> host=<host>", which the others read
//   from discovery (dds_get_matched_*_data).
// - Which executive flies: on one vehicle id, the executive that started
//   first (the smallest `since`, then host, then pid: every party computes
//   the same from what it sees) owns the joystick; another one holds in
//   failsafe while the owner is there and takes over when it is gone.
//
// Header-only; needs <dds/dds.h> (Cyclone DDS 0.10). Non-real-time code only
// (strings, allocation).
#pragma once

#include <dds/dds.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <tuple>

namespace omniexec::dds_pairing {

/// The rule, for messages.
inline constexpr const char* kVehicleIdRule =
    "1 to 32 letters, digits or '_' (not 'joystick'), or empty for the default topic names";

/// "" (the default: no vehicle id) or 1..32 of [A-Za-z0-9_], not "joystick"
/// (`omniexec/joystick/...` are the default id's joystick topics).
inline bool valid_vehicle_id(const std::string& id) {
  if (id.empty()) return true;
  if (id.size() > 32 || id == "joystick") return false;
  for (char c : id) {
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return true;
}

/// "omniexec/" or "omniexec/<id>/": the root of a vehicle's topic names.
inline std::string topic_root(const std::string& vehicle_id) {
  return vehicle_id.empty() ? std::string("omniexec/") : "omniexec/" + vehicle_id + "/";
}
inline std::string sticks_topic(const std::string& vehicle_id) { return topic_root(vehicle_id) + "joystick/sticks"; }
inline std::string feedback_topic(const std::string& vehicle_id) {
  return topic_root(vehicle_id) + "joystick/feedback";
}
inline std::string events_topic(const std::string& vehicle_id) { return topic_root(vehicle_id) + "events"; }

/// "vehicle id 'uav1'" or "the default vehicle id", for messages.
inline std::string vehicle_text(const std::string& vehicle_id) {
  return vehicle_id.empty() ? std::string("the default vehicle id") : "vehicle id '" + vehicle_id + "'";
}

// --- The vehicle id a dds_joystick task of this process runs on a domain ---
// (as omniexec/dds_domain.hpp records the Cyclone configuration): the bridge
// of the same run checks its dds.vehicle_id against it, or follows it.
inline std::string record_name(long domain) { return "OMNIEXEC_DDS_VEHICLE_" + std::to_string(domain); }
inline void record_vehicle(long domain, const std::string& vehicle_id) {
  setenv(record_name(domain).c_str(), vehicle_id.c_str(), 1);
}
/// False when no task recorded one.
inline bool recorded_vehicle(long domain, std::string& vehicle_id) {
  const char* v = std::getenv(record_name(domain).c_str());
  if (v == nullptr) return false;
  vehicle_id = v;
  return true;
}

// --- Identities ---
inline constexpr const char* kRoleExecutive = "dds_joystick";
inline constexpr const char* kRoleJoystick = "omniexec-joystick";

struct Peer {
  std::string role;     ///< kRoleExecutive or kRoleJoystick
  std::string vehicle;  ///< its vehicle id
  std::int64_t since_ns = 0;  ///< CLOCK_REALTIME when it came up, ns
  long pid = 0;
  std::string host;
};

inline std::int64_t realtime_now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

/// This process as `role` on `vehicle_id`, up since `since_ns`.
inline Peer self(const char* role, const std::string& vehicle_id, std::int64_t since_ns) {
  Peer p;
  p.role = role;
  p.vehicle = vehicle_id;
  p.since_ns = since_ns;
  p.pid = static_cast<long>(::getpid());
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  p.host = host[0] != '\0' ? host : "?";
  return p;
}

/// The USER_DATA text of `p`.
inline std::string identity(const Peer& p) {
  return "omniexec-pairing role=" + p.role + " vehicle=" + p.vehicle + " since=" + std::to_string(p.since_ns) +
         " pid=" + std::to_string(p.pid) + " host=" + p.host;
}

/// Parses identity(); false for anything else (a foreign endpoint).
inline bool parse_identity(const void* data, std::size_t n, Peer& p) {
  const std::string s(static_cast<const char*>(data), n);
  const std::string head = "omniexec-pairing ";
  if (s.compare(0, head.size(), head) != 0) return false;
  Peer q;
  bool since = false, pid = false;
  std::size_t at = head.size();
  while (at < s.size()) {
    std::size_t end = s.find(' ', at);
    if (end == std::string::npos) end = s.size();
    const std::string tok = s.substr(at, end - at);
    at = end + 1;
    const std::size_t eq = tok.find('=');
    if (eq == std::string::npos) continue;
    const std::string k = tok.substr(0, eq), v = tok.substr(eq + 1);
    char* rest = nullptr;
    if (k == "role") q.role = v;
    else if (k == "vehicle") q.vehicle = v;
    else if (k == "host") q.host = v;
    else if (k == "since") {
      q.since_ns = std::strtoll(v.c_str(), &rest, 10);
      since = rest != nullptr && *rest == '\0' && !v.empty();
    } else if (k == "pid") {
      q.pid = std::strtol(v.c_str(), &rest, 10);
      pid = rest != nullptr && *rest == '\0' && !v.empty();
    }
  }
  if (q.role.empty() || !since || !pid) return false;
  p = q;
  return true;
}

/// Owner order: the earlier one wins (then host, then pid, so that every
/// party decides the same).
inline bool earlier(const Peer& a, const Peer& b) {
  return std::tie(a.since_ns, a.host, a.pid) < std::tie(b.since_ns, b.host, b.pid);
}

/// "pid 4242 on host vm" (and its start relative to `ref`, when given).
inline std::string describe(const Peer& p) { return "pid " + std::to_string(p.pid) + " on host " + p.host; }

/// Puts `p`'s identity in `qos`'s USER_DATA.
inline void set_identity(dds_qos_t* qos, const Peer& p) {
  const std::string id = identity(p);
  dds_qset_userdata(qos, id.data(), id.size());
}

/// The identity and participant of a reader's matched writer (`reader`'s
/// publication `handle`), or of a writer's matched reader (`subscription` =
/// true); false when it has none (a foreign endpoint) or is gone.
inline bool matched_peer(dds_entity_t entity, dds_instance_handle_t handle, bool subscription, Peer& p,
                         dds_guid_t* participant = nullptr) {
  dds_builtintopic_endpoint_t* e = subscription ? dds_get_matched_subscription_data(entity, handle)
                                                : dds_get_matched_publication_data(entity, handle);
  if (e == nullptr) return false;
  bool ok = false;
  void* ud = nullptr;
  std::size_t n = 0;
  if (e->qos != nullptr && dds_qget_userdata(e->qos, &ud, &n) && ud != nullptr) {
    ok = parse_identity(ud, n, p);
    dds_free(ud);
  }
  if (ok && participant != nullptr) std::memcpy(participant, &e->participant_key, sizeof *participant);
  dds_builtintopic_free_endpoint(e);
  return ok;
}

inline bool same_guid(const dds_guid_t& a, const dds_guid_t& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace omniexec::dds_pairing
