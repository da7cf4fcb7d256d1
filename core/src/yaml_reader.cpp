// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "yaml_reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstring>
#include <map>

namespace omniexec {
namespace {

/// Places of a document's nodes: "file:line:col", or the --set override
/// that gave a key (or a parent key) its value.
class Locator {
 public:
  explicit Locator(std::string file) : file_(std::move(file)) {}
  void add_override(const std::string& key, const std::string& text) { overrides_[key] = text; }

  std::string at(const YAML::Node& node, const std::string& key) const {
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

 private:
  std::string file_;
  std::map<std::string, std::string> overrides_;
};

std::string join_key(const std::string& parent, const std::string& child) {
  return parent.empty() ? child : parent + "." + child;
}

struct Converter {
  const Locator& loc;
  std::string note;
  std::size_t nodes = 0;

  ConfigNode convert(const YAML::Node& n, const std::string& key) {
    ConfigNode out;
    out.src = Source{loc.at(n, key), key, note};
    if (++nodes > kMaxConfigNodes) {
      out.fail("the document expands to more than " + std::to_string(kMaxConfigNodes) +
               " values (aliases that repeat aliases?)");
    }
    if (!n.IsDefined() || n.IsNull()) return out;
    if (n.IsScalar()) {
      out.kind = ConfigNode::Kind::kScalar;
      out.scalar = n.Scalar();
    } else if (n.IsSequence()) {
      out.kind = ConfigNode::Kind::kList;
      out.items.reserve(n.size());
      for (std::size_t i = 0; i < n.size(); ++i) {
        out.items.push_back(convert(n[i], key + "[" + std::to_string(i) + "]"));
      }
    } else if (n.IsMap()) {
      out.kind = ConfigNode::Kind::kMap;
      for (const auto& kv : n) {
        if (!kv.first.IsScalar()) {
          Source{loc.at(kv.first, key), key, note}
              .fail(std::string("a key must be a plain name, not a ") +
                    (kv.first.IsSequence() ? "list" : kv.first.IsMap() ? "map" : "null") +
                    " (complex keys '? ...' are not used)");
        }
        const std::string k = kv.first.Scalar();
        const std::string child = join_key(key, k);
        const Source key_src{loc.at(kv.first, child), child, note};
        if (const ConfigNode::Entry* first = out.find(k)) {
          key_src.fail("duplicate key (first given at " + first->key_src.where + ")");
        }
        out.entries.push_back(ConfigNode::Entry{k, key_src, convert(kv.second, child)});
      }
    }
    return out;
  }
};

std::string read_regular_file(const std::string& path, const std::string& what) {
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw ScenarioError("cannot open " + what + " '" + path + "': " + std::strerror(errno));
  struct stat st {};
  std::string text;
  std::string why;
  if (::fstat(fd, &st) != 0) {
    why = std::strerror(errno);
  } else if (!S_ISREG(st.st_mode)) {
    why = S_ISDIR(st.st_mode) ? "it is a folder" : "it is not a regular file (a FIFO, socket or device)";
  } else if (static_cast<std::size_t>(st.st_size) > kMaxYamlFileBytes) {
    why = "it has " + std::to_string(st.st_size) + " bytes, more than the " + std::to_string(kMaxYamlFileBytes) +
          " bytes a " + what + " may have";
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
  return text;
}

YAML::Node parse(const std::string& text, const std::string& origin, const std::string& note) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(origin + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                        ": YAML syntax error: " + e.msg + (note.empty() ? "" : " (" + note + ")"));
  }
}

// Apply "a.b.c=value": walk maps, creating missing keys.
void apply_override(YAML::Node& root, const std::string& text, Locator& loc) {
  auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ScenarioError("--set " + text + ": expected key=value, e.g. plant.params.mass=2");
  }
  const std::string key = text.substr(0, eq);
  const std::string value = text.substr(eq + 1);
  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw ScenarioError("--set " + text + ": value is not valid YAML: " + e.msg);
  }
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    auto dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  for (const auto& p : parts) {
    if (p.empty()) throw ScenarioError("--set " + text + ": empty key component in '" + key + "'");
  }
  // Walk (and create) the parent maps. Node::reset rebinds a handle;
  // assignment would overwrite the node it refers to.
  YAML::Node cur;
  cur.reset(root);
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = cur[parts[i]];
    // Shorthands "plant: name" and "tasks: {x: name}" become {plugin: name}
    // so plant.params.k=v and tasks.x.rate=v work.
    const bool plugin_node = (i == 0 && parts[0] == "plant") || (i == 1 && parts[0] == "tasks");
    if (plugin_node && next.IsDefined() && next.IsScalar()) {
      YAML::Node m(YAML::NodeType::Map);
      m["plugin"] = next.Scalar();
      cur[parts[i]] = m;
      next.reset(cur[parts[i]]);
    }
    if (!next.IsDefined() || next.IsNull()) {
      cur[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next.reset(cur[parts[i]]);
    } else if (!next.IsMap()) {
      throw ScenarioError("--set " + text + ": '" + parts[i] + "' is not a map");
    }
    cur.reset(next);
  }
  cur[parts.back()] = parsed;
  loc.add_override(key, text);
}

}  // namespace

std::string read_config_text(const std::string& path, const std::string& what) {
  return read_regular_file(path, what);
}

ConfigNode load_config_file(const std::string& path, const std::string& what, const std::string& note) {
  std::string text;
  try {
    text = read_regular_file(path, what);
  } catch (const ScenarioError& e) {
    if (note.empty()) throw;
    throw ScenarioError(std::string(e.what()) + " (" + note + ")");
  }
  const YAML::Node root = parse(text, path, note);
  const Locator loc(path);
  return Converter{loc, note}.convert(root, "");
}

ConfigNode parse_config_text(const std::string& text, const std::string& origin, const std::string& root_key) {
  const YAML::Node root = parse(text, origin, "");
  const Locator loc(origin);
  return Converter{loc, ""}.convert(root, root_key);
}

ConfigNode load_config_with_overrides(const std::string& path, const std::string& what,
                                      const std::vector<std::string>& overrides) {
  YAML::Node root = parse(read_regular_file(path, what), path, "");
  if (!root.IsMap()) throw ScenarioError(path + ": a " + what + " is a YAML map (name, duration, plant, tasks, ...)");
  Locator loc(path);
  for (const auto& o : overrides) apply_override(root, o, loc);
  return Converter{loc, ""}.convert(root, "");
}

}  // namespace omniexec
