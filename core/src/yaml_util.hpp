// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// Locations in YAML sources for error messages: file:line:column, or the
// --set override that put a value there. Non-real-time.
#pragma once

#include <yaml-cpp/yaml.h>

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace omniexec {

/// A bad scenario, vehicle file or command-line value. The message starts
/// with the location ("scenarios/x.yaml:14:7: tasks.controller.rate: ...").
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Locator {
 public:
  Locator() = default;
  /// `context`, when given, ends every message (e.g. "vehicle file chosen
  /// by scenarios/x.yaml:4:10 vehicle").
  explicit Locator(std::string file, std::string context = {})
      : file_(std::move(file)), context_(std::move(context)) {}
  /// "file:line:col" of node (1-based), or "--set key=value" when key (or a
  /// parent key) came from an override.
  std::string at(const YAML::Node& node, const std::string& key) const;
  /// Throw ScenarioError "<where>: <key>: <message>".
  [[noreturn]] void fail(const YAML::Node& node, const std::string& key,
                         const std::string& message) const;
  void add_override(const std::string& key, const std::string& text) { overrides_[key] = text; }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::string context_;
  std::map<std::string, std::string> overrides_;
};

/// The largest scenario, vehicle or sweep file read (bytes). yaml-cpp takes
/// about 80 times a file's size in memory; the shipped files are < 16 KiB.
inline constexpr std::size_t kMaxYamlFileBytes = 1 << 20;

/// Read and parse a YAML file (`what`: "scenario", "vehicle file", ...).
/// Refuses, with ScenarioError naming the file, anything but a regular file
/// (a FIFO, a device, a folder: never blocks), a file larger than
/// kMaxYamlFileBytes, and YAML syntax errors (file:line:column).
YAML::Node load_yaml_file(const std::string& path, const std::string& what);

/// Child key path: join("tasks", "pid") = "tasks.pid"; join("", "x") = "x".
std::string join_key(const std::string& parent, const std::string& child);

/// The text of a map key under `parent`. Refuses a key that is not a plain
/// scalar (a complex key such as `? [a, b]`, or a map as key), naming where.
std::string read_key(const Locator& loc, const YAML::Node& key, const std::string& parent);

/// Refuse keys of a map that are not in `allowed`, naming the key and the
/// allowed set.
void check_keys(const Locator& loc, const YAML::Node& map, const std::string& key,
                const std::vector<std::string>& allowed);

/// Typed reads with located errors.
double read_double(const Locator& loc, const YAML::Node& node, const std::string& key);
std::int64_t read_int(const Locator& loc, const YAML::Node& node, const std::string& key);
bool read_bool(const Locator& loc, const YAML::Node& node, const std::string& key);
std::string read_string(const Locator& loc, const YAML::Node& node, const std::string& key);
std::vector<double> read_doubles(const Locator& loc, const YAML::Node& node,
                                 const std::string& key);

/// Format a double for humans and JSON: shortest round-trip text.
std::string format_double(double v);

}  // namespace omniexec
