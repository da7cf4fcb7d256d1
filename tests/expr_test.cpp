// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "expr.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <new>
#include <string>
#include <vector>

#include "omniexec/signals.hpp"

// Heap allocations, counted by the shared counting allocator
// (tests/support/alloc_counter), to check that evaluate() makes none.
#include "support/alloc_counter.hpp"
using omniexec::test::g_allocations;
using omniexec::test::t_counting;

namespace omniexec {
namespace {

constexpr double kTol = 1e-12;
constexpr double kPi = 3.14159265358979323846;

using Quat = std::array<double, 4>;
using Vec3 = std::array<double, 3>;

// Hamilton product a * b.
Quat multiply(const Quat& a, const Quat& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
          a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
          a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}
// Rotation by `angle` about the unit axis (x, y, z).
Quat axis_angle(double x, double y, double z, double angle) {
  const double s = std::sin(angle / 2);
  return {std::cos(angle / 2), x * s, y * s, z * s};
}
// q v q^-1: a body-frame vector expressed in the world frame.
Vec3 rotate(const Quat& q, const Vec3& v) {
  const Quat r = multiply(multiply(q, {0, v[0], v[1], v[2]}), {q[0], -q[1], -q[2], -q[3]});
  return {r[1], r[2], r[3]};
}

class ExprTest : public ::testing::Test {
 protected:
  ExprTest() {
    bind("t", {2.5});
    bind("s", {-2});
    bind("a", {1, 2, 3});
    bind("b", {4, -5, 6});
    bind("v4", {1, 2, 3, 4});
    bind("long", std::vector<double>(12, 1.0));
    // Unit vectors e<n>_<i>, to read component i of a size-n value via dot().
    for (int n = 1; n <= Expression::kMaxSize; ++n) {
      for (int i = 0; i < n; ++i) {
        std::vector<double> e(n, 0.0);
        e[i] = 1.0;
        bind(unit(n, i), e);
      }
    }
  }

  static std::string unit(int n, int i) {
    return "e" + std::to_string(n) + "_" + std::to_string(i);
  }
  void bind(const std::string& name, std::vector<double> values) {
    values_[name] = std::move(values);
  }
  void bind_quat(const std::string& name, const Quat& q) {
    bind(name, std::vector<double>(q.begin(), q.end()));
  }

  ExprResolver resolver() {
    return [this](std::string_view name) -> std::optional<ExprBinding> {
      const auto it = values_.find(name);
      if (it == values_.end()) return std::nullopt;
      return ExprBinding{it->second.data(), static_cast<int>(it->second.size())};
    };
  }
  Expression compile(std::string_view text) { return Expression::compile(text, resolver()); }
  double eval(std::string_view text) { return compile(text).evaluate(); }
  // The components of a vector-valued `text` of size n.
  std::vector<double> eval_vector(const std::string& text, int n) {
    std::vector<double> out;
    for (int i = 0; i < n; ++i) out.push_back(eval("dot(" + text + ", " + unit(n, i) + ")"));
    return out;
  }
  void expect_error(std::string_view text, const std::string& message, int column) {
    SCOPED_TRACE("expression: \"" + std::string(text) + "\"");
    try {
      compile(text);
      ADD_FAILURE() << "compiled without an error";
    } catch (const ExprError& e) {
      EXPECT_EQ(std::string(e.what()), message);
      EXPECT_EQ(e.column(), column);
    }
  }

  std::map<std::string, std::vector<double>, std::less<>> values_;
};

TEST_F(ExprTest, Numbers) {
  EXPECT_EQ(eval("1"), 1.0);
  EXPECT_EQ(eval("1.5"), 1.5);
  EXPECT_EQ(eval("1e-3"), 1e-3);
  EXPECT_EQ(eval(".25"), 0.25);
  EXPECT_EQ(eval("2.5E+2"), 250.0);
  EXPECT_EQ(eval("  7\t"), 7.0);
}

TEST_F(ExprTest, ScalarOperators) {
  EXPECT_NEAR(eval("1 + 2 * 3"), 7.0, kTol);
  EXPECT_NEAR(eval("(1 + 2) * 3"), 9.0, kTol);
  EXPECT_NEAR(eval("7 / 2"), 3.5, kTol);
  EXPECT_NEAR(eval("2 - 3 - 4"), -5.0, kTol);  // left associative
  EXPECT_NEAR(eval("12 / 3 / 2"), 2.0, kTol);
  EXPECT_NEAR(eval("-3 - -2"), -1.0, kTol);
  EXPECT_NEAR(eval("--t"), 2.5, kTol);
  EXPECT_NEAR(eval("-t * 2 + s"), -2.5 * 2 - 2, kTol);
  EXPECT_NEAR(eval("t / s"), 2.5 / -2.0, kTol);
}

// Comparisons and logic (stop_if conditions): 1 or 0; precedence below
// arithmetic, && above ||; a NaN never makes a condition true.
TEST_F(ExprTest, ComparisonsAndLogic) {
  EXPECT_EQ(eval("t > 2"), 1.0);
  EXPECT_EQ(eval("t < 2"), 0.0);
  EXPECT_EQ(eval("t >= 2.5"), 1.0);
  EXPECT_EQ(eval("t <= 2.5"), 1.0);
  EXPECT_EQ(eval("t > 2.5"), 0.0);
  EXPECT_EQ(eval("1 + 2 * t > 5.5"), 1.0);   // 6 > 5.5: arithmetic first
  EXPECT_EQ(eval("-s > 1"), 1.0);
  EXPECT_EQ(eval("norm(a) > 3 && s < 0"), 1.0);
  EXPECT_EQ(eval("t > 3 && s < 0"), 0.0);
  EXPECT_EQ(eval("t > 3 || s < 0"), 1.0);
  EXPECT_EQ(eval("t > 3 || s > 0"), 0.0);
  EXPECT_EQ(eval("t > 3 && s < 0 || 1 > 0"), 1.0);  // (t > 3 && s < 0) || 1 > 0
  EXPECT_EQ(eval("1 > 0 || t > 3 && s > 0"), 1.0);  // 1 > 0 || (t > 3 && s > 0)
  EXPECT_EQ(eval("(t > 2) + (t > 1)"), 2.0);         // a comparison is a number
  EXPECT_EQ(eval("2 && 0.5"), 1.0);                  // nonzero is true
  EXPECT_EQ(eval("0 || 0"), 0.0);
  EXPECT_EQ(eval("(t > 2)[0]"), 1.0);
  bind("nan", {std::numeric_limits<double>::quiet_NaN()});
  EXPECT_EQ(eval("nan > 0"), 0.0);
  EXPECT_EQ(eval("nan <= 0"), 0.0);
  EXPECT_TRUE(std::isnan(eval("nan || 1")));
  EXPECT_TRUE(std::isnan(eval("1 && nan")));
  expect_error("a > 1", "'>' needs scalar operands, got sizes 3 and 1 (index a vector, or use norm() or dot())", 3);
  expect_error("1 && a", "'&&' needs scalar operands, got sizes 1 and 3 (index a vector, or use norm() or dot())", 3);
  expect_error("0 < t < 3", "comparisons do not chain: write (a < b) && (b < c)", 7);
  expect_error("t & s", "unexpected character '&' (logic is && and ||)", 3);
  expect_error("t | s", "unexpected character '|' (logic is && and ||)", 3);
  expect_error("t >", "expected a number, a name or '(', found the end of the expression", 4);
  EXPECT_EQ(eval("max(t > 3, s < 0)"), 1.0);  // conditions as arguments
  // The comparisons outside parentheses and calls, with their left sides.
  auto comparisons = [&](std::string_view text) {
    std::string out;
    const Expression e = compile(text);
    for (const auto& c : e.comparisons()) out += "[" + c.text + "|" + c.subject + "]";
    return out;
  };
  EXPECT_EQ(comparisons("abs(s) * 2  >= 1 "), "[abs(s) * 2  >= 1|abs(s) * 2]");
  EXPECT_EQ(comparisons("t > 3 || s < 0"), "[t > 3|t][s < 0|s]");
  EXPECT_EQ(comparisons("(t > 3) || norm(a) < 0 && t<=1"), "[norm(a) < 0|norm(a)][t<=1|t]");
  EXPECT_EQ(comparisons("max(t > 3, 1)"), "");
  EXPECT_EQ(comparisons("t + 1"), "");
}

TEST_F(ExprTest, NamesAndIndex) {
  values_["long"][11] = 7.0;
  EXPECT_EQ(eval("t"), 2.5);
  EXPECT_EQ(eval("s[0]"), -2.0);
  EXPECT_EQ(eval("a[0]"), 1.0);
  EXPECT_EQ(eval("a [ 2 ]"), 3.0);
  EXPECT_EQ(eval("long[11]"), 7.0);  // an indexed binding may exceed kMaxSize
  EXPECT_NEAR(eval("a[1] * b[2] - v4[3]"), 2 * 6 - 4, kTol);
}

TEST_F(ExprTest, VectorOperatorsAndBroadcasting) {
  using V = std::vector<double>;
  EXPECT_EQ(eval_vector("a + b", 3), (V{5, -3, 9}));
  EXPECT_EQ(eval_vector("a - b", 3), (V{-3, 7, -3}));
  EXPECT_EQ(eval_vector("-a", 3), (V{-1, -2, -3}));
  EXPECT_EQ(eval_vector("2 * a", 3), (V{2, 4, 6}));
  EXPECT_EQ(eval_vector("a * s", 3), (V{-2, -4, -6}));
  EXPECT_EQ(eval_vector("a / 2", 3), (V{0.5, 1, 1.5}));
  EXPECT_EQ(eval_vector("(a + b) * 0.5 - a / 4", 3), (V{2.25, -2, 3.75}));
  EXPECT_EQ(eval_vector("v4 * t", 4), (V{2.5, 5, 7.5, 10}));
}

TEST_F(ExprTest, Functions) {
  using V = std::vector<double>;
  EXPECT_EQ(eval("abs(s)"), 2.0);
  EXPECT_EQ(eval_vector("abs(b)", 3), (V{4, 5, 6}));
  EXPECT_NEAR(eval("sqrt(16)"), 4.0, kTol);
  EXPECT_NEAR(eval("sqrt(2) * sqrt(2)"), 2.0, kTol);
  const V roots = eval_vector("sqrt(a)", 3);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(roots[i], std::sqrt(i + 1.0), kTol);
  EXPECT_EQ(eval("min(t, s)"), -2.0);
  EXPECT_EQ(eval("max(t, s)"), 2.5);
  EXPECT_EQ(eval_vector("min(a, b)", 3), (V{1, -5, 3}));
  EXPECT_EQ(eval_vector("max(a, b)", 3), (V{4, 2, 6}));
  EXPECT_NEAR(eval("norm(a)"), std::sqrt(1.0 + 4.0 + 9.0), kTol);
  EXPECT_EQ(eval("norm(s)"), 2.0);
  EXPECT_NEAR(eval("norm(a - a)"), 0.0, kTol);
  EXPECT_NEAR(eval("dot(a, b)"), 1 * 4 - 2 * 5 + 3 * 6, kTol);
  EXPECT_NEAR(eval("dot(v4, v4)"), 1 + 4 + 9 + 16, kTol);
  EXPECT_NEAR(eval("max(norm(a), 1) / 2"), std::sqrt(14.0) / 2, kTol);
  // NaN propagates through min/max instead of being dropped.
  bind("nan", {std::numeric_limits<double>::quiet_NaN()});
  EXPECT_TRUE(std::isnan(eval("min(nan, 1)")));
  EXPECT_TRUE(std::isnan(eval("max(1, nan)")));
}

TEST_F(ExprTest, FunctionNamesAreReserved) {
  bind("norm", {5});
  bind("yaw.x", {3});
  EXPECT_NEAR(eval("norm(a)"), std::sqrt(14.0), kTol);  // the function, not the name
  EXPECT_EQ(eval("yaw.x"), 3.0);                        // a dotted name is only a name
  expect_error("norm + 1", "'norm' is a function: expected '(' after it", 1);
  expect_error("2 * yaw", "'yaw' is a function: expected '(' after it", 5);
}

TEST_F(ExprTest, RollPitchYawOfSingleRotations) {
  bind_quat("q_yaw", axis_angle(0, 0, 1, 0.5));
  bind_quat("q_pitch", axis_angle(0, 1, 0, -0.3));
  bind_quat("q_roll", axis_angle(1, 0, 0, 0.7));
  bind_quat("q_id", Quat{1, 0, 0, 0});
  EXPECT_NEAR(eval("yaw(q_yaw)"), 0.5, kTol);
  EXPECT_NEAR(eval("roll(q_yaw)"), 0.0, kTol);
  EXPECT_NEAR(eval("pitch(q_yaw)"), 0.0, kTol);
  EXPECT_NEAR(eval("pitch(q_pitch)"), -0.3, kTol);
  EXPECT_NEAR(eval("roll(q_pitch) + yaw(q_pitch)"), 0.0, kTol);
  EXPECT_NEAR(eval("roll(q_roll)"), 0.7, kTol);
  EXPECT_NEAR(eval("pitch(q_roll) + yaw(q_roll)"), 0.0, kTol);
  EXPECT_EQ(eval("roll(q_id) + pitch(q_id) + yaw(q_id)"), 0.0);
  // -q is the same rotation.
  EXPECT_NEAR(eval("yaw(-q_yaw)"), 0.5, kTol);
  EXPECT_NEAR(eval("roll(-1 * q_roll)"), 0.7, kTol);
  // Pitch at +90 degrees stays finite (the asin argument is clamped).
  bind_quat("q_up", axis_angle(0, 1, 0, kPi / 2));
  EXPECT_NEAR(eval("pitch(q_up)"), kPi / 2, 1e-7);
}

TEST_F(ExprTest, RollPitchYawFollowZyxBodyToWorld) {
  const double roll = 0.3, pitch = -0.2, yaw = 2.0;
  // ZYX: R = Rz(yaw) Ry(pitch) Rx(roll).
  const Quat q = multiply(multiply(axis_angle(0, 0, 1, yaw), axis_angle(0, 1, 0, pitch)),
                          axis_angle(1, 0, 0, roll));
  bind_quat("q", q);
  EXPECT_NEAR(eval("roll(q)"), roll, kTol);
  EXPECT_NEAR(eval("pitch(q)"), pitch, kTol);
  EXPECT_NEAR(eval("yaw(q)"), yaw, kTol);
  // Independently of the formulas: q maps body to world, so the body x axis
  // in W has heading yaw and elevation -pitch, and the world z components of
  // the body y and z axes give the roll.
  const Vec3 x_W = rotate(q, {1, 0, 0});
  const Vec3 y_W = rotate(q, {0, 1, 0});
  const Vec3 z_W = rotate(q, {0, 0, 1});
  EXPECT_NEAR(eval("yaw(q)"), std::atan2(x_W[1], x_W[0]), kTol);
  EXPECT_NEAR(eval("pitch(q)"), -std::asin(x_W[2]), kTol);
  EXPECT_NEAR(eval("roll(q)"), std::atan2(y_W[2], z_W[2]), kTol);
}

TEST_F(ExprTest, AngleBetweenQuaternions) {
  bind_quat("q_id", Quat{1, 0, 0, 0});
  bind_quat("q1", axis_angle(0, 0, 1, 0.5));
  bind_quat("q2", axis_angle(0, 0, 1, 1.2));
  bind_quat("q_roll", axis_angle(1, 0, 0, 0.4));
  bind_quat("q_far", axis_angle(0, 0, 1, 4.0));  // the short way round is 2 pi - 4
  bind_quat("q_m", axis_angle(0, 0, 1, -1.5));
  bind_quat("q_p", axis_angle(0, 0, 1, 1.5));
  EXPECT_NEAR(eval("angle(q1, q2)"), 0.7, kTol);
  EXPECT_NEAR(eval("angle(q2, q1)"), 0.7, kTol);
  EXPECT_NEAR(eval("angle(q_id, q_roll)"), 0.4, kTol);
  EXPECT_NEAR(eval("angle(q_id, q_far)"), 2 * kPi - 4.0, kTol);
  EXPECT_NEAR(eval("angle(q_m, q_p)"), 3.0, kTol);
  EXPECT_EQ(eval("angle(q1, q1)"), 0.0);
  EXPECT_NEAR(eval("angle(q1, -q1)"), 0.0, kTol);  // sign-of-q safe
  EXPECT_NEAR(eval("angle(-q1, q2)"), 0.7, kTol);
  // q1^-1 q2 for a roll followed by a yaw: the composite's angle.
  const Quat q12 = multiply(axis_angle(0, 0, 1, 0.5), axis_angle(1, 0, 0, 0.4));
  bind_quat("q12", q12);
  EXPECT_NEAR(eval("angle(q_id, q12)"), 2 * std::acos(q12[0]), kTol);
}

TEST_F(ExprTest, Wrap) {
  EXPECT_NEAR(eval("wrap(0.5)"), 0.5, kTol);
  EXPECT_NEAR(eval("wrap(4)"), 4 - 2 * kPi, kTol);
  EXPECT_NEAR(eval("wrap(-4)"), -4 + 2 * kPi, kTol);
  EXPECT_NEAR(eval("wrap(10)"), 10 - 4 * kPi, kTol);
  EXPECT_LE(std::fabs(eval("wrap(3.141592653589793)")), kPi);
  EXPECT_LE(std::fabs(eval("wrap(-3.141592653589793)")), kPi);
  // A heading error across the +-pi seam.
  bind_quat("q1", axis_angle(0, 0, 1, 3.0));
  bind_quat("q2", axis_angle(0, 0, 1, -3.0));
  EXPECT_NEAR(eval("wrap(yaw(q2) - yaw(q1))"), 2 * kPi - 6.0, kTol);
  // Elementwise.
  bind("angles", {4, -4, 0.5});
  const std::vector<double> w = eval_vector("wrap(angles)", 3);
  EXPECT_NEAR(w[0], 4 - 2 * kPi, kTol);
  EXPECT_NEAR(w[1], -4 + 2 * kPi, kTol);
  EXPECT_NEAR(w[2], 0.5, kTol);
}

TEST_F(ExprTest, EvaluateReadsCurrentValues) {
  State state{};
  Reference reference{};
  double t = 0.0;
  const ExprResolver resolve = [&](std::string_view name) -> std::optional<ExprBinding> {
    if (name == "t") return ExprBinding{&t, 1};
    if (name == "state.p_WB") return ExprBinding{state.p_WB, 3};
    if (name == "state.p_WB.x") return ExprBinding{&state.p_WB[0], 1};
    if (name == "reference.p_WB") return ExprBinding{reference.p_WB, 3};
    return std::nullopt;
  };
  const std::string text = "norm(state.p_WB - reference.p_WB) + state.p_WB.x * t";
  const Expression e = Expression::compile(text, resolve);
  EXPECT_EQ(e.text(), text);
  EXPECT_EQ(e.evaluate(), 0.0);
  state.p_WB[0] = 3.0;
  state.p_WB[1] = 4.0;
  EXPECT_NEAR(e.evaluate(), 5.0, kTol);
  t = 2.0;
  reference.p_WB[2] = 12.0;  // |(3, 4, -12)| = 13
  EXPECT_NEAR(e.evaluate(), 13.0 + 3.0 * 2.0, kTol);
  // Deterministic: the same inputs give the same bits, also from a copy.
  const Expression copy = e;
  EXPECT_EQ(copy.evaluate(), e.evaluate());
  EXPECT_EQ(Expression::compile(text, resolve).evaluate(), e.evaluate());
}

TEST_F(ExprTest, EvaluateDoesNotAllocate) {
  bind_quat("q1", axis_angle(0, 0, 1, 0.5));
  bind_quat("q2", axis_angle(1, 0, 0, 0.5));
  t_counting = true;
  const long at_start = g_allocations.load();
  const Expression e = compile(
      "norm(abs(a - b) / 2) + dot(min(a, b), max(a, b)) + wrap(yaw(q1) - roll(q2)) "
      "+ angle(q1, q2) + pitch(q1) + sqrt(t) * -s + v4[3]");
  static_assert(noexcept(e.evaluate()));
  EXPECT_GT(g_allocations.load(), at_start);  // the counter works: compile() allocates
  const double first = e.evaluate();
  const long before = g_allocations.load();
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(e.evaluate(), first);
  EXPECT_EQ(g_allocations.load(), before);
  t_counting = false;
}

TEST_F(ExprTest, EmptyExpressionAndNoResolver) {
  const Expression e;
  EXPECT_TRUE(std::isnan(e.evaluate()));
  EXPECT_EQ(e.text(), "");
  EXPECT_EQ(Expression::compile("1 + 2", ExprResolver{}).evaluate(), 3.0);
  try {
    Expression::compile("1 + t", ExprResolver{});
    ADD_FAILURE() << "compiled";
  } catch (const ExprError& err) {
    EXPECT_EQ(std::string(err.what()), "unknown name 't'");
    EXPECT_EQ(err.column(), 5);
  }
}

TEST_F(ExprTest, ErrorUnknownName) {
  expect_error("a[0] + nope.x", "unknown name 'nope.x'", 8);
  expect_error("norm(state.p_XX)", "unknown name 'state.p_XX'", 6);
  const ExprResolver empty = [](std::string_view) { return ExprBinding{nullptr, 3}; };
  try {
    Expression::compile("x", empty);
    ADD_FAILURE() << "compiled";
  } catch (const ExprError& err) {
    EXPECT_EQ(std::string(err.what()), "name 'x' is bound to no values");
    EXPECT_EQ(err.column(), 1);
  }
}

TEST_F(ExprTest, ErrorBadToken) {
  expect_error("", "empty expression", 1);
  expect_error("   ", "empty expression", 1);
  expect_error("t $ 2", "unexpected character '$'", 3);
  expect_error("t == 2", "unexpected character '='", 3);
  expect_error("2x", "malformed number '2x'", 1);
  expect_error("1 + 1e", "malformed number '1e'", 5);
  expect_error("1.2.3", "malformed number '1.2.3'", 1);
  expect_error("1e999", "number '1e999' is out of range", 1);
  expect_error("state.", "expected a name after '.' in 'state.'", 7);
  expect_error("a.1", "expected a name after '.' in 'a.'", 3);
  expect_error("1 2", "expected an operator or the end of the expression, found number '2'", 3);
  expect_error("t, 1", "expected an operator or the end of the expression, found ','", 2);
  expect_error("t s", "expected an operator or the end of the expression, found name 's'", 3);
  expect_error("1 +", "expected a number, a name or '(', found the end of the expression", 4);
  expect_error("1 * / 2", "expected a number, a name or '(', found '/'", 5);
  expect_error("a[1.5]", "an index must be a non-negative integer, found number '1.5'", 3);
  expect_error("a[-1]", "an index must be a non-negative integer, found '-'", 3);
  expect_error("min(1,)", "expected a number, a name or '(', found ')'", 7);
}

TEST_F(ExprTest, ErrorUnbalancedParenthesis) {
  expect_error("(1 + 2", "unbalanced parenthesis: missing ')' for '(' at column 1", 7);
  expect_error("1 + 2)", "unbalanced parenthesis: ')' without a matching '('", 6);
  expect_error("norm(a", "unbalanced parenthesis: missing ')' for '(' at column 5", 7);
  expect_error("((t)", "unbalanced parenthesis: missing ')' for '(' at column 1", 5);
  expect_error("(1 2)", "expected ')' to close '(' at column 1, found number '2'", 4);
  expect_error("()", "expected a number, a name or '(', found ')'", 2);
  expect_error("a[1", "unbalanced bracket: missing ']' for '[' at column 2", 4);
  expect_error("a[1 + 1]", "expected ']' to close '[' at column 2, found '+'", 5);
}

TEST_F(ExprTest, ErrorSizeMismatch) {
  expect_error("norm(a + v4)", "size mismatch: '+' needs operands of equal size, got 3 and 4", 8);
  expect_error("norm(a - s)", "size mismatch: '-' needs operands of equal size, got 3 and 1", 8);
  expect_error("norm(a * b)", "size mismatch: '*' needs a scalar operand, got sizes 3 and 3", 8);
  expect_error("norm(s / a)", "size mismatch: '/' needs a scalar divisor, got sizes 1 and 3", 8);
  expect_error("norm(a / b)", "size mismatch: '/' needs a scalar divisor, got sizes 3 and 3", 8);
  expect_error("dot(a, v4)", "size mismatch: dot() needs arguments of equal size, got 3 and 4", 1);
  expect_error("1 + min(t, a)", "size mismatch: min() needs arguments of equal size, got 1 and 3",
               5);
  expect_error("max(a, t)", "size mismatch: max() needs arguments of equal size, got 3 and 1", 1);
  expect_error("yaw(a)",
               "size mismatch: yaw() needs a quaternion (w, x, y, z) of size 4, got size 3", 1);
  expect_error("roll(t)",
               "size mismatch: roll() needs a quaternion (w, x, y, z) of size 4, got size 1", 1);
  expect_error("pitch(a)",
               "size mismatch: pitch() needs a quaternion (w, x, y, z) of size 4, got size 3", 1);
  expect_error("angle(v4, a)",
               "size mismatch: angle() needs two quaternions of size 4, got sizes 4 and 3", 1);
  expect_error("min(1)", "min() takes 2 arguments, got 1", 1);
  expect_error("norm()", "norm() takes 1 argument, got 0", 1);
  expect_error("t + norm(a, b)", "norm() takes 1 argument, got 2", 5);
}

TEST_F(ExprTest, ErrorVectorResult) {
  const std::string tail = "; the result must be a scalar (index it, or use norm() or dot())";
  expect_error("a", "the expression is a vector of size 3" + tail, 1);
  expect_error("(a + b) * 2", "the expression is a vector of size 3" + tail, 1);
  expect_error("abs(v4)", "the expression is a vector of size 4" + tail, 1);
  expect_error("min(e8_0, e8_1)", "the expression is a vector of size 8" + tail, 1);
}

TEST_F(ExprTest, ErrorIndexOutOfRangeAndTooLong) {
  expect_error("a[3]", "index 3 out of range for 'a' of size 3", 3);
  expect_error("1 + t[1]", "index 1 out of range for 't' of size 1", 7);
  expect_error("long[12]", "index 12 out of range for 'long' of size 12", 6);
  expect_error("a[99999999999999999999]",
               "index 99999999999999999999 out of range for 'a' of size 3", 3);
  expect_error("norm(long)", "'long' has 12 values; vectors are limited to 8 (index it instead)",
               6);
}

TEST_F(ExprTest, ErrorTooDeep) {
  // "1+(1+(...(1+1)...))" with n ones needs n stack entries.
  const auto right_nested = [](int n) {
    std::string text = "1";
    for (int i = 1; i < n; ++i) text = "1+(" + text + ")";
    return text;
  };
  EXPECT_EQ(eval(right_nested(Expression::kMaxDepth)), Expression::kMaxDepth);
  const std::string deep = right_nested(Expression::kMaxDepth + 1);
  expect_error(deep, "expression too deep: it needs more than 32 evaluation stack entries",
               static_cast<int>(deep.rfind('1')) + 1);
  // A long flat sum needs only two entries.
  std::string flat = "1";
  for (int i = 1; i < 200; ++i) flat += " + 1";
  EXPECT_EQ(eval(flat), 200.0);
  // Parentheses alone do not use the stack, but their nesting is bounded.
  EXPECT_EQ(eval(std::string(63, '(') + "1" + std::string(63, ')')), 1.0);
  expect_error(std::string(64, '(') + "1" + std::string(64, ')'),
               "expression nested too deeply (more than 64 levels)", 65);
}

}  // namespace
}  // namespace omniexec

namespace omniexec {
namespace {

class ExprFrames : public ::testing::Test {
 protected:
  // q: a yaw of +90 deg about z, so R e_x = e_y and R e_y = -e_x.
  std::vector<double> q{std::cos(0.25 * M_PI), 0, 0, std::sin(0.25 * M_PI)};
  std::vector<double> ex{1, 0, 0}, ey{0, 1, 0}, v{1, 2, 3};
  ExprResolver resolver() {
    return [this](std::string_view n) -> std::optional<ExprBinding> {
      if (n == "q") return ExprBinding{q.data(), 4};
      if (n == "ex") return ExprBinding{ex.data(), 3};
      if (n == "ey") return ExprBinding{ey.data(), 3};
      if (n == "v") return ExprBinding{v.data(), 3};
      return std::nullopt;
    };
  }
  double eval(const std::string& text) { return Expression::compile(text, resolver()).evaluate(); }
};

TEST_F(ExprFrames, WorldAndBodyRotateByTheQuaternion) {
  constexpr double kTol = 1e-15;
  EXPECT_NEAR(eval("world(q, ex)[0]"), 0.0, kTol);
  EXPECT_NEAR(eval("world(q, ex)[1]"), 1.0, kTol);
  EXPECT_NEAR(eval("body(q, ey)[0]"), 1.0, kTol);   // R^T e_y = e_x
  EXPECT_NEAR(eval("body(q, ey)[1]"), 0.0, kTol);
  // body undoes world, norms are kept.
  EXPECT_NEAR(eval("norm(body(q, world(q, v)) - v)"), 0.0, 1e-14);
  EXPECT_NEAR(eval("norm(world(q, v))"), std::sqrt(14.0), 1e-14);
  // (1, 2, 3) yawed by +90 deg: (-2, 1, 3).
  EXPECT_NEAR(eval("world(q, v)[0]"), -2.0, 1e-14);
  EXPECT_NEAR(eval("world(q, v)[2]"), 3.0, 1e-14);
}

TEST_F(ExprFrames, IndexAfterParenthesesAndCalls) {
  EXPECT_DOUBLE_EQ(eval("(v + ex)[0]"), 2.0);
  EXPECT_DOUBLE_EQ(eval("abs(v - 2 * v)[2]"), 3.0);
  EXPECT_THROW(eval("(v)[3]"), ExprError);
  EXPECT_THROW(eval("body(v, q)"), ExprError);
  try {
    eval("world(q, q)");
  } catch (const ExprError& e) {
    EXPECT_EQ(std::string(e.what()), "size mismatch: world() needs a quaternion (size 4) and a 3-vector, got sizes 4 and 4");
  }
}

}  // namespace
}  // namespace omniexec

namespace omniexec {
namespace {

// SettlingTime (the stat settling_time): samples every 1 ms from t0 = 1 s.
TEST(SettlingTime, TimeFromTheWindowStartToTheFinalRunInsideTheBand) {
  constexpr double kT = 1e-3;
  constexpr double kTol = 1e-12;
  // e(t) = 1 - (t - 1) / 0.5 down to 0 at 1.5 s, then 0: inside |e| <= 0.1
  // from e = 0.1, i.e. t = 1.45 s (the first tick with e <= 0.1): 0.45 s.
  SettlingTime ramp(0.1, 1.0);
  for (int k = 1000; k <= 3000; ++k) {
    const double t = k * kT;
    ramp.sample(t, std::max(0.0, 1.0 - (t - 1.0) / 0.5));
  }
  EXPECT_NEAR(ramp.result(), 0.45, 1e-3 + kTol);
  // Leaving the band and coming back: the last entry counts (at 2.2 s).
  SettlingTime back(0.1, 1.0);
  for (int k = 1000; k <= 3000; ++k) {
    const double t = k * kT;
    back.sample(t, (k >= 2000 && k < 2200) ? -0.5 : 0.0);  // an excursion to -0.5 from 2.0 to 2.2 s
  }
  EXPECT_NEAR(back.result(), 1.2, kTol);
  // Always inside: 0 (also on the band's edge, |e| = band).
  SettlingTime inside(0.1, 1.0);
  for (int k = 1000; k <= 1100; ++k) inside.sample(k * kT, k % 2 ? 0.1 : -0.1);
  EXPECT_EQ(inside.result(), 0.0);
  // Outside at the last sample: not settled.
  SettlingTime late(0.1, 1.0);
  for (int k = 1000; k <= 1100; ++k) late.sample(k * kT, k == 1100 ? 0.2 : 0.0);
  EXPECT_TRUE(std::isnan(late.result()));
  // A non-finite sample, or no sample at all: NaN.
  SettlingTime bad(0.1, 1.0);
  bad.sample(1.0, std::numeric_limits<double>::quiet_NaN());
  bad.sample(1.001, 0.0);
  EXPECT_TRUE(std::isnan(bad.result()));
  EXPECT_TRUE(std::isnan(SettlingTime(0.1, 1.0).result()));
  // A zero band settles only on exact zeros.
  SettlingTime zero(0.0, 0.0);
  zero.sample(0.0, 1e-300);
  zero.sample(0.5, 0.0);
  EXPECT_EQ(zero.result(), 0.5);
}

}  // namespace
}  // namespace omniexec
