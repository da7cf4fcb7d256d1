// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// The scenario expression language, used by expectations, metrics, derived
// values and stop conditions.
//
//   cond    := and ('||' and)*
//   and     := compare ('&&' compare)*
//   compare := expr [('<' | '<=' | '>' | '>=') expr]
//   expr    := term (('+' | '-') term)*
//   term    := unary (('*' | '/') unary)*
//   unary   := '-' unary | primary
//   primary := number | name ['[' index ']'] | function '(' args ')' | '(' cond ')'
//   name    := ident ('.' ident)*        e.g. t, state.p_WB, plant_truth.f.x
//   number  := 1 | 1.5 | .5 | 1e-3      index := a non-negative integer literal
//
// Values are scalars or vectors of up to kMaxSize doubles. + and - work
// elementwise on equal sizes; * takes a scalar on either side, / a scalar
// divisor. A comparison takes scalars and is 1 when it holds, else 0 (a NaN
// operand: 0); && and || take scalars (nonzero is true; a NaN operand makes
// the result NaN, which is not true) and give 1 or 0. Both sides are always
// evaluated. Functions (reserved words, never looked up as names):
//   abs(x) sqrt(x) wrap(x)   elementwise; wrap maps an angle to [-pi, pi]
//   min(a, b) max(a, b)      elementwise on equal sizes; NaN propagates
//   norm(v) dot(a, b)        Euclidean norm, dot product (scalar results)
//   roll(q) pitch(q) yaw(q)  ZYX Tait-Bryan angles of a (w, x, y, z)
//                            Hamilton quaternion q mapping body to world
//   angle(q1, q2)            rotation angle of q1^-1 q2 in [0, pi]; q and -q
//                            give the same result
//
// compile() resolves every name once (non-real-time) and emits a flat RPN
// program over pointers to the bound doubles; evaluate() reads the values
// behind those pointers as they are at call time.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace omniexec {

/// A named quantity: `count` doubles at `data`. The address must stay valid
/// (and the values are read) whenever the compiled expression is evaluated.
struct ExprBinding {
  const double* data;
  int count;
};

/// Maps a full dotted name ("state.p_WB", "state.p_WB.x", "t") to its binding,
/// or std::nullopt when the name is unknown.
using ExprResolver = std::function<std::optional<ExprBinding>(std::string_view name)>;

/// A compile error. what() is the bare message; column() is the 1-based
/// offset of the offending token in the expression text (callers add the
/// file, line and text).
class ExprError : public std::runtime_error {
 public:
  ExprError(std::string msg, int column);
  int column() const { return column_; }

 private:
  int column_;
};

namespace detail {
enum class ExprOp : std::uint8_t {
  kConst,
  kLoad,
  kNeg,
  kAdd,
  kSub,
  kMul,
  kDiv,
  kAbs,
  kSqrt,
  kWrap,
  kMin,
  kMax,
  kNorm,
  kDot,
  kRoll,
  kPitch,
  kYaw,
  kAngle,
  kBody,   ///< body(q, v) = R(q)^T v
  kWorld,  ///< world(q, v) = R(q) v
  kIndex,  ///< (vector)[i], i in value
  kLess,
  kLessEqual,
  kGreater,
  kGreaterEqual,
  kAnd,
  kOr,
};
/// One RPN instruction. Operand sizes are fixed at compile time.
struct ExprInstr {
  ExprOp op;
  std::uint8_t na;              ///< size of the first (only) operand, or of the loaded value
  std::uint8_t nb;              ///< size of the second operand; 0 for nullary and unary ops
  double value = 0.0;           ///< kConst
  const double* src = nullptr;  ///< kLoad
};
}  // namespace detail

class Expression {
 public:
  static constexpr int kMaxSize = 8;    ///< longest vector value
  static constexpr int kMaxDepth = 32;  ///< evaluation stack entries

  /// An empty expression; evaluate() returns NaN.
  Expression() = default;

  /// Parses and type-checks `text`, resolving names through `resolve`.
  /// Non-real-time. Throws ExprError on a bad token, an unknown name, a size
  /// mismatch, an out-of-range index, a vector-valued result, or an
  /// expression needing more than kMaxDepth stack entries.
  static Expression compile(std::string_view text, const ExprResolver& resolve);

  /// REAL-TIME: no allocation, no exception, no lock; deterministic. Uses
  /// scratch storage inside this object, so one Expression must not be
  /// evaluated from two threads at once.
  double evaluate() const noexcept;

  const std::string& text() const { return text_; }
  /// A comparison outside parentheses and function calls, as written, and
  /// its left operand, its subject ("abs(roll(state.q_WB)) > 1.2" and
  /// "abs(roll(state.q_WB))"). What a stop condition reports the values of.
  struct Comparison {
    std::string text;
    std::string subject;
  };
  /// Those comparisons, left to right (none for a plain value).
  const std::vector<Comparison>& comparisons() const { return comparisons_; }

 private:
  std::string text_;
  std::vector<Comparison> comparisons_;
  std::vector<detail::ExprInstr> program_;
  mutable std::array<std::array<double, kMaxSize>, kMaxDepth> stack_{};
};

/// The settling time of an expression's samples over a window (the metric
/// and expectation stat `settling_time`, docs/scenarios.md): the time, from
/// the window's start t0, of the first sample from which every sample to the
/// end of the window is inside the band, |v| <= band. 0 when every sample is
/// inside; NaN when the last sample is outside (not settled), when a sample
/// is not finite, or without samples. A typical use: the norm of a tracking
/// error after a step at t0.
class SettlingTime {
 public:
  SettlingTime() = default;
  /// `band` >= 0, in the units of the samples; `t0` the window's start, s.
  SettlingTime(double band, double t0) : band_(band), t0_(t0) {}

  /// REAL-TIME: no allocation, no exception. Samples in time order.
  void sample(double t, double v) noexcept {
    const bool finite = std::isfinite(v);
    if (!finite) nonfinite_ = true;
    const bool inside = finite && std::fabs(v) <= band_;
    if (inside && !inside_) entered_ = t;  // a new run of samples inside the band
    inside_ = inside;
    any_ = true;
  }

  /// Seconds from t0 to the start of the final run inside the band.
  double result() const noexcept {
    if (!any_ || nonfinite_ || !inside_) return std::numeric_limits<double>::quiet_NaN();
    const double s = entered_ - t0_;
    return s > 0 ? s : 0.0;
  }

 private:
  double band_ = 0;
  double t0_ = 0;
  double entered_ = 0;
  bool inside_ = false;
  bool any_ = false;
  bool nonfinite_ = false;
};

}  // namespace omniexec
