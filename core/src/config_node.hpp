// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// Configuration as plain data: a tree of scalars, lists and maps in which
// every node knows where it came from (file:line:column, or the --set
// override that put it there) and its key path ("tasks.controller.rate").
// The YAML reader (yaml_reader.hpp) builds it; everything after loading
// (scenario sections, parameter validation, the executive's messages) reads
// it, so yaml-cpp stays in the reader. Non-real-time.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "scenario_error.hpp"

namespace omniexec {

/// Where a value came from, for messages.
struct Source {
  std::string where;  ///< "file:line:col" (1-based), "--set key=value", or a file name
  std::string key;    ///< key path, e.g. "tasks.controller.params.kp" ("" for a document's root)
  std::string note;   ///< ends every message when set ("vehicle file chosen by ...")

  /// Throw ScenarioError "<where>: <key>: <message> (<note>)".
  [[noreturn]] void fail(const std::string& message) const;
  /// The same place, with a key below this one ("tasks" -> "tasks.x").
  Source child(std::string_view key) const;
};

/// A value of the configuration tree.
class ConfigNode {
 public:
  enum class Kind : std::uint8_t { kNull, kScalar, kList, kMap };
  struct Entry;

  Kind kind = Kind::kNull;
  std::string scalar;            ///< kScalar: the text as written
  std::vector<ConfigNode> items; ///< kList
  std::vector<Entry> entries;    ///< kMap, in file order, keys unique
  Source src;                    ///< where this value is

  /// Not null (a key given a value; `~`, `null` and absent keys are null).
  bool present() const noexcept { return kind != Kind::kNull; }
  bool is_scalar() const noexcept { return kind == Kind::kScalar; }
  bool is_list() const noexcept { return kind == Kind::kList; }
  bool is_map() const noexcept { return kind == Kind::kMap; }
  /// Items of a list, entries of a map, else 0.
  std::size_t size() const noexcept;
  /// The value of `key` in a map; a null node when absent (or not a map).
  const ConfigNode& operator[](std::string_view key) const noexcept;
  /// The entry of `key`, or nullptr.
  const Entry* find(std::string_view key) const noexcept;
  /// Throw ScenarioError at this value.
  [[noreturn]] void fail(const std::string& message) const { src.fail(message); }
  /// Throw ScenarioError at this map's key `key` (e.g. a missing key).
  [[noreturn]] void fail_at(std::string_view key, const std::string& message) const {
    src.child(key).fail(message);
  }
};

struct ConfigNode::Entry {
  std::string key;
  Source key_src;  ///< where the key itself is written
  ConfigNode value;
};

// Typed reads of a node: the message names the node's place and key.
double read_double(const ConfigNode& n);          ///< a number; .inf and -.inf allowed
std::int64_t read_int(const ConfigNode& n);       ///< an integer literal
bool read_bool(const ConfigNode& n);              ///< true/false (yes/no, on/off, True/False)
std::string read_string(const ConfigNode& n);     ///< a scalar's text
std::vector<double> read_doubles(const ConfigNode& n);  ///< a list of numbers
/// A number > 0.
double read_positive(const ConfigNode& n);
/// Refuse keys of a map that are not in `allowed`, naming the key and the
/// allowed set; refuse a node that is not a map.
void check_keys(const ConfigNode& map, std::initializer_list<std::string_view> allowed);

}  // namespace omniexec
