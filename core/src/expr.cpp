// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "expr.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <utility>

namespace omniexec {

using detail::ExprInstr;
using detail::ExprOp;

ExprError::ExprError(std::string msg, int column)
    : std::runtime_error(std::move(msg)), column_(column) {}

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxNesting = 64;  // bounds the parser's recursion

struct Function {
  std::string_view name;
  ExprOp op;
  int arity;
};
constexpr std::array kFunctions{
    Function{"abs", ExprOp::kAbs, 1},     Function{"sqrt", ExprOp::kSqrt, 1},
    Function{"wrap", ExprOp::kWrap, 1},   Function{"min", ExprOp::kMin, 2},
    Function{"max", ExprOp::kMax, 2},     Function{"norm", ExprOp::kNorm, 1},
    Function{"dot", ExprOp::kDot, 2},     Function{"roll", ExprOp::kRoll, 1},
    Function{"pitch", ExprOp::kPitch, 1}, Function{"yaw", ExprOp::kYaw, 1},
    Function{"angle", ExprOp::kAngle, 2}, Function{"body", ExprOp::kBody, 2},
    Function{"world", ExprOp::kWorld, 2},
};

const Function* find_function(std::string_view name) {
  for (const Function& f : kFunctions) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_ident_start(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool is_ident_char(char c) { return is_ident_start(c) || is_digit(c); }
bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

std::string quote(std::string_view s) { return "'" + std::string(s) + "'"; }

enum class Tok {
  kEnd,
  kNumber,
  kName,
  kPlus,
  kMinus,
  kStar,
  kSlash,
  kLParen,
  kRParen,
  kLBracket,
  kRBracket,
  kComma,
  kLess,
  kLessEqual,
  kGreater,
  kGreaterEqual,
  kAnd,
  kOr
};

struct Token {
  Tok kind = Tok::kEnd;
  std::string_view text;
  int column = 1;
  double number = 0.0;
};

std::string describe(const Token& t) {
  switch (t.kind) {
    case Tok::kEnd:
      return "the end of the expression";
    case Tok::kNumber:
      return "number " + quote(t.text);
    case Tok::kName:
      return "name " + quote(t.text);
    default:
      return quote(t.text);
  }
}

class Lexer {
 public:
  explicit Lexer(std::string_view s) : s_(s) {}

  Token next() {
    while (pos_ < s_.size() && is_space(s_[pos_])) ++pos_;
    const std::size_t start = pos_;
    const int col = static_cast<int>(start) + 1;
    if (pos_ == s_.size()) return {Tok::kEnd, {}, col};
    const char c = s_[pos_];
    if (is_digit(c) || (c == '.' && at_digit(pos_ + 1))) return number(col);
    if (is_ident_start(c)) {
      for (;;) {
        while (pos_ < s_.size() && is_ident_char(s_[pos_])) ++pos_;
        if (pos_ == s_.size() || s_[pos_] != '.') break;
        if (pos_ + 1 == s_.size() || !is_ident_start(s_[pos_ + 1])) {
          throw ExprError(
              "expected a name after '.' in " + quote(s_.substr(start, pos_ + 1 - start)),
              static_cast<int>(pos_) + 2);
        }
        ++pos_;
      }
      return {Tok::kName, s_.substr(start, pos_ - start), col};
    }
    // Two-character operators first: <= >= && ||; then < > alone.
    if (pos_ + 1 < s_.size()) {
      const std::string_view two = s_.substr(start, 2);
      static constexpr std::pair<std::string_view, Tok> kPairs[] = {
          {"<=", Tok::kLessEqual}, {">=", Tok::kGreaterEqual}, {"&&", Tok::kAnd}, {"||", Tok::kOr}};
      for (const auto& [text, kind] : kPairs) {
        if (two == text) {
          pos_ += 2;
          return {kind, two, col};
        }
      }
    }
    if (c == '<' || c == '>') {
      ++pos_;
      return {c == '<' ? Tok::kLess : Tok::kGreater, s_.substr(start, 1), col};
    }
    if (c == '&' || c == '|') {
      throw ExprError("unexpected character " + quote(s_.substr(start, 1)) + " (logic is && and ||)", col);
    }
    static constexpr std::string_view kSingles = "+-*/()[],";
    static constexpr Tok kSingleKinds[] = {Tok::kPlus,     Tok::kMinus,    Tok::kStar,
                                           Tok::kSlash,    Tok::kLParen,   Tok::kRParen,
                                           Tok::kLBracket, Tok::kRBracket, Tok::kComma};
    if (const std::size_t k = kSingles.find(c); k != std::string_view::npos) {
      ++pos_;
      return {kSingleKinds[k], s_.substr(start, 1), col};
    }
    if (c >= 0x20 && c < 0x7f)
      throw ExprError("unexpected character " + quote(s_.substr(start, 1)), col);
    throw ExprError("unexpected byte " + std::to_string(static_cast<unsigned char>(c)), col);
  }

 private:
  bool at_digit(std::size_t p) const { return p < s_.size() && is_digit(s_[p]); }

  Token number(int col) {
    const std::size_t start = pos_;
    std::size_t p = pos_;
    while (at_digit(p)) ++p;
    if (p < s_.size() && s_[p] == '.') {
      ++p;
      while (at_digit(p)) ++p;
    }
    if (p < s_.size() && (s_[p] == 'e' || s_[p] == 'E')) {
      std::size_t q = p + 1;
      if (q < s_.size() && (s_[q] == '+' || s_[q] == '-')) ++q;
      if (at_digit(q)) {
        p = q;
        while (at_digit(p)) ++p;
      }
    }
    if (p < s_.size() && (is_ident_char(s_[p]) || s_[p] == '.')) {
      while (p < s_.size() && (is_ident_char(s_[p]) || s_[p] == '.')) ++p;
      throw ExprError("malformed number " + quote(s_.substr(start, p - start)), col);
    }
    Token t{Tok::kNumber, s_.substr(start, p - start), col};
    const auto [end, ec] = std::from_chars(s_.data() + start, s_.data() + p, t.number);
    if (ec != std::errc() || end != s_.data() + p) {
      throw ExprError("number " + quote(t.text) + " is out of range", col);
    }
    pos_ = p;
    return t;
  }

  std::string_view s_;
  std::size_t pos_ = 0;
};

// Recursive descent; each parse function emits RPN for one value and returns
// its size.
class Parser {
 public:
  Parser(std::string_view text, const ExprResolver& resolve) : lex_(text), resolve_(resolve) {
    advance();
  }

  std::vector<ExprInstr> parse() {
    if (tok_.kind == Tok::kEnd) throw ExprError("empty expression", 1);
    const int size = cond();
    if (tok_.kind == Tok::kRParen) {
      throw ExprError("unbalanced parenthesis: ')' without a matching '('", tok_.column);
    }
    if (tok_.kind != Tok::kEnd) {
      throw ExprError("expected an operator or the end of the expression, found " + describe(tok_),
                      tok_.column);
    }
    if (size != 1) {
      throw ExprError("the expression is a vector of size " + std::to_string(size) +
                          "; the result must be a scalar (index it, or use norm() or dot())",
                      1);
    }
    return std::move(program_);
  }

 private:
  void advance() { tok_ = lex_.next(); }

  void push(ExprInstr in, int column) {
    if (++depth_ > Expression::kMaxDepth) {
      throw ExprError("expression too deep: it needs more than " +
                          std::to_string(Expression::kMaxDepth) + " evaluation stack entries",
                      column);
    }
    program_.push_back(in);
  }

  void emit(ExprOp op, int na, int nb = 0) {
    if (nb > 0) --depth_;
    program_.push_back({op, static_cast<std::uint8_t>(na), static_cast<std::uint8_t>(nb)});
  }

  static std::string sizes(int a, int b) { return std::to_string(a) + " and " + std::to_string(b); }

  // a || b, a && b: scalars, 1 or 0.
  int cond() {
    int a = conjunction();
    while (tok_.kind == Tok::kOr) {
      const Token op = tok_;
      advance();
      const int b = conjunction();
      scalar_operands(op, a, b);
      emit(ExprOp::kOr, 1, 1);
    }
    return a;
  }

  int conjunction() {
    int a = comparison();
    while (tok_.kind == Tok::kAnd) {
      const Token op = tok_;
      advance();
      const int b = comparison();
      scalar_operands(op, a, b);
      emit(ExprOp::kAnd, 1, 1);
    }
    return a;
  }

  // One comparison at most: a < b < c is refused (the ambiguity of C).
  int comparison() {
    const std::size_t begin = static_cast<std::size_t>(tok_.column - 1);
    const int a = expr();
    ExprOp cmp;
    switch (tok_.kind) {
      case Tok::kLess: cmp = ExprOp::kLess; break;
      case Tok::kLessEqual: cmp = ExprOp::kLessEqual; break;
      case Tok::kGreater: cmp = ExprOp::kGreater; break;
      case Tok::kGreaterEqual: cmp = ExprOp::kGreaterEqual; break;
      default: return a;
    }
    const Token op = tok_;
    const std::size_t op_at = static_cast<std::size_t>(op.column - 1);
    advance();
    const int b = expr();
    if (parens_ == 0) comparisons_.push_back({begin, op_at, static_cast<std::size_t>(tok_.column - 1)});
    scalar_operands(op, a, b);
    emit(cmp, 1, 1);
    switch (tok_.kind) {
      case Tok::kLess:
      case Tok::kLessEqual:
      case Tok::kGreater:
      case Tok::kGreaterEqual:
        throw ExprError("comparisons do not chain: write (a < b) && (b < c)", tok_.column);
      default:
        return 1;
    }
  }

  static void scalar_operands(const Token& op, int a, int b) {
    if (a != 1 || b != 1) {
      throw ExprError(quote(op.text) + " needs scalar operands, got sizes " + sizes(a, b) +
                          " (index a vector, or use norm() or dot())",
                      op.column);
    }
  }

  int expr() {
    int a = term();
    while (tok_.kind == Tok::kPlus || tok_.kind == Tok::kMinus) {
      const Token op = tok_;
      advance();
      const int b = term();
      if (a != b) {
        throw ExprError("size mismatch: " + quote(op.text) + " needs operands of equal size, got " +
                            sizes(a, b),
                        op.column);
      }
      emit(op.kind == Tok::kPlus ? ExprOp::kAdd : ExprOp::kSub, a, b);
    }
    return a;
  }

  int term() {
    int a = unary();
    while (tok_.kind == Tok::kStar || tok_.kind == Tok::kSlash) {
      const Token op = tok_;
      advance();
      const int b = unary();
      if (op.kind == Tok::kStar && a != 1 && b != 1) {
        throw ExprError("size mismatch: '*' needs a scalar operand, got sizes " + sizes(a, b),
                        op.column);
      }
      if (op.kind == Tok::kSlash && b != 1) {
        throw ExprError("size mismatch: '/' needs a scalar divisor, got sizes " + sizes(a, b),
                        op.column);
      }
      emit(op.kind == Tok::kStar ? ExprOp::kMul : ExprOp::kDiv, a, b);
      a = std::max(a, b);
    }
    return a;
  }

  int unary() {
    if (++nesting_ > kMaxNesting) {
      throw ExprError(
          "expression nested too deeply (more than " + std::to_string(kMaxNesting) + " levels)",
          tok_.column);
    }
    int size;
    if (tok_.kind == Tok::kMinus) {
      advance();
      size = unary();
      emit(ExprOp::kNeg, size);
    } else {
      size = primary();
    }
    --nesting_;
    return size;
  }

  int primary() {
    const Token t = tok_;
    switch (t.kind) {
      case Tok::kNumber:
        advance();
        push({ExprOp::kConst, 1, 0, t.number}, t.column);
        return 1;
      case Tok::kLParen: {
        advance();
        ++parens_;
        const int size = cond();
        --parens_;
        expect_close(Tok::kRParen, t);
        return postfix_index(size, t);
      }
      case Tok::kName:
        advance();
        if (const Function* f = find_function(t.text)) return postfix_index(call(*f, t), t);
        return name(t);
      default:
        throw ExprError("expected a number, a name or '(', found " + describe(t), t.column);
    }
  }

  // "(...)[i]" or "f(...)[i]": component i of a vector-valued result.
  int postfix_index(int size, const Token& t) {
    if (tok_.kind != Tok::kLBracket) return size;
    const Token open = tok_;
    advance();
    const Token index = tok_;
    if (index.kind != Tok::kNumber || !std::all_of(index.text.begin(), index.text.end(), is_digit)) {
      throw ExprError("an index must be a non-negative integer, found " + describe(index), index.column);
    }
    if (index.number >= size) {
      throw ExprError("index " + std::string(index.text) + " out of range for the value of size " +
                          std::to_string(size) + " starting at column " + std::to_string(t.column),
                      index.column);
    }
    advance();
    expect_close(Tok::kRBracket, open);
    program_.push_back({ExprOp::kIndex, static_cast<std::uint8_t>(size), 0, index.number});
    return 1;
  }

  void expect_close(Tok kind, const Token& open) {
    const std::string close = kind == Tok::kRParen ? "')'" : "']'";
    if (tok_.kind == Tok::kEnd) {
      throw ExprError("unbalanced " +
                          std::string(kind == Tok::kRParen ? "parenthesis" : "bracket") +
                          ": missing " + close + " for " + quote(open.text) + " at column " +
                          std::to_string(open.column),
                      tok_.column);
    }
    if (tok_.kind != kind) {
      throw ExprError("expected " + close + " to close " + quote(open.text) + " at column " +
                          std::to_string(open.column) + ", found " + describe(tok_),
                      tok_.column);
    }
    advance();
  }

  int name(const Token& t) {
    const std::optional<ExprBinding> b = resolve_ ? resolve_(t.text) : std::nullopt;
    if (!b) throw ExprError("unknown name " + quote(t.text), t.column);
    if (b->data == nullptr || b->count < 1) {
      throw ExprError("name " + quote(t.text) + " is bound to no values", t.column);
    }
    if (tok_.kind == Tok::kLBracket) {
      const Token open = tok_;
      advance();
      const Token index = tok_;
      if (index.kind != Tok::kNumber ||
          !std::all_of(index.text.begin(), index.text.end(), is_digit)) {
        throw ExprError("an index must be a non-negative integer, found " + describe(index),
                        index.column);
      }
      if (index.number >= b->count) {
        throw ExprError("index " + std::string(index.text) + " out of range for " + quote(t.text) +
                            " of size " + std::to_string(b->count),
                        index.column);
      }
      advance();
      expect_close(Tok::kRBracket, open);
      push({ExprOp::kLoad, 1, 0, 0.0, b->data + static_cast<int>(index.number)}, t.column);
      return 1;
    }
    if (b->count > Expression::kMaxSize) {
      throw ExprError(quote(t.text) + " has " + std::to_string(b->count) +
                          " values; vectors are limited to " +
                          std::to_string(Expression::kMaxSize) + " (index it instead)",
                      t.column);
    }
    push({ExprOp::kLoad, static_cast<std::uint8_t>(b->count), 0, 0.0, b->data}, t.column);
    return b->count;
  }

  int call(const Function& f, const Token& t) {
    const std::string fname = std::string(f.name) + "()";
    if (tok_.kind != Tok::kLParen) {
      throw ExprError(quote(t.text) + " is a function: expected '(' after it", t.column);
    }
    const Token open = tok_;
    advance();
    std::vector<int> args;
    ++parens_;
    if (tok_.kind != Tok::kRParen) {
      args.push_back(cond());
      while (tok_.kind == Tok::kComma) {
        advance();
        args.push_back(cond());
      }
    }
    --parens_;
    expect_close(Tok::kRParen, open);
    if (static_cast<int>(args.size()) != f.arity) {
      throw ExprError(fname + " takes " + std::to_string(f.arity) +
                          (f.arity == 1 ? " argument" : " arguments") + ", got " +
                          std::to_string(args.size()),
                      t.column);
    }
    const int a = args[0];
    const int b = f.arity == 2 ? args[1] : 0;
    switch (f.op) {
      case ExprOp::kMin:
      case ExprOp::kMax:
      case ExprOp::kDot:
        if (a != b) {
          throw ExprError(
              "size mismatch: " + fname + " needs arguments of equal size, got " + sizes(a, b),
              t.column);
        }
        break;
      case ExprOp::kRoll:
      case ExprOp::kPitch:
      case ExprOp::kYaw:
        if (a != 4) {
          throw ExprError("size mismatch: " + fname +
                              " needs a quaternion (w, x, y, z) of size 4, got size " +
                              std::to_string(a),
                          t.column);
        }
        break;
      case ExprOp::kBody:
      case ExprOp::kWorld:
        if (a != 4 || b != 3) {
          throw ExprError("size mismatch: " + fname +
                              " needs a quaternion (size 4) and a 3-vector, got sizes " + sizes(a, b),
                          t.column);
        }
        emit(f.op, a, b);
        return 3;
      case ExprOp::kAngle:
        if (a != 4 || b != 4) {
          throw ExprError("size mismatch: " + fname +
                              " needs two quaternions of size 4, got sizes " + sizes(a, b),
                          t.column);
        }
        break;
      default:
        break;
    }
    emit(f.op, a, b);
    const bool elementwise = f.op == ExprOp::kAbs || f.op == ExprOp::kSqrt ||
                             f.op == ExprOp::kWrap || f.op == ExprOp::kMin || f.op == ExprOp::kMax;
    return elementwise ? a : 1;
  }

  Lexer lex_;
  const ExprResolver& resolve_;
  Token tok_;
  std::vector<ExprInstr> program_;
  int depth_ = 0;
  int nesting_ = 0;
  int parens_ = 0;  // open parentheses around the token
 public:
  /// Expression::comparisons(): where each starts, its operator, its end.
  struct Span {
    std::size_t begin, op, end;
  };
  std::vector<Span> comparisons_;
};

// ZYX Tait-Bryan angles of q = (w, x, y, z). The forms below equal the usual
// unit-quaternion ones and also tolerate a slightly non-unit q.
double roll_of(const double* q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return std::atan2(2.0 * (w * x + y * z), w * w - x * x - y * y + z * z);
}
double pitch_of(const double* q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double s = 2.0 * (w * y - z * x) / (w * w + x * x + y * y + z * z);
  return std::asin(std::clamp(s, -1.0, 1.0));
}
double yaw_of(const double* q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return std::atan2(2.0 * (w * z + x * y), w * w + x * x - y * y - z * z);
}
// Angle of r = conj(p) q; atan2 is well conditioned near 0 where acos is not.
double angle_between(const double* p, const double* q) {
  const double rw = p[0] * q[0] + p[1] * q[1] + p[2] * q[2] + p[3] * q[3];
  const double rx = p[0] * q[1] - q[0] * p[1] - (p[2] * q[3] - p[3] * q[2]);
  const double ry = p[0] * q[2] - q[0] * p[2] - (p[3] * q[1] - p[1] * q[3]);
  const double rz = p[0] * q[3] - q[0] * p[3] - (p[1] * q[2] - p[2] * q[1]);
  return 2.0 * std::atan2(std::sqrt(rx * rx + ry * ry + rz * rz), std::fabs(rw));
}
double nan_min(double a, double b) {
  return std::isnan(a) || std::isnan(b) ? a + b : std::min(a, b);
}
double nan_max(double a, double b) {
  return std::isnan(a) || std::isnan(b) ? a + b : std::max(a, b);
}

// Applies a unary or binary op: `a` is the first operand and the result, `b`
// the second operand.
void apply(const ExprInstr& in, double* a, const double* b) noexcept {
  const int na = in.na;
  const int nb = in.nb;
  switch (in.op) {
    case ExprOp::kNeg:
      for (int i = 0; i < na; ++i) a[i] = -a[i];
      break;
    case ExprOp::kAdd:
      for (int i = 0; i < na; ++i) a[i] += b[i];
      break;
    case ExprOp::kSub:
      for (int i = 0; i < na; ++i) a[i] -= b[i];
      break;
    case ExprOp::kMul:
      if (na == 1) {
        const double s = a[0];
        for (int i = 0; i < nb; ++i) a[i] = s * b[i];
      } else {
        for (int i = 0; i < na; ++i) a[i] *= b[0];
      }
      break;
    case ExprOp::kDiv:
      for (int i = 0; i < na; ++i) a[i] /= b[0];
      break;
    case ExprOp::kAbs:
      for (int i = 0; i < na; ++i) a[i] = std::fabs(a[i]);
      break;
    case ExprOp::kSqrt:
      for (int i = 0; i < na; ++i) a[i] = std::sqrt(a[i]);
      break;
    case ExprOp::kWrap:
      for (int i = 0; i < na; ++i) a[i] = std::remainder(a[i], 2.0 * kPi);
      break;
    case ExprOp::kMin:
      for (int i = 0; i < na; ++i) a[i] = nan_min(a[i], b[i]);
      break;
    case ExprOp::kMax:
      for (int i = 0; i < na; ++i) a[i] = nan_max(a[i], b[i]);
      break;
    case ExprOp::kNorm: {
      double sum = 0.0;
      for (int i = 0; i < na; ++i) sum += a[i] * a[i];
      a[0] = std::sqrt(sum);
      break;
    }
    case ExprOp::kDot: {
      double sum = 0.0;
      for (int i = 0; i < na; ++i) sum += a[i] * b[i];
      a[0] = sum;
      break;
    }
    case ExprOp::kRoll:
      a[0] = roll_of(a);
      break;
    case ExprOp::kPitch:
      a[0] = pitch_of(a);
      break;
    case ExprOp::kYaw:
      a[0] = yaw_of(a);
      break;
    case ExprOp::kAngle:
      a[0] = angle_between(a, b);
      break;
    case ExprOp::kBody:
    case ExprOp::kWorld: {
      // v' = R v (world) or R^T v (body), R of the unit quaternion q = a:
      // v' = v + 2 w (u x v) + 2 u x (u x v), u = (x, y, z), w -> -w for R^T.
      const double w = in.op == ExprOp::kWorld ? a[0] : -a[0];
      const double ux = a[1], uy = a[2], uz = a[3];
      const double vx = b[0], vy = b[1], vz = b[2];
      const double cx = uy * vz - uz * vy, cy = uz * vx - ux * vz, cz = ux * vy - uy * vx;
      a[0] = vx + 2.0 * (w * cx + uy * cz - uz * cy);
      a[1] = vy + 2.0 * (w * cy + uz * cx - ux * cz);
      a[2] = vz + 2.0 * (w * cz + ux * cy - uy * cx);
      break;
    }
    case ExprOp::kIndex:
      a[0] = a[static_cast<int>(in.value)];
      break;
    case ExprOp::kLess:
      a[0] = a[0] < b[0] ? 1.0 : 0.0;
      break;
    case ExprOp::kLessEqual:
      a[0] = a[0] <= b[0] ? 1.0 : 0.0;
      break;
    case ExprOp::kGreater:
      a[0] = a[0] > b[0] ? 1.0 : 0.0;
      break;
    case ExprOp::kGreaterEqual:
      a[0] = a[0] >= b[0] ? 1.0 : 0.0;
      break;
    case ExprOp::kAnd:
      a[0] = std::isnan(a[0]) || std::isnan(b[0]) ? a[0] + b[0] : (a[0] != 0.0 && b[0] != 0.0 ? 1.0 : 0.0);
      break;
    case ExprOp::kOr:
      a[0] = std::isnan(a[0]) || std::isnan(b[0]) ? a[0] + b[0] : (a[0] != 0.0 || b[0] != 0.0 ? 1.0 : 0.0);
      break;
    case ExprOp::kConst:
    case ExprOp::kLoad:
      break;  // handled by evaluate()
  }
}

}  // namespace

Expression Expression::compile(std::string_view text, const ExprResolver& resolve) {
  Expression e;
  Parser parser(text, resolve);
  e.program_ = parser.parse();
  e.text_ = std::string(text);
  auto trimmed = [&](std::size_t from, std::size_t to) {
    std::string_view v = text.substr(from, to - from);
    while (!v.empty() && is_space(v.back())) v.remove_suffix(1);
    return std::string(v);
  };
  for (const auto& c : parser.comparisons_) e.comparisons_.push_back({trimmed(c.begin, c.end), trimmed(c.begin, c.op)});
  return e;
}

double Expression::evaluate() const noexcept {
  if (program_.empty()) return std::numeric_limits<double>::quiet_NaN();
  int sp = 0;  // entries in use
  for (const ExprInstr& in : program_) {
    switch (in.op) {
      case ExprOp::kConst:
        stack_[sp++][0] = in.value;
        break;
      case ExprOp::kLoad:
        std::copy_n(in.src, in.na, stack_[sp++].data());
        break;
      default: {
        const double* b = in.nb > 0 ? stack_[--sp].data() : nullptr;
        apply(in, stack_[sp - 1].data(), b);
        break;
      }
    }
  }
  return stack_[0][0];
}

}  // namespace omniexec
