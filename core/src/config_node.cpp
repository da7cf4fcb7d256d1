// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "config_node.hpp"

#include <charconv>
#include <cmath>

#include "omniexec/format.hpp"

namespace omniexec {

void Source::fail(const std::string& message) const {
  throw ScenarioError(where + ": " + (key.empty() ? "" : key + ": ") + message +
                      (note.empty() ? "" : " (" + note + ")"));
}

Source Source::child(std::string_view k) const {
  return Source{where, key.empty() ? std::string(k) : key + "." + std::string(k), note};
}

std::size_t ConfigNode::size() const noexcept {
  return kind == Kind::kList ? items.size() : kind == Kind::kMap ? entries.size() : 0;
}

const ConfigNode::Entry* ConfigNode::find(std::string_view key) const noexcept {
  if (kind != Kind::kMap) return nullptr;
  for (const auto& e : entries) {
    if (e.key == key) return &e;
  }
  return nullptr;
}

const ConfigNode& ConfigNode::operator[](std::string_view key) const noexcept {
  static const ConfigNode kNull;
  const Entry* e = find(key);
  return e != nullptr ? e->value : kNull;
}

namespace {
bool parse_double(const std::string& text, double& out) {
  if (text == ".inf" || text == "inf" || text == "+.inf") {
    out = INFINITY;
    return true;
  }
  if (text == "-.inf" || text == "-inf") {
    out = -INFINITY;
    return true;
  }
  const char* b = text.data();
  const char* e = b + text.size();
  if (b != e && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, e, out);
  return ec == std::errc() && p == e && std::isfinite(out);
}
}  // namespace

double read_double(const ConfigNode& n) {
  if (!n.is_scalar()) n.fail("expected a number");
  double v = 0;
  if (!parse_double(n.scalar, v)) n.fail("expected a number, got '" + n.scalar + "'");
  return v;
}

double read_positive(const ConfigNode& n) {
  const double v = read_double(n);
  if (!(v > 0)) n.fail("must be > 0, got " + format_double(v));
  return v;
}

std::int64_t read_int(const ConfigNode& n) {
  if (!n.is_scalar()) n.fail("expected an integer");
  const std::string& s = n.scalar;
  std::int64_t v = 0;
  const char* b = s.data();
  const char* e = b + s.size();
  if (b != e && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, e, v);
  if (ec != std::errc() || p != e) n.fail("expected an integer, got '" + s + "'");
  return v;
}

bool read_bool(const ConfigNode& n) {
  if (n.is_scalar()) {
    const std::string& s = n.scalar;
    if (s == "true" || s == "True" || s == "yes" || s == "on") return true;
    if (s == "false" || s == "False" || s == "no" || s == "off") return false;
    n.fail("expected true or false, got '" + s + "'");
  }
  n.fail("expected true or false");
}

std::string read_string(const ConfigNode& n) {
  if (!n.is_scalar()) n.fail("expected a string");
  return n.scalar;
}

std::vector<double> read_doubles(const ConfigNode& n) {
  if (!n.is_list()) n.fail("expected a list of numbers, e.g. [1, 2, 3]");
  std::vector<double> out;
  out.reserve(n.items.size());
  for (const auto& item : n.items) out.push_back(read_double(item));
  return out;
}

void check_keys(const ConfigNode& map, std::initializer_list<std::string_view> allowed) {
  if (!map.is_map()) map.fail("expected a map");
  for (const auto& e : map.entries) {
    bool ok = false;
    for (const auto a : allowed) ok = ok || a == e.key;
    if (!ok) {
      std::string list;
      for (const auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      e.key_src.fail("unknown key (allowed: " + list + ")");
    }
  }
}

}  // namespace omniexec
