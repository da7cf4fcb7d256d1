// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "params.hpp"

#include <algorithm>
#include <cmath>

#include "omniexec/format.hpp"

namespace omniexec {

const ParamValue* ParamSet::find(std::string_view name) const {
  auto it = values_.find(name);
  return it == values_.end() ? nullptr : &it->second;
}

const ParamValue& ParamSet::get(std::string_view name, ParamType type) const {
  const ParamValue* v = find(name);
  if (v == nullptr) {
    throw ConfigError("parameter '" + std::string(name) + "' was not declared by the plugin");
  }
  if (v->type != type) {
    throw ConfigError("parameter '" + std::string(name) + "' is declared " + to_string(v->type) +
                      ", read as " + to_string(type));
  }
  return *v;
}

double ParamSet::get_double(std::string_view name) const {
  return get(name, ParamType::Double).numbers.at(0);
}
std::int64_t ParamSet::get_int(std::string_view name) const {
  return static_cast<std::int64_t>(get(name, ParamType::Int).numbers.at(0));
}
bool ParamSet::get_bool(std::string_view name) const {
  return get(name, ParamType::Bool).numbers.at(0) != 0.0;
}
const std::string& ParamSet::get_string(std::string_view name) const {
  return get(name, ParamType::String).text;
}
std::span<const double> ParamSet::get_array(std::string_view name) const {
  return get(name, ParamType::DoubleArray).numbers;
}
std::size_t ParamSet::get_choice(std::string_view name) const {
  const ParamValue& v = get(name, ParamType::String);
  if (v.spec != nullptr) {
    for (std::size_t i = 0; i < v.spec->choices.size(); ++i) {
      if (v.spec->choices[i] == v.text) return i;
    }
  }
  throw ConfigError("parameter '" + std::string(name) + "' was not declared with one_of(...)");
}

std::string ParamSet::where(std::string_view name) const {
  const ParamValue* v = find(name);
  return v ? v->where : std::string("(undeclared)");
}

std::string range_text(const ParamSpec& spec) {
  return (spec.min_exclusive ? "(" : "[") + format_double(spec.min) + ", " + format_double(spec.max) + "]" +
         (spec.finite && (std::isinf(spec.min) || std::isinf(spec.max)) ? ", finite" : "");
}

namespace {
// The reason `v` breaks the declared range, or "".
std::string range_problem(const ParamSpec& spec, double v) {
  const bool below = spec.min_exclusive ? !(v > spec.min) : !(v >= spec.min);
  if (below || !(v <= spec.max) || (spec.finite && !std::isfinite(v))) {
    return format_double(v) + " is outside " + range_text(spec);
  }
  return "";
}
}  // namespace

namespace {

// The value at a dotted key path ("rotor.k_f") of the vehicle file, or nullptr.
const ConfigNode* find_vehicle_key(const ConfigNode& root, const std::string& dotted) {
  const ConfigNode* cur = &root;
  std::size_t start = 0;
  while (start <= dotted.size()) {
    std::size_t end = dotted.find('.', start);
    if (end == std::string::npos) end = dotted.size();
    const ConfigNode::Entry* e = cur->find(std::string_view(dotted).substr(start, end - start));
    if (e == nullptr) return nullptr;
    cur = &e->value;
    start = end + 1;
  }
  return cur;
}

void check_range(const ConfigNode& node, const ParamSpec& spec, const std::string& plugin, double v) {
  if (const std::string why = range_problem(spec, v); !why.empty()) {
    node.fail(why + " (parameter '" + spec.name + "' of plugin " + plugin + ", unit " + spec.unit + ")");
  }
}

ParamValue read_value(const ConfigNode& node, const ParamSpec& spec, const std::string& plugin) {
  ParamValue v;
  v.type = spec.type;
  v.spec = &spec;
  v.where = node.src.where;
  switch (spec.type) {
    case ParamType::Double:
      v.numbers = {read_double(node)};
      break;
    case ParamType::Int:
      v.numbers = {static_cast<double>(read_int(node))};
      break;
    case ParamType::Bool:
      v.numbers = {read_bool(node) ? 1.0 : 0.0};
      return v;
    case ParamType::String:
      v.text = read_string(node);
      if (!spec.choices.empty() &&
          std::find(spec.choices.begin(), spec.choices.end(), v.text) == spec.choices.end()) {
        std::string list;
        for (const auto& c : spec.choices) list += (list.empty() ? "" : ", ") + c;
        node.fail("'" + v.text + "' is not one of " + list + " (parameter '" + spec.name + "' of plugin " + plugin +
                  ")");
      }
      return v;
    case ParamType::DoubleArray:
      v.numbers = read_doubles(node);
      if (spec.size != 0 && v.numbers.size() != spec.size) {
        node.fail("expected " + std::to_string(spec.size) + " numbers, got " + std::to_string(v.numbers.size()) +
                  " (parameter '" + spec.name + "' of plugin " + plugin + ")");
      }
      break;
  }
  for (std::size_t i = 0; i < v.numbers.size(); ++i) {
    check_range(spec.type == ParamType::DoubleArray ? node.items[i] : node, spec, plugin, v.numbers[i]);
  }
  return v;
}

}  // namespace

ParamSet validate_params(const PluginSpec& spec, const std::string& plugin, const ConfigNode& params,
                         const ConfigNode* vehicle) {
  ParamSet out;
  if (params.present()) {
    if (!params.is_map()) params.fail("expected a map of parameter values");
    for (const auto& e : params.entries) {
      const ParamSpec* ps = nullptr;
      for (const auto& p : spec.params()) {
        if (p.name == e.key) ps = &p;
      }
      if (ps == nullptr) {
        std::string list;
        for (const auto& p : spec.params()) list += (list.empty() ? "" : ", ") + p.name;
        e.key_src.fail("plugin " + plugin + " has no parameter '" + e.key + "' (it has: " +
                       (list.empty() ? std::string("none") : list) + ")");
      }
      out.values()[e.key] = read_value(e.value, *ps, plugin);
    }
  }
  for (const auto& p : spec.params()) {
    if (out.find(p.name)) continue;
    if (!p.vehicle_key.empty() && vehicle != nullptr && vehicle->present()) {
      if (const ConfigNode* vn = find_vehicle_key(*vehicle, p.vehicle_key)) {
        ParamValue v = read_value(*vn, p, plugin);
        v.where = "vehicle " + vn->src.where;
        out.values()[p.name] = std::move(v);
        continue;
      }
    }
    if (!p.has_default) {
      const std::string hint =
          p.vehicle_key.empty() ? std::string() : " or as '" + p.vehicle_key + "' in the vehicle file";
      params.fail_at(p.name, "plugin " + plugin + " requires parameter '" + p.name + "' (" + to_string(p.type) +
                                 ", unit " + p.unit + ")" + ": give it in the scenario" + hint);
    }
    ParamValue v;
    v.type = p.type;
    v.numbers = p.default_numbers;
    v.text = p.default_string;
    v.where = "default";
    v.spec = &p;
    out.values()[p.name] = std::move(v);
  }
  return out;
}

std::string declaration_problem(const ParamSpec& p) {
  if (!p.choices.empty() && p.type != ParamType::String) {
    return "parameter '" + p.name + "' has choices but is not a string";
  }
  if (!p.has_default) return "";
  if (p.type == ParamType::String) {
    if (!p.choices.empty() && std::find(p.choices.begin(), p.choices.end(), p.default_string) == p.choices.end()) {
      return "parameter '" + p.name + "': its default '" + p.default_string + "' is not one of its choices";
    }
    return "";
  }
  for (double v : p.default_numbers) {
    if (const std::string why = range_problem(p, v); !why.empty()) {
      return "parameter '" + p.name + "': its default " + why;
    }
  }
  return "";
}

std::string check_tunable(const PluginSpec& spec, const std::string& plugin,
                          const std::string& name, double value) {
  for (const auto& p : spec.params()) {
    if (p.name != name) continue;
    if (!p.tunable) return "parameter '" + name + "' of plugin " + plugin + " is not tunable at run time";
    if (p.type != ParamType::Double && p.type != ParamType::Int && p.type != ParamType::Bool) {
      return "parameter '" + name + "' of plugin " + plugin + " is not a scalar number";
    }
    if (const std::string why = range_problem(p, value); !why.empty()) {
      return why + " (parameter '" + name +
             "' of plugin " + plugin + ")";
    }
    return "";
  }
  return "plugin " + plugin + " has no parameter '" + name + "'";
}

}  // namespace omniexec
