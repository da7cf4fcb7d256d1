// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// Validation of a plugin's parameters against its declaration. Non-real-time.
#pragma once

#include <map>
#include <string>

#include "config_node.hpp"
#include "omniexec/plugin.hpp"

namespace omniexec {

struct ParamValue {
  ParamType type = ParamType::Double;
  std::vector<double> numbers;  ///< one for Double/Int/Bool, n for arrays
  std::string text;             ///< String
  std::string where;            ///< origin for messages
  const ParamSpec* spec = nullptr;
};

class ParamSet final : public Params {
 public:
  double get_double(std::string_view name) const override;
  std::int64_t get_int(std::string_view name) const override;
  bool get_bool(std::string_view name) const override;
  const std::string& get_string(std::string_view name) const override;
  std::span<const double> get_array(std::string_view name) const override;
  std::size_t get_choice(std::string_view name) const override;
  std::string where(std::string_view name) const override;

  const ParamValue* find(std::string_view name) const;
  std::map<std::string, ParamValue, std::less<>>& values() { return values_; }
  const std::map<std::string, ParamValue, std::less<>>& values() const { return values_; }

 private:
  const ParamValue& get(std::string_view name, ParamType type) const;
  std::map<std::string, ParamValue, std::less<>> values_;
};

/// Check `params` (the scenario's map of values for this plugin; a null node
/// when it gives none) against `spec` of plugin `plugin`: unknown names,
/// types, sizes, ranges, required values. Missing values come from the
/// vehicle file's tree `vehicle` (ParamSpec::vehicle_key; nullptr or a null
/// node: no vehicle file), then from the declared default. Throws
/// ScenarioError naming file:line and key (of the scenario or the vehicle
/// file, whichever gave the bad value).
ParamSet validate_params(const PluginSpec& spec, const std::string& plugin, const ConfigNode& params,
                         const ConfigNode* vehicle);

/// "" when the declaration of `spec` is consistent (its default, when it has
/// one, meets its own range and choices; choices only on a String), else
/// why not. The loader refuses a plugin whose declaration is not.
std::string declaration_problem(const ParamSpec& spec);

/// Check one run-time value for a tunable parameter. Returns "" when fine,
/// else the reason.
std::string check_tunable(const PluginSpec& spec, const std::string& plugin,
                          const std::string& name, double value);

/// "[lo, hi]" (or "(lo, hi]") text of a declared range, with ", finite"
/// when infinities are refused.
std::string range_text(const ParamSpec& spec);

}  // namespace omniexec
