// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "omniexec/signals.hpp"

#include <array>
#include <cstddef>
#include <cstring>

namespace omniexec {
namespace {

#define OMNIEXEC_FIELD_INFO(name, n, unit, frame, comps, kind, nan, doc) \
  FieldInfo{#name, 0, static_cast<std::uint16_t>(n), unit, frame, comps, doc, FieldKind::kind, nan},

// Field tables with offsets filled in by accumulating the counts (the struct
// members are laid out in declaration order, all doubles, no padding).
template <std::size_t N>
constexpr std::array<FieldInfo, N> with_offsets(std::array<FieldInfo, N> fields) {
  std::uint16_t off = 0;
  for (auto& f : fields) {
    f.offset = off;
    off = static_cast<std::uint16_t>(off + f.count);
  }
  return fields;
}

template <std::size_t N>
constexpr std::size_t total_doubles(const std::array<FieldInfo, N>& fields) {
  std::size_t n = 0;
  for (const auto& f : fields) n += f.count;
  return n;
}

#define OMNIEXEC_TABLE(Cpp, yaml, FIELDS)                                            \
  constexpr auto k##Cpp##Fields = with_offsets(std::to_array<FieldInfo>({FIELDS(OMNIEXEC_FIELD_INFO)})); \
  static_assert(total_doubles(k##Cpp##Fields) * sizeof(double) == sizeof(Cpp),     \
                "field table of " #Cpp " does not cover the struct");
OMNIEXEC_SIGNAL_TYPES(OMNIEXEC_TABLE)
#undef OMNIEXEC_TABLE

const std::array<SignalTypeInfo, static_cast<std::size_t>(SignalType::kCount)> kTypes = {{
#define OMNIEXEC_TYPE_ENTRY(Cpp, yaml, FIELDS) \
  {SignalType::Cpp, yaml, sizeof(Cpp) / sizeof(double), std::span<const FieldInfo>(k##Cpp##Fields), #Cpp},
    OMNIEXEC_SIGNAL_TYPES(OMNIEXEC_TYPE_ENTRY)
#undef OMNIEXEC_TYPE_ENTRY
}};

}  // namespace

const SignalTypeInfo& signal_type_info(SignalType type) noexcept {
  return kTypes[static_cast<std::size_t>(type)];
}

const SignalTypeInfo* find_signal_type(std::string_view name) noexcept {
  for (const auto& t : kTypes) {
    if (name == t.name) return &t;
  }
  return nullptr;
}

std::span<const SignalTypeInfo> all_signal_types() noexcept { return kTypes; }

const FieldInfo* find_field(const SignalTypeInfo& type, std::string_view field) noexcept {
  for (const auto& f : type.fields) {
    if (field == f.name) return &f;
  }
  return nullptr;
}

std::string_view component_name(const FieldInfo& field, int i, char (&buf)[8]) noexcept {
  std::string_view comps = field.components;
  int k = 0;
  std::size_t start = 0;
  while (!comps.empty() && start <= comps.size()) {
    std::size_t end = comps.find(',', start);
    if (end == std::string_view::npos) end = comps.size();
    if (k == i) return comps.substr(start, end - start);
    ++k;
    start = end + 1;
  }
  int n = 0;
  if (i >= 10) buf[n++] = static_cast<char>('0' + (i / 10) % 10);
  buf[n++] = static_cast<char>('0' + i % 10);
  return std::string_view(buf, static_cast<std::size_t>(n));
}

}  // namespace omniexec
