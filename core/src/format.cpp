// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "omniexec/format.hpp"

#include <charconv>
#include <cmath>

namespace omniexec {

std::string format_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, p);
}

std::string format_doubles(const double* v, std::size_t n) {
  std::string s = "[";
  for (std::size_t i = 0; i < n; ++i) s += (i ? ", " : "") + format_double(v[i]);
  return s + "]";
}

}  // namespace omniexec
