// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// servo-id: reading and validating the log, and the fit (servo_id.hpp).

#include "servo_id.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string_view>
#include <utility>

namespace omniexec::servo_id {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// ServoModel clips to [alpha_min, alpha_max]; the fit does not clip.
constexpr double kNoClip = 1e6;
// Search box of the fit.
constexpr double kMinTau = 1e-4;  // s
constexpr double kMaxTau = 10.0;  // s
constexpr double kMinRate = 1e-2;  // rad/s
constexpr double kMaxRate = 1e4;   // rad/s (the vehicle file allows up to 1000)
// The rate limit counts as identified when the fitted model spends at least
// this many periods on it and fits better than without it by this factor.
constexpr std::int64_t kMinLimitedSamples = 5;
constexpr double kMinCostGain = 1e-3;

std::string num(double v, int digits = 6) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
  return buf;
}

// The shortest text that reads back as the same double (as log.csv writes it).
std::string exact(double v) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  return ec == std::errc() ? std::string(buf, end) : num(v, 17);
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma == std::string_view::npos ? line.npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

// "name [unit]" -> (name, unit); "name" -> (name, "").
std::pair<std::string_view, std::string_view> name_and_unit(std::string_view column) {
  const std::size_t open = column.rfind(" [");
  if (open == std::string_view::npos || column.back() != ']') return {column, {}};
  return {column.substr(0, open), column.substr(open + 2, column.size() - open - 3)};
}

std::string list_columns(const std::vector<std::string>& header) {
  std::string s;
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (i > 0) s += ", ";
    if (i == 24 && header.size() > 26) {
      s += "... (" + std::to_string(header.size() - 25) + " more), " + header.back();
      break;
    }
    s += "'" + header[i] + "'";
  }
  return s;
}

// Index of the column named `want`: the same text, or the same name with
// any unit ("t" and "t [s]" both find "t [s]" and "t [ms]"); -1 when none.
int find_column(const std::vector<std::string>& header, std::string_view want) {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == want) return static_cast<int>(i);
  }
  const std::string_view name = name_and_unit(want).first;
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (name_and_unit(header[i]).first == name) return static_cast<int>(i);
  }
  return -1;
}

// Servo indices i with a column <prefix>.<i> [unit]: index -> column.
std::map<int, int> find_prefixed(const std::vector<std::string>& header, std::string_view prefix) {
  std::map<int, int> out;
  for (std::size_t c = 0; c < header.size(); ++c) {
    const std::string_view name = name_and_unit(header[c]).first;
    if (name.size() <= prefix.size() + 1 || name.substr(0, prefix.size()) != prefix ||
        name[prefix.size()] != '.')
      continue;
    const std::string_view digits = name.substr(prefix.size() + 1);
    int i = 0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), i);
    if (ec == std::errc() && end == digits.data() + digits.size() && i >= 0)
      out.emplace(i, static_cast<int>(c));
  }
  return out;
}

void check_unit(const std::string& path, int line, const std::string& column,
                std::string_view expected) {
  const std::string_view unit = name_and_unit(column).second;
  if (!unit.empty() && unit != expected)
    throw LogError(path + ":" + std::to_string(line) + ": column '" + column + "' is in " +
                   std::string(unit) + "; servo-id reads " + std::string(expected) +
                   " (convert the log)");
}

// ------------------------------------------------------------- Nelder-Mead

template <int N>
using Point = std::array<double, N>;

// Deterministic Nelder-Mead (reflection 1, expansion 2, contraction 1/2,
// shrink 1/2) inside the box [lo, hi] (points are projected onto it).
template <int N, class F>
Point<N> nelder_mead(F&& f, Point<N> start, const Point<N>& step, const Point<N>& lo,
                     const Point<N>& hi, int budget, int& evals, double& best_value) {
  const int max_evals = evals + budget;
  auto project = [&](Point<N> p) {
    for (int i = 0; i < N; ++i) p[i] = std::clamp(p[i], lo[i], hi[i]);
    return p;
  };
  std::array<Point<N>, N + 1> x;
  std::array<double, N + 1> fx;
  x[0] = project(start);
  for (int i = 0; i < N; ++i) {
    x[i + 1] = x[0];
    x[i + 1][i] += step[i];
    if (x[i + 1][i] > hi[i]) x[i + 1][i] = x[0][i] - step[i];  // step inside the box
    x[i + 1] = project(x[i + 1]);
  }
  for (int i = 0; i <= N; ++i) {
    fx[i] = f(x[i]);
    ++evals;
  }
  auto order = [&]() {
    std::array<int, N + 1> idx;
    for (int i = 0; i <= N; ++i) idx[i] = i;
    std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return fx[a] < fx[b]; });
    std::array<Point<N>, N + 1> xs;
    std::array<double, N + 1> fs;
    for (int i = 0; i <= N; ++i) {
      xs[i] = x[idx[i]];
      fs[i] = fx[idx[i]];
    }
    x = xs;
    fx = fs;
  };
  while (evals < max_evals) {
    order();
    // Converged: the simplex is tiny relative to the step, and flat.
    double size = 0.0;
    for (int i = 1; i <= N; ++i)
      for (int j = 0; j < N; ++j) size = std::max(size, std::abs(x[i][j] - x[0][j]) / step[j]);
    if (size < 1e-7 || (fx[N] - fx[0]) <= 1e-14 * std::abs(fx[0]) + 1e-300) break;
    Point<N> c{};
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) c[j] += x[i][j] / N;
    auto along = [&](double t) {
      Point<N> p;
      for (int j = 0; j < N; ++j) p[j] = c[j] + t * (x[N][j] - c[j]);
      return project(p);
    };
    const Point<N> xr = along(-1.0);
    const double fr = f(xr);
    ++evals;
    if (fr < fx[0]) {
      const Point<N> xe = along(-2.0);
      const double fe = f(xe);
      ++evals;
      if (fe < fr) {
        x[N] = xe;
        fx[N] = fe;
      } else {
        x[N] = xr;
        fx[N] = fr;
      }
    } else if (fr < fx[N - 1]) {
      x[N] = xr;
      fx[N] = fr;
    } else {
      const bool outside = fr < fx[N];
      const Point<N> xc = along(outside ? -0.5 : 0.5);
      const double fc = f(xc);
      ++evals;
      if (fc < (outside ? fr : fx[N])) {
        x[N] = xc;
        fx[N] = fc;
      } else {
        for (int i = 1; i <= N; ++i) {
          for (int j = 0; j < N; ++j) x[i][j] = x[0][j] + 0.5 * (x[i][j] - x[0][j]);
          x[i] = project(x[i]);
          fx[i] = f(x[i]);
          ++evals;
        }
      }
    }
  }
  order();
  best_value = fx[0];
  return x[0];
}

// J(d, tau, R) over one trace.
struct Cost {
  const ServoTrace* trace;
  double period;
  double max_dead_time;
  double operator()(double d, double tau, double rate, std::int64_t* limited = nullptr,
                    double* max_error = nullptr) const {
    d = std::clamp(d, 0.0, max_dead_time);
    const std::vector<double> a =
        simulate(d, tau, rate, period, trace->command, trace->angle.front(), limited);
    double sum = 0.0;
    double worst = 0.0;
    for (std::size_t k = 1; k < a.size(); ++k) {
      const double e = a[k] - trace->angle[k];
      sum += e * e;
      worst = std::max(worst, std::abs(e));
    }
    if (max_error != nullptr) *max_error = worst;
    return std::isfinite(sum) ? sum : kInf;
  }
};

}  // namespace

// ------------------------------------------------------------------ the log

ServoLog read_log(const std::string& path, const LogColumns& columns, int servo) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw LogError(path + ": cannot open the log (no such file, or not readable)");
  ServoLog log;
  log.path = path;

  std::string line;
  int line_no = 0;
  std::vector<std::string> header;
  int header_line = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string_view t = trim(line);
    if (t.empty() || t.front() == '#') continue;
    for (const auto f : split(t)) header.emplace_back(f);
    header_line = line_no;
    break;
  }
  if (header.empty()) throw LogError(path + ": the log is empty (no header line)");
  const std::string where = path + ":" + std::to_string(header_line);

  const int time_col = find_column(header, columns.time);
  if (time_col < 0)
    throw LogError(where + ": no time column '" + columns.time + "'; columns found: " +
                   list_columns(header) + " (choose one with --time-column)");
  check_unit(path, header_line, header[static_cast<std::size_t>(time_col)], "s");
  const std::map<int, int> commands = find_prefixed(header, columns.command_prefix);
  const std::map<int, int> angles = find_prefixed(header, columns.angle_prefix);

  std::vector<int> wanted;
  if (servo >= 0) {
    for (const auto& [prefix, found] : {std::pair{&columns.command_prefix, &commands},
                                        std::pair{&columns.angle_prefix, &angles}}) {
      if (found->count(servo) == 0)
        throw LogError(where + ": no column '" + *prefix + "." + std::to_string(servo) +
                       "' (looked for '" + *prefix + "." + std::to_string(servo) + "' or '" +
                       *prefix + "." + std::to_string(servo) + " [rad]'); columns found: " +
                       list_columns(header));
    }
    wanted.push_back(servo);
  } else {
    for (const auto& [i, c] : commands) {
      if (angles.count(i) != 0) wanted.push_back(i);
    }
    if (wanted.empty())
      throw LogError(where + ": no servo has both a command column '" + columns.command_prefix +
                     ".<i>' and an angle column '" + columns.angle_prefix +
                     ".<i>'; columns found: " + list_columns(header));
  }
  struct Wanted {
    int servo;
    int command_col;
    int angle_col;
  };
  std::vector<Wanted> cols;
  for (const int i : wanted) {
    const int cc = commands.at(i);
    const int ac = angles.at(i);
    check_unit(path, header_line, header[static_cast<std::size_t>(cc)], "rad");
    check_unit(path, header_line, header[static_cast<std::size_t>(ac)], "rad");
    cols.push_back({i, cc, ac});
    ServoTrace trace;
    trace.servo = i;
    trace.command_column = header[static_cast<std::size_t>(cc)];
    trace.angle_column = header[static_cast<std::size_t>(ac)];
    log.servos.push_back(std::move(trace));
  }

  // Data rows: every used field present and finite; time strictly increasing.
  std::vector<int> time_lines;
  auto value = [&](const std::vector<std::string_view>& fields, int col, int at) {
    const std::string& name = header[static_cast<std::size_t>(col)];
    const std::string_view text = fields[static_cast<std::size_t>(col)];
    const std::string here = path + ":" + std::to_string(at) + ": column '" + name + "' (field " +
                             std::to_string(col + 1) + ")";
    if (text.empty()) throw LogError(here + " is empty: a missing value");
    double v = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || end != text.data() + text.size())
      throw LogError(here + ": '" + std::string(text) + "' is not a number");
    if (!std::isfinite(v))
      throw LogError(here + " is " + std::string(text) + ": a missing or non-finite value");
    return v;
  };
  while (std::getline(in, line)) {
    ++line_no;
    const std::string_view t = trim(line);
    if (t.empty() || t.front() == '#') continue;
    const std::vector<std::string_view> fields = split(t);
    if (fields.size() != header.size())
      throw LogError(path + ":" + std::to_string(line_no) + ": " + std::to_string(fields.size()) +
                     " fields, but the header (line " + std::to_string(header_line) + ") has " +
                     std::to_string(header.size()) + ": a missing value or a broken row");
    const double time = value(fields, time_col, line_no);
    if (!log.time.empty() && !(time > log.time.back()))
      throw LogError(path + ":" + std::to_string(line_no) + ": time " + exact(time) +
                     " s is not after the previous row's " + exact(log.time.back()) +
                     " s (line " + std::to_string(time_lines.back()) + "): the time column '" +
                     header[static_cast<std::size_t>(time_col)] + "' must increase");
    if (log.time.empty()) log.first_data_line = line_no;
    log.time.push_back(time);
    time_lines.push_back(line_no);
    for (std::size_t s = 0; s < cols.size(); ++s) {
      log.servos[s].command.push_back(value(fields, cols[s].command_col, line_no));
      log.servos[s].angle.push_back(value(fields, cols[s].angle_col, line_no));
    }
  }
  if (log.time.size() < kMinSamples)
    throw LogError(path + ": " + std::to_string(log.time.size()) +
                   " data rows; servo-id needs at least " + std::to_string(kMinSamples));

  // Uniform sampling: the model holds each command for one period.
  std::vector<double> steps(log.time.size() - 1);
  for (std::size_t k = 1; k < log.time.size(); ++k) steps[k - 1] = log.time[k] - log.time[k - 1];
  std::vector<double> sorted = steps;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
  log.period = sorted[sorted.size() / 2];
  for (std::size_t k = 0; k < steps.size(); ++k) {
    if (std::abs(steps[k] - log.period) > kMaxStepDeviation * log.period)
      throw LogError(path + ":" + std::to_string(time_lines[k + 1]) + ": time step " +
                     num(steps[k], 9) + " s (from " + exact(log.time[k]) + " s on line " +
                     std::to_string(time_lines[k]) + ") differs from the log's median step " +
                     num(log.period, 9) + " s by more than " +
                     num(100.0 * kMaxStepDeviation) +
                     " %: servo-id needs a uniformly sampled log (resample it)");
  }
  return log;
}

// ------------------------------------------------------------------ the fit

std::vector<double> simulate(double dead_time, double time_constant, double rate_limit,
                             double period, const std::vector<double>& command, double alpha0,
                             std::int64_t* limited) {
  omniquad::ServoParams p;
  p.alpha_min = -kNoClip;
  p.alpha_max = kNoClip;
  p.dead_time = dead_time;
  p.time_constant = time_constant;
  p.rate_limit = rate_limit;
  omniquad::ServoModel model;
  model.configure(p, period);  // throws omniexec::ConfigError for bad values
  model.reset(0.0, alpha0);
  std::vector<double> out(command.size());
  if (command.empty()) return out;
  out[0] = alpha0;
  std::int64_t on_limit = 0;
  double r_prev = alpha0;
  const double full_tick = 0.999 * rate_limit * period;
  for (std::size_t k = 0; k + 1 < command.size(); ++k) {
    const double t_k = static_cast<double>(k) * period;
    const double t_next = static_cast<double>(k + 1) * period;
    model.begin_tick(t_k, command[k]);
    model.advance(t_next);
    double alpha = 0.0, alpha_dot = 0.0, alpha_ddot = 0.0, r = 0.0;
    model.evaluate(t_next, alpha, alpha_dot, alpha_ddot, r);
    out[k + 1] = alpha;
    if (std::abs(r - r_prev) >= full_tick) ++on_limit;  // the setpoint ramped all period long
    r_prev = r;
  }
  if (limited != nullptr) *limited = on_limit;
  return out;
}

ServoFit fit_servo(const ServoLog& log, const ServoTrace& trace, const FitOptions& options) {
  const double T = log.period;
  const std::size_t n = trace.command.size();
  if (n < kMinSamples || trace.angle.size() != n)
    throw LogError(log.path + ": servo " + std::to_string(trace.servo) + ": " +
                   std::to_string(n) + " samples; servo-id needs at least " +
                   std::to_string(kMinSamples));
  if (!(options.max_dead_time >= 0.0) ||
      options.max_dead_time > (omniquad::kMaxDelaySamples - 2) * T)
    throw LogError("--max-dead-time " + num(options.max_dead_time) + " s must be in [0, " +
                   num((omniquad::kMaxDelaySamples - 2) * T) + "] s at this log's period " +
                   num(T) + " s");

  ServoFit fit;
  fit.servo = trace.servo;
  const auto [cmin, cmax] = std::minmax_element(trace.command.begin(), trace.command.end());
  fit.command_min = *cmin;
  fit.command_max = *cmax;
  if (!(*cmax > *cmin))
    throw LogError(log.path + ": column '" + trace.command_column + "' never changes (" +
                   num(*cmin, 9) + " rad on all " + std::to_string(n) +
                   " rows from line " + std::to_string(log.first_data_line) +
                   "): no command motion, nothing to identify");
  for (std::size_t k = 1; k < n; ++k)
    fit.max_angle_rate = std::max(fit.max_angle_rate, std::abs(trace.angle[k] - trace.angle[k - 1]) / T);
  if (!(fit.max_angle_rate > 0.0))
    throw LogError(log.path + ": column '" + trace.angle_column + "' never changes (" +
                   num(trace.angle.front(), 9) + " rad on all " + std::to_string(n) +
                   " rows) while the command moves: the servo did not respond");

  const Cost cost{&trace, T, options.max_dead_time};
  int evals = 0;

  // 1. Coarse grid: d in steps of max(T, d_max / 50), tau log-spaced over
  //    [max(T / 2, kMinTau), 1 s], R none or the largest angle rate seen.
  const double d_step = std::max(T, options.max_dead_time / 50.0);
  const int d_count = static_cast<int>(std::floor(options.max_dead_time / d_step + 1e-9)) + 1;
  constexpr int kTauCount = 14;
  const double tau_lo = std::max(0.5 * T, kMinTau);
  const double tau_hi = 1.0;
  const std::array<double, 2> rates{kInf, std::clamp(fit.max_angle_rate, kMinRate, kMaxRate)};
  struct GridBest {
    double value = kInf;
    double d = 0.0;
    double tau = 0.0;
  };
  std::array<GridBest, 2> grid;  // per rate
  for (std::size_t r = 0; r < rates.size(); ++r) {
    for (int i = 0; i < d_count; ++i) {
      for (int j = 0; j < kTauCount; ++j) {
        const double d = i * d_step;
        const double tau = tau_lo * std::pow(tau_hi / tau_lo, j / (kTauCount - 1.0));
        const double v = cost(d, tau, rates[r]);
        ++evals;
        if (v < grid[r].value) grid[r] = {v, d, tau};
      }
    }
  }

  // 2. Nelder-Mead without a rate limit, on (d, ln tau), from its grid best.
  const Point<2> lo2{0.0, std::log(kMinTau)};
  const Point<2> hi2{options.max_dead_time, std::log(kMaxTau)};
  const Point<2> step2{std::max(d_step, T), 0.3};
  auto f2 = [&](const Point<2>& x) { return cost(x[0], std::exp(x[1]), kInf); };
  double j_free = kInf;
  Point<2> x2 = nelder_mead<2>(f2, {grid[0].d, std::log(grid[0].tau)}, step2, lo2, hi2, 400, evals, j_free);
  x2 = nelder_mead<2>(f2, x2, {0.1 * step2[0], 0.03}, lo2, hi2, 300, evals, j_free);  // restart

  // 3. Nelder-Mead with a rate limit, on (d, ln tau, ln R), from the better
  //    grid start (R = 10 x the largest angle rate when "none" was better).
  const Point<3> lo3{0.0, std::log(kMinTau), std::log(kMinRate)};
  const Point<3> hi3{options.max_dead_time, std::log(kMaxTau), std::log(kMaxRate)};
  const Point<3> step3{std::max(d_step, T), 0.3, 0.3};
  auto f3 = [&](const Point<3>& x) { return cost(x[0], std::exp(x[1]), std::exp(x[2])); };
  Point<3> start3;
  if (grid[1].value <= grid[0].value) {
    start3 = {grid[1].d, std::log(grid[1].tau), std::log(rates[1])};
  } else {
    start3 = {x2[0], x2[1], std::log(std::clamp(10.0 * fit.max_angle_rate, kMinRate, kMaxRate))};
  }
  double j_limit = kInf;
  Point<3> x3 = nelder_mead<3>(f3, start3, step3, lo3, hi3, 600, evals, j_limit);
  x3 = nelder_mead<3>(f3, x3, {0.1 * step3[0], 0.03, 0.03}, lo3, hi3, 400, evals, j_limit);  // restart

  const double samples = static_cast<double>(n - 1);
  fit.rms_error_no_limit = std::sqrt(j_free / samples);
  std::int64_t limited = 0;
  double max_error = 0.0;
  const double j_check = cost(x3[0], std::exp(x3[1]), std::exp(x3[2]), &limited, &max_error);
  ++evals;
  fit.rate_limited_samples = limited;
  fit.rate_limit_identified =
      limited >= kMinLimitedSamples && j_check < (1.0 - kMinCostGain) * j_free;
  if (fit.rate_limit_identified || j_check < j_free) {
    fit.dead_time = std::clamp(x3[0], 0.0, options.max_dead_time);
    fit.time_constant = std::exp(x3[1]);
    fit.rms_error = std::sqrt(j_check / samples);
    fit.max_error = max_error;
  } else {
    fit.dead_time = std::clamp(x2[0], 0.0, options.max_dead_time);
    fit.time_constant = std::exp(x2[1]);
    fit.rms_error = fit.rms_error_no_limit;
    cost(x2[0], std::exp(x2[1]), kInf, nullptr, &fit.max_error);
    ++evals;
  }
  // Not identified: the servo moved at max_angle_rate without being held
  // back, so R is at least that (a lower bound, not a measurement).
  fit.rate_limit = fit.rate_limit_identified ? std::exp(x3[2]) : fit.max_angle_rate;
  fit.evaluations = evals;
  return fit;
}

// --------------------------------------------------------------- the report

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 == 1 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

std::string pad(std::string s, std::size_t n) {
  if (s.size() < n) s.append(n - s.size(), ' ');
  return s;
}

}  // namespace

std::string format_fits(const ServoLog& log, const std::vector<ServoFit>& fits,
                        const std::vector<std::string>& notes) {
  std::ostringstream o;
  const double T = log.period;
  o << "# omniexec-omniquad servo-id " << log.path << "\n";
  o << "# " << log.time.size() << " samples every " << num(T) << " s (" << num(1.0 / T)
    << " Hz), t = " << num(log.time.front()) << " .. " << num(log.time.back()) << " s\n";
  o << "# model: dead time -> rate limit -> first-order lag (omniquad::ServoModel), fitted by\n"
    << "# least squares on the angle: grid on dead time x time constant, then Nelder-Mead\n";
  for (const std::string& note : notes) o << "# note: " << note << "\n";
  for (const ServoFit& f : fits) {
    if (T > f.dead_time || T > 0.2 * f.time_constant) {
      o << "# note: the log's period " << num(T) << " s is coarse for servo " << f.servo
        << "'s lag (dead time " << num(f.dead_time, 3) << " s, time constant "
        << num(f.time_constant, 3) << " s): the model holds each command for one period, so "
        << "record at the rate the commands change (omniexec run: no record.rate, or the base "
        << "rate)\n";
      break;
    }
  }
  for (const ServoFit& f : fits) {
    const double range = f.command_max - f.command_min;
    o << "# servo " << f.servo << ": dead_time " << num(f.dead_time, 5) << " s, time_constant "
      << num(f.time_constant, 5) << " s, rate_limit " << num(f.rate_limit, 5) << " rad/s"
      << (f.rate_limit_identified ? "" : " (lower bound)") << "\n";
    o << "#   fit residual: rms " << num(f.rms_error, 3) << " rad, max " << num(f.max_error, 3)
      << " rad (" << num(100.0 * f.rms_error / range, 3) << " % of the command range "
      << num(range, 4) << " rad); " << f.evaluations << " model runs\n";
    if (f.rate_limit_identified) {
      o << "#   rate limit: on the limit for " << f.rate_limited_samples
        << " samples; without a limit the residual would be rms "
        << num(f.rms_error_no_limit, 3) << " rad\n";
    } else {
      o << "#   rate limit NOT identified: the log never drove the servo into it ("
        << f.rate_limited_samples << " samples on it, residual without a limit rms "
        << num(f.rms_error_no_limit, 3) << " rad); it is at least the fastest angle rate seen, "
        << num(f.max_angle_rate, 4) << " rad/s: keep the vehicle file's value if larger, or "
        << "log larger command steps\n";
    }
  }
  std::vector<double> d, tau, rate;
  double bound = 0.0;  // largest lower bound of the servos that did not identify R
  for (const ServoFit& f : fits) {
    d.push_back(f.dead_time);
    tau.push_back(f.time_constant);
    if (f.rate_limit_identified) {
      rate.push_back(f.rate_limit);
    } else {
      bound = std::max(bound, f.rate_limit);
    }
  }
  if (fits.size() > 1) {
    o << "# the block below holds the median over the " << fits.size() << " servos";
    if (!rate.empty() && rate.size() < fits.size())
      o << " (rate_limit: over the " << rate.size() << " that identified it)";
    o << "\n";
  }
  o << "servo:\n";
  o << pad("  dead_time: " + num(median(d), 4), 28) << "# s\n";
  if (!rate.empty()) {
    o << pad("  rate_limit: " + num(median(rate), 4), 28) << "# rad/s\n";
  } else {
    // Commented out: pasting the block keeps the vehicle file's value
    // instead of installing a lower bound as the limit.
    o << "  # rate_limit: not identified by this log, LOWER BOUND " << num(bound, 4)
      << " rad/s: keep the vehicle file's value\n";
  }
  o << pad("  time_constant: " + num(median(tau), 4), 28) << "# s, first-order lag after the rate limit\n";
  return o.str();
}

}  // namespace omniexec::servo_id
