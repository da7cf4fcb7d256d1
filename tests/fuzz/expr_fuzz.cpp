// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Fuzz harness "expr": the expression compiler (Expression::compile) and its
// evaluator. The input is the expression text, up to its first NUL byte; the
// bytes after it, if any, are the values of the bound signals (8 bytes per
// double, repeated as needed), so evaluation also sees NaN, infinities and
// subnormals.
//
// Names resolve as the executive resolves them (executive.cpp,
// resolve_name): "t", "derived.<name>" (any name), and "<signal>.<field>" or
// "<signal>.<field>.<component>" of signals of every type, named as in the
// shipped scenarios (state, reference, wrench_cmd, actuator_state, ...) and
// by their type names; "fuzz.big" has more values than an expression may
// load, to reach that refusal.
//
// A refusal (ExprError) is fine, with its column inside the text or just
// past it. A compiled expression evaluates to the same bits twice (NaN:
// NaN again): its scratch stack carries nothing over.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "expr.hpp"
#include "fuzz_support.hpp"
#include "omniexec/signals.hpp"

namespace {

using omniexec::ExprBinding;
using omniexec::SignalType;

constexpr const char* kHarness = "expr";

struct Signal {
  std::string name;
  SignalType type;
  std::size_t offset;  // into the bus, doubles
};

struct Bus {
  std::vector<Signal> signals;
  std::vector<double> data;
  double t = 0;
  double derived[4] = {};
  double big[omniexec::Expression::kMaxSize + 1] = {};
};

Bus& bus() {
  static Bus b = [] {
    Bus out;
    std::size_t offset = 0;
    auto add = [&](std::string name, SignalType type) {
      out.signals.push_back({std::move(name), type, offset});
      offset += omniexec::signal_type_info(type).doubles;
    };
    for (const omniexec::SignalTypeInfo& info : omniexec::all_signal_types()) add(info.name, info.type);
    for (const char* n : {"wrench_cmd", "wrench_est", "truth_wrench", "external_wrench", "contact"})
      add(n, SignalType::Wrench);
    add("actuator_cmd", SignalType::ActuatorCommand);
    add("state_true", SignalType::State);
    for (const char* n : {"contact_normal_force", "contact_penetration", "link_lost", "failsafe", "setpoint",
                          "setpoint_smooth"})
      add(n, SignalType::Scalar);
    out.data.assign(offset, 0.0);
    return out;
  }();
  return b;
}

std::optional<ExprBinding> resolve(std::string_view name) {
  Bus& b = bus();
  if (name == "t") return ExprBinding{&b.t, 1};
  if (name == "fuzz.big") return ExprBinding{b.big, omniexec::Expression::kMaxSize + 1};
  if (name.starts_with("derived.")) {  // any derived value (the executive knows the scenario's)
    const std::string_view d = name.substr(8);
    if (d.empty() || d.find('.') != std::string_view::npos) return std::nullopt;
    return ExprBinding{&b.derived[d.size() % 4], 1};
  }
  const std::size_t dot = name.find('.');
  if (dot == std::string_view::npos) return std::nullopt;
  const std::string_view sig = name.substr(0, dot);
  std::string_view field = name.substr(dot + 1);
  std::string_view comp;
  if (const std::size_t d2 = field.find('.'); d2 != std::string_view::npos) {
    comp = field.substr(d2 + 1);
    field = field.substr(0, d2);
  }
  for (const Signal& s : b.signals) {
    if (s.name != sig) continue;
    const omniexec::FieldInfo* f = omniexec::find_field(omniexec::signal_type_info(s.type), field);
    if (f == nullptr) return std::nullopt;
    const double* base = b.data.data() + s.offset + f->offset;
    if (comp.empty()) return ExprBinding{base, f->count};
    char buf[8];
    for (int i = 0; i < f->count; ++i) {
      if (omniexec::component_name(*f, i, buf) == comp) return ExprBinding{base + i, 1};
    }
    return std::nullopt;
  }
  return std::nullopt;
}

// The bus values: the given bytes, repeated; without any, a fixed pattern
// (identity quaternions would need names; plain numbers suffice).
void fill_values(const std::uint8_t* v, std::size_t n) {
  Bus& b = bus();
  std::vector<double*> slots;
  for (double& x : b.data) slots.push_back(&x);
  slots.push_back(&b.t);
  for (double& x : b.derived) slots.push_back(&x);
  for (double& x : b.big) slots.push_back(&x);
  for (std::size_t i = 0; i < slots.size(); ++i) {
    if (n >= sizeof(double)) {
      const std::size_t at = (i * sizeof(double)) % (n - n % sizeof(double));
      std::memcpy(slots[i], v + at, sizeof(double));
    } else {
      *slots[i] = 0.25 * static_cast<double>(i % 17) - 1.5;
    }
  }
}

bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const void* nul = std::memchr(data, 0, size);
  const std::size_t len = nul ? static_cast<std::size_t>(static_cast<const std::uint8_t*>(nul) - data) : size;
  const std::string_view text(reinterpret_cast<const char*>(data), len);
  if (nul) {
    fill_values(data + len + 1, size - len - 1);
  } else {
    fill_values(nullptr, 0);
  }
  omniexec::Expression e;
  try {
    e = omniexec::Expression::compile(text, resolve);
  } catch (const omniexec::ExprError& err) {
    OMNIEXEC_FUZZ_CHECK(kHarness, err.column() >= 1 && static_cast<std::size_t>(err.column()) <= text.size() + 1,
                        "column " + std::to_string(err.column()) + " of a " + std::to_string(text.size()) +
                            "-byte text: " + err.what());
    return 0;
  } catch (const std::exception& err) {
    omniexec::fuzz::unexpected_exception(kHarness, err);
  }
  OMNIEXEC_FUZZ_CHECK(kHarness, e.text() == text, "text() differs from the compiled text");
  const double first = e.evaluate();
  const double second = e.evaluate();
  OMNIEXEC_FUZZ_CHECK(kHarness, same(first, second), "two evaluations differ");
  return 0;
}
