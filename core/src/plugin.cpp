// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include <string>

#include "omniexec/plugin.hpp"

namespace omniexec {

const char* to_string(PluginKind kind) noexcept {
  return kind == PluginKind::Task ? "task" : "plant";
}

const char* to_string(ParamType type) noexcept {
  switch (type) {
    case ParamType::Double: return "double";
    case ParamType::Int: return "int";
    case ParamType::Bool: return "bool";
    case ParamType::String: return "string";
    case ParamType::DoubleArray: return "double[]";
  }
  return "?";
}

ParamBuilder PluginSpec::add(ParamSpec spec) {
  for (const auto& p : params_) {
    if (p.name == spec.name) throw ConfigError("parameter '" + spec.name + "' declared twice");
  }
  params_.push_back(std::move(spec));
  return ParamBuilder(params_.back());
}

namespace {
ParamSpec make_param(std::string name, ParamType type, bool has_default,
                     std::vector<double> numbers = {}) {
  ParamSpec s;
  s.name = std::move(name);
  s.type = type;
  s.has_default = has_default;
  s.default_numbers = std::move(numbers);
  return s;
}
}  // namespace

ParamBuilder PluginSpec::param_double(std::string name, double def) {
  return add(make_param(std::move(name), ParamType::Double, true, {def}));
}

ParamBuilder PluginSpec::param_double(std::string name) {
  return add(make_param(std::move(name), ParamType::Double, false));
}

ParamBuilder PluginSpec::param_int(std::string name, std::int64_t def) {
  return add(make_param(std::move(name), ParamType::Int, true, {static_cast<double>(def)}));
}

ParamBuilder PluginSpec::param_bool(std::string name, bool def) {
  ParamSpec s = make_param(std::move(name), ParamType::Bool, true, {def ? 1.0 : 0.0});
  s.min = 0;
  s.max = 1;
  return add(std::move(s));
}

ParamBuilder PluginSpec::param_string(std::string name, std::string def) {
  ParamSpec s = make_param(std::move(name), ParamType::String, true);
  s.default_string = std::move(def);
  s.unit = "-";
  return add(std::move(s));
}

ParamBuilder PluginSpec::param_array(std::string name, std::vector<double> def) {
  const std::size_t n = def.size();
  ParamSpec s = make_param(std::move(name), ParamType::DoubleArray, true, std::move(def));
  s.size = n;
  return add(std::move(s));
}

ParamBuilder PluginSpec::param_array(std::string name, std::size_t size) {
  ParamSpec s = make_param(std::move(name), ParamType::DoubleArray, false);
  s.size = size;
  return add(std::move(s));
}

void PluginSpec::add_port(bool input, std::string name, SignalType type, std::string doc,
                          bool optional) {
  for (const auto* list : {&inputs_, &outputs_}) {
    for (const auto& p : *list) {
      if (p.name == name) throw ConfigError("port '" + name + "' declared twice");
    }
  }
  (input ? inputs_ : outputs_).push_back(PortSpec{std::move(name), type, optional, std::move(doc)});
}

std::uint64_t ConfigContext::stream_seed(std::string_view stream) const noexcept {
  // FNV-1a over instance and stream names, mixed with the run seed by
  // splitmix64: stable across runs, compilers and platforms.
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](std::string_view s) {
    for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
    h = (h ^ 0xff) * 1099511628211ull;
  };
  mix(instance);
  mix(stream);
  std::uint64_t z = seed + h + 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

}  // namespace omniexec
