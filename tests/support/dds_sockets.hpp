// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// For the DDS tests: the sockets a process holds, read from /proc (its fd
// links and its network namespace's /proc/<pid>/net/{udp,udp6,tcp,tcp6}),
// and the one assertion of what docs/dds.md ("What is bound, what is
// reachable") says Cyclone DDS 0.10 binds with core/dds/loopback.xml.
#pragma once

#include <dirent.h>
#include <gtest/gtest.h>
#include <sys/types.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace omniexec::test {

struct BoundSocket {
  std::string proto;    ///< "udp", "udp6", "tcp", "tcp6"
  std::string address;  ///< "0.0.0.0", "127.0.0.1", or the IPv6 address in /proc's hex
  int port = 0;
};

inline std::string describe(const std::vector<BoundSocket>& v) {
  std::string s;
  for (const auto& b : v) s += (s.empty() ? "" : ", ") + b.proto + " " + b.address + ":" + std::to_string(b.port);
  return s.empty() ? "none" : s;
}

/// The sockets of process `pid` (inodes of its fds, looked up in its
/// namespace's /proc tables).
inline std::vector<BoundSocket> sockets_of(pid_t pid) {
  std::set<std::string> inodes;
  const std::string fd_dir = "/proc/" + std::to_string(pid) + "/fd";
  if (DIR* d = opendir(fd_dir.c_str())) {
    while (dirent* e = readdir(d)) {
      char target[256] = {};
      const std::string link = fd_dir + "/" + e->d_name;
      const ssize_t n = readlink(link.c_str(), target, sizeof target - 1);
      if (n <= 0) continue;
      const std::string t(target, static_cast<std::size_t>(n));
      if (t.rfind("socket:[", 0) == 0) inodes.insert(t.substr(8, t.size() - 9));
    }
    closedir(d);
  }
  std::vector<BoundSocket> out;
  for (const char* proto : {"udp", "udp6", "tcp", "tcp6"}) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/net/" + proto);
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      std::istringstream s(line);
      std::string sl, local, remote, st, txrx, trtm, retr, uid, timeout, inode;
      s >> sl >> local >> remote >> st >> txrx >> trtm >> retr >> uid >> timeout >> inode;
      if (!inodes.count(inode)) continue;
      const auto colon = local.find(':');
      BoundSocket b;
      b.proto = proto;
      b.port = static_cast<int>(std::strtol(local.substr(colon + 1).c_str(), nullptr, 16));
      const std::string hex = local.substr(0, colon);
      if (hex.size() == 8) {  // IPv4, the 32-bit address as the host (little-endian) prints it
        const unsigned long a = std::strtoul(hex.c_str(), nullptr, 16);
        b.address = std::to_string(a & 0xff) + "." + std::to_string((a >> 8) & 0xff) + "." +
                    std::to_string((a >> 16) & 0xff) + "." + std::to_string((a >> 24) & 0xff);
      } else {
        b.address = hex;
      }
      out.push_back(b);
    }
  }
  return out;
}

/// Waits (bounded) until `pid` holds at least `n` UDP sockets; returns all its sockets.
inline std::vector<BoundSocket> wait_for_udp_sockets(pid_t pid, std::size_t n, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  std::vector<BoundSocket> v;
  while (std::chrono::steady_clock::now() < end) {
    v = sockets_of(pid);
    std::size_t udp = 0;
    for (const auto& b : v) udp += b.proto == "udp" ? 1 : 0;
    if (udp >= n) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return v;
}

/// What docs/dds.md says a process with the shipped loopback.xml holds on
/// DDS domain `domain` (Cyclone DDS 0.10): exactly three UDP sockets, the
/// discovery and data receive sockets bound to 0.0.0.0 at 7410 + 250 d + 2 i
/// and the next port (participant index i in [0, 9], MaxAutoParticipantIndex),
/// the transmit socket bound to 127.0.0.1 at a port of the kernel's; no
/// IPv6, no TCP.
inline void expect_loopback_binding(pid_t pid, int domain, const std::string& what) {
  const auto v = wait_for_udp_sockets(pid, 3, 20.0);
  std::vector<BoundSocket> any, lo, other;
  for (const auto& b : v) {
    if (b.proto == "udp" && b.address == "0.0.0.0") any.push_back(b);
    else if (b.proto == "udp" && b.address == "127.0.0.1") lo.push_back(b);
    else other.push_back(b);
  }
  const std::string all = what + " holds: " + describe(v);
  EXPECT_TRUE(other.empty()) << all;
  ASSERT_EQ(any.size(), 2u) << all;
  ASSERT_EQ(lo.size(), 1u) << all;
  const int lo_port = std::min(any[0].port, any[1].port), hi_port = std::max(any[0].port, any[1].port);
  const int base = 7410 + 250 * domain;
  EXPECT_EQ(hi_port, lo_port + 1) << all;
  EXPECT_EQ((lo_port - base) % 2, 0) << all;
  EXPECT_GE(lo_port, base) << all;
  EXPECT_LE(lo_port, base + 2 * 9) << all;
  EXPECT_TRUE(lo[0].port < base || lo[0].port > base + 2 * 9 + 1) << all;  // the kernel's, not a DDS port
}

}  // namespace omniexec::test
