// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "params.hpp"

#include <cmath>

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
std::string ParamSet::where(std::string_view name) const {
  const ParamValue* v = find(name);
  return v ? v->where : std::string("(undeclared)");
}

std::string range_text(const ParamSpec& spec) {
  return "[" + format_double(spec.min) + ", " + format_double(spec.max) + "]";
}

namespace {

const YAML::Node* find_vehicle_key(const YAML::Node& root, const std::string& dotted,
                                   YAML::Node& holder) {
  // Node::reset rebinds a handle; assignment would overwrite the node it
  // refers to (and so corrupt the vehicle file's tree).
  YAML::Node cur;
  cur.reset(root);
  std::size_t start = 0;
  while (start <= dotted.size()) {
    std::size_t end = dotted.find('.', start);
    if (end == std::string::npos) end = dotted.size();
    const std::string part = dotted.substr(start, end - start);
    if (!cur.IsMap()) return nullptr;
    YAML::Node next = cur[part];
    if (!next.IsDefined()) return nullptr;
    cur.reset(next);
    start = end + 1;
  }
  holder.reset(cur);
  return &holder;
}

void check_range(const Locator& loc, const YAML::Node& node, const std::string& key,
                 const ParamSpec& spec, const std::string& plugin, double v) {
  if (v < spec.min || v > spec.max || std::isnan(v)) {
    loc.fail(node, key,
             format_double(v) + " is outside " + range_text(spec) + " (parameter '" + spec.name +
                 "' of plugin " + plugin + ", unit " + spec.unit + ")");
  }
}

ParamValue read_value(const Locator& loc, const YAML::Node& node, const std::string& key,
                      const ParamSpec& spec, const std::string& plugin) {
  ParamValue v;
  v.type = spec.type;
  v.spec = &spec;
  v.where = loc.at(node, key);
  switch (spec.type) {
    case ParamType::Double:
      v.numbers = {read_double(loc, node, key)};
      break;
    case ParamType::Int:
      v.numbers = {static_cast<double>(read_int(loc, node, key))};
      break;
    case ParamType::Bool:
      v.numbers = {read_bool(loc, node, key) ? 1.0 : 0.0};
      return v;
    case ParamType::String:
      v.text = read_string(loc, node, key);
      return v;
    case ParamType::DoubleArray:
      v.numbers = read_doubles(loc, node, key);
      if (spec.size != 0 && v.numbers.size() != spec.size) {
        loc.fail(node, key,
                 "expected " + std::to_string(spec.size) + " numbers, got " +
                     std::to_string(v.numbers.size()) + " (parameter '" + spec.name +
                     "' of plugin " + plugin + ")");
      }
      break;
  }
  for (std::size_t i = 0; i < v.numbers.size(); ++i) {
    check_range(loc, spec.type == ParamType::DoubleArray && node.IsSequence() ? node[i] : node,
                spec.type == ParamType::DoubleArray ? key + "[" + std::to_string(i) + "]" : key,
                spec, plugin, v.numbers[i]);
  }
  return v;
}

}  // namespace

ParamSet validate_params(const PluginSpec& spec, const std::string& plugin,
                         const YAML::Node& params, const ParamSources& sources) {
  static const Locator kNoLocator;
  const Locator& loc = sources.scenario ? *sources.scenario : kNoLocator;
  ParamSet out;
  if (params.IsDefined() && !params.IsNull()) {
    if (!params.IsMap()) loc.fail(params, sources.key, "expected a map of parameter values");
    for (const auto& kv : params) {
      const std::string name = read_key(loc, kv.first, sources.key);
      const ParamSpec* ps = nullptr;
      for (const auto& p : spec.params()) {
        if (p.name == name) ps = &p;
      }
      const std::string key = join_key(sources.key, name);
      if (ps == nullptr) {
        std::string list;
        for (const auto& p : spec.params()) list += (list.empty() ? "" : ", ") + p.name;
        loc.fail(kv.first, key,
                 "plugin " + plugin + " has no parameter '" + name + "' (it has: " +
                     (list.empty() ? std::string("none") : list) + ")");
      }
      out.values()[name] = read_value(loc, kv.second, key, *ps, plugin);
    }
  }
  for (const auto& p : spec.params()) {
    if (out.find(p.name)) continue;
    if (!p.vehicle_key.empty() && sources.vehicle != nullptr && sources.vehicle->IsDefined()) {
      YAML::Node holder;
      if (const YAML::Node* vn = find_vehicle_key(*sources.vehicle, p.vehicle_key, holder)) {
        const Locator& vloc = sources.vehicle_locator ? *sources.vehicle_locator : kNoLocator;
        ParamValue v = read_value(vloc, *vn, p.vehicle_key, p, plugin);
        v.where = "vehicle " + vloc.at(*vn, p.vehicle_key);
        out.values()[p.name] = std::move(v);
        continue;
      }
    }
    if (!p.has_default) {
      std::string hint = p.vehicle_key.empty()
                             ? std::string()
                             : " or as '" + p.vehicle_key + "' in the vehicle file";
      loc.fail(params, join_key(sources.key, p.name),
               "plugin " + plugin + " requires parameter '" + p.name + "' (" + to_string(p.type) +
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

std::string check_tunable(const PluginSpec& spec, const std::string& plugin,
                          const std::string& name, double value) {
  for (const auto& p : spec.params()) {
    if (p.name != name) continue;
    if (!p.tunable) return "parameter '" + name + "' of plugin " + plugin + " is not tunable at run time";
    if (p.type != ParamType::Double && p.type != ParamType::Int && p.type != ParamType::Bool) {
      return "parameter '" + name + "' of plugin " + plugin + " is not a scalar number";
    }
    if (!(value >= p.min && value <= p.max)) {
      return format_double(value) + " is outside " + range_text(p) + " (parameter '" + name +
             "' of plugin " + plugin + ")";
    }
    return "";
  }
  return "plugin " + plugin + " has no parameter '" + name + "'";
}

}  // namespace omniexec
