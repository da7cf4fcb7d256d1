// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "yaml_util.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>

namespace omniexec {

YAML::Node load_yaml_file(const std::string& path, const std::string& what) {
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    throw ScenarioError("cannot open " + what + " '" + path + "': " + std::strerror(errno));
  }
  struct stat st {};
  std::string text;
  std::string why;
  if (::fstat(fd, &st) != 0) {
    why = std::strerror(errno);
  } else if (!S_ISREG(st.st_mode)) {
    why = S_ISDIR(st.st_mode) ? "it is a folder" : "it is not a regular file (a FIFO, socket or device)";
  } else if (static_cast<std::size_t>(st.st_size) > kMaxYamlFileBytes) {
    why = "it has " + std::to_string(st.st_size) + " bytes, more than the " +
          std::to_string(kMaxYamlFileBytes) + " bytes a " + what + " may have";
  } else {
    text.resize(static_cast<std::size_t>(st.st_size) + 1);
    std::size_t got = 0;
    while (got < text.size()) {
      const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        why = std::strerror(errno);
        break;
      }
      if (n == 0) break;
      got += static_cast<std::size_t>(n);
    }
    if (why.empty() && got > kMaxYamlFileBytes) why = "it grew past the size limit while being read";
    text.resize(got);
  }
  ::close(fd);
  if (!why.empty()) throw ScenarioError("cannot read " + what + " '" + path + "': " + why);
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(path + ":" + std::to_string(e.mark.line + 1) + ":" +
                        std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  }
}

std::string Locator::at(const YAML::Node& node, const std::string& key) const {
  // The longest override key that is key itself or a parent of it.
  std::string best;
  for (const auto& [k, text] : overrides_) {
    if (key == k || (key.size() > k.size() && key.compare(0, k.size(), k) == 0 &&
                     (key[k.size()] == '.' || key[k.size()] == '['))) {
      if (k.size() >= best.size()) best = k;
    }
  }
  if (!best.empty()) return "--set " + overrides_.at(best);
  const YAML::Mark m = node.IsDefined() ? node.Mark() : YAML::Mark::null_mark();
  if (m.is_null()) {
    // A map that an override created has no place in the file: name the
    // override that made it.
    for (const auto& [k, text] : overrides_) {
      if (!key.empty() && k.size() > key.size() && k.compare(0, key.size(), key) == 0 && k[key.size()] == '.') {
        return "--set " + text;
      }
    }
    return file_;
  }
  return file_ + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

void Locator::fail(const YAML::Node& node, const std::string& key,
                   const std::string& message) const {
  throw ScenarioError(at(node, key) + ": " + (key.empty() ? "" : key + ": ") + message +
                      (context_.empty() ? "" : " (" + context_ + ")"));
}

std::string join_key(const std::string& parent, const std::string& child) {
  return parent.empty() ? child : parent + "." + child;
}

std::string read_key(const Locator& loc, const YAML::Node& key, const std::string& parent) {
  if (!key.IsScalar()) {
    loc.fail(key, parent,
             std::string("a key must be a plain name, not a ") +
                 (key.IsSequence() ? "list" : key.IsMap() ? "map" : "null") + " (complex keys '? ...' are not used)");
  }
  return key.Scalar();
}

void check_keys(const Locator& loc, const YAML::Node& map, const std::string& key,
                const std::vector<std::string>& allowed) {
  if (!map.IsMap()) loc.fail(map, key, "expected a map");
  for (const auto& kv : map) {
    const std::string k = read_key(loc, kv.first, key);
    bool ok = false;
    for (const auto& a : allowed) ok = ok || a == k;
    if (!ok) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      loc.fail(kv.first, join_key(key, k), "unknown key (allowed: " + list + ")");
    }
  }
}

namespace {
bool parse_double(const std::string& text, double& out) {
  if (text == ".inf" || text == "inf" || text == "+.inf") { out = INFINITY; return true; }
  if (text == "-.inf" || text == "-inf") { out = -INFINITY; return true; }
  const char* b = text.data();
  const char* e = b + text.size();
  if (b != e && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, e, out);
  return ec == std::errc() && p == e && std::isfinite(out);
}
}  // namespace

double read_double(const Locator& loc, const YAML::Node& node, const std::string& key) {
  if (!node.IsScalar()) loc.fail(node, key, "expected a number");
  double v = 0;
  if (!parse_double(node.Scalar(), v)) {
    loc.fail(node, key, "expected a number, got '" + node.Scalar() + "'");
  }
  return v;
}

std::int64_t read_int(const Locator& loc, const YAML::Node& node, const std::string& key) {
  if (!node.IsScalar()) loc.fail(node, key, "expected an integer");
  const std::string& s = node.Scalar();
  std::int64_t v = 0;
  const char* b = s.data();
  const char* e = b + s.size();
  if (b != e && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, e, v);
  if (ec != std::errc() || p != e) loc.fail(node, key, "expected an integer, got '" + s + "'");
  return v;
}

bool read_bool(const Locator& loc, const YAML::Node& node, const std::string& key) {
  if (node.IsScalar()) {
    const std::string& s = node.Scalar();
    if (s == "true" || s == "True" || s == "yes" || s == "on") return true;
    if (s == "false" || s == "False" || s == "no" || s == "off") return false;
    loc.fail(node, key, "expected true or false, got '" + s + "'");
  }
  loc.fail(node, key, "expected true or false");
}

std::string read_string(const Locator& loc, const YAML::Node& node, const std::string& key) {
  if (!node.IsScalar()) loc.fail(node, key, "expected a string");
  return node.Scalar();
}

std::vector<double> read_doubles(const Locator& loc, const YAML::Node& node,
                                 const std::string& key) {
  if (!node.IsSequence()) loc.fail(node, key, "expected a list of numbers, e.g. [1, 2, 3]");
  std::vector<double> out;
  for (std::size_t i = 0; i < node.size(); ++i) {
    out.push_back(read_double(loc, node[i], key + "[" + std::to_string(i) + "]"));
  }
  return out;
}

std::string format_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, p);
}

}  // namespace omniexec
