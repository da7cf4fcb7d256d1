// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// Reading YAML into plain configuration trees (config_node.hpp): the only
// place that uses yaml-cpp. Every node of the result knows its place
// (file:line:column, 1-based, or the --set override that put it there) and
// its key path. Non-real-time.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "config_node.hpp"

namespace omniexec {

/// The largest scenario, vehicle or sweep file read (bytes). yaml-cpp takes
/// about 80 times a file's size in memory; the shipped files are < 16 KiB.
inline constexpr std::size_t kMaxYamlFileBytes = 1 << 20;
/// The most nodes a document may expand to (aliases can multiply a small
/// file: "billion laughs"); far above any real scenario.
inline constexpr std::size_t kMaxConfigNodes = 1000000;

/// Read and parse a YAML file (`what`: "scenario", "vehicle file", ...).
/// Refuses, with ScenarioError naming the file, anything but a regular file
/// (a FIFO, a device, a folder: never blocks), a file larger than
/// kMaxYamlFileBytes, YAML syntax errors (file:line:column), keys that are
/// not plain scalars (complex keys `? [a, b]`), duplicate keys, and more
/// than kMaxConfigNodes nodes. `note` ends every later message about it.
ConfigNode load_config_file(const std::string& path, const std::string& what,
                            const std::string& note = {});

/// The text of a configuration file, with the checks of load_config_file()
/// on the file itself (regular, at most kMaxYamlFileBytes), for a tool that
/// parses the YAML itself.
std::string read_config_text(const std::string& path, const std::string& what);

/// The same for YAML text given inline (a harness's "{kp: [1, 2, 3]}");
/// places read "<origin>:line:col", key paths start at `root_key`
/// ("params" -> "params.kp").
ConfigNode parse_config_text(const std::string& text, const std::string& origin, const std::string& root_key = {});

/// A scenario file with `overrides` ("key.path=value", value parsed as YAML)
/// applied before it is read: a value an override gave (or a map it
/// created) is placed at "--set key.path=value".
ConfigNode load_config_with_overrides(const std::string& path, const std::string& what,
                                      const std::vector<std::string>& overrides);

}  // namespace omniexec
