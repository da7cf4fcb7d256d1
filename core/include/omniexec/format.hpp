// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Numbers as text, for messages and files: the shortest text that reads
// back as the same double (std::to_chars), "nan", "inf" and "-inf" for the
// non-finite ones. Use it in a plugin's ConfigError messages rather than a
// helper of its own. Non-real-time (allocates). C++17 and C++20 (a source
// that includes Simbody is compiled as C++17).
#pragma once

#include <cstddef>
#include <string>
#if __cplusplus >= 202002L
#include <span>
#endif

namespace omniexec {

/// 0.1 -> "0.1", 1e-300 -> "1e-300", 2 -> "2".
std::string format_double(double v);
/// {1, 2.5} -> "[1, 2.5]" (n values from v).
std::string format_doubles(const double* v, std::size_t n);
#if __cplusplus >= 202002L
inline std::string format_doubles(std::span<const double> v) { return format_doubles(v.data(), v.size()); }
#endif

}  // namespace omniexec
