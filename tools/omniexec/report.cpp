// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// After a run: the scenario's tables (metrics arranged as CSV and markdown)
// and plots (log columns against t, drawn by gnuplot).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "commands.hpp"
#include "omniexec/format.hpp"
#include "executive.hpp"
#include "gnuplot.hpp"

namespace omniexec::cli {
namespace fs = std::filesystem;

namespace {

std::string cell_name(const TableConfig& t, const std::string& row, const std::string& col) {
  std::string name = t.cell;
  for (auto [pat, val] : {std::pair<std::string, std::string>{"{row}", row}, {"{column}", col}}) {
    for (auto pos = name.find(pat); pos != std::string::npos; pos = name.find(pat)) {
      name.replace(pos, pat.size(), val);
    }
  }
  return name;
}

double measured(const RunSummary& r, const std::string& name) {
  for (const auto* list : {&r.metrics, &r.expectations}) {
    for (const auto& e : *list) {
      if (e.config.name == name) return e.measured;
    }
  }
  return std::nan("");
}

std::string format(const std::string& fmt, double v) {
  if (std::isnan(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt.c_str(), v);
  return buf;
}


}  // namespace

bool write_tables(const Scenario& s, const RunSummary& r, const fs::path& out, std::string& error) {
  for (const auto& t : s.tables) {
    std::ostringstream csv, md;
    csv << t.name;
    for (const auto& c : t.columns) csv << "," << c;
    csv << "\n";
    if (!t.title.empty()) md << "**" << t.title << "**\n\n";
    md << "| |";
    for (const auto& c : t.columns) md << " " << c << " |";
    md << "\n|---|";
    for (std::size_t i = 0; i < t.columns.size(); ++i) md << "---:|";
    md << "\n";
    for (const auto& row : t.rows) {
      csv << row;
      md << "| **" << row << "** |";
      for (const auto& col : t.columns) {
        const double v = measured(r, cell_name(t, row, col));
        csv << "," << format_double(v);
        md << " " << format(t.format, v) << " |";
      }
      csv << "\n";
      md << "\n";
    }
    if (!write_file_atomic(out / (t.name + ".csv"), csv.str(), error) ||
        !write_file_atomic(out / (t.name + ".md"), md.str(), error)) {
      return false;
    }
  }
  return true;
}

bool write_plots(const Scenario& s, const std::vector<std::string>& columns, const fs::path& out,
                 std::string& error) {
  if (s.plots.empty()) return true;
  const fs::path log = out / "log.csv";
  if (!fs::exists(log)) {
    error = "plots need the log, but " + log.string() + " was not written";
    return false;
  }
  std::error_code ec;
  fs::create_directories(out / "plots", ec);
  // gnuplot runs in OUT/plots, so the script names files relative to it and
  // holds no path; scenario text appears only as quoted strings.
  std::ostringstream script;
  script << "set terminal pngcairo size 1000,520 noenhanced\n"
         << "set datafile separator ','\nset grid\nset key outside right\nset xlabel 't [s]'\n";
  for (const auto& p : s.plots) {
    script << "set output " << gnuplot_quote(p.name + ".png") << "\n";
    script << "set title " << gnuplot_quote(p.title.empty() ? p.name : p.title) << "\n";
    script << "set ylabel " << gnuplot_quote(p.ylabel) << "\n";
    if (p.t1 > p.t0) {
      script << "set xrange [" << format_double(p.t0) << ":" << format_double(p.t1) << "]\n";
    } else {
      script << "set xrange [*:*]\n";
    }
    script << "plot ";
    for (std::size_t i = 0; i < p.series.size(); ++i) {
      const auto& se = p.series[i];
      std::size_t col = 0;
      for (std::size_t c = 0; c < columns.size(); ++c) {
        if (columns[c].substr(0, columns[c].rfind(" [")) == se.column) col = c + 1;
      }
      const char* with = se.style == "points" ? "points pt 7 ps 0.3"
                         : se.style == "dotted" ? "lines dt 3 lw 2"
                         : se.style == "dashed" ? "lines dt 2 lw 1.5"
                                                : "lines lw 1.5";
      script << (i ? ", " : "") << "'../log.csv' using 1:" << col << " every ::1 with " << with
             << " title " << gnuplot_quote(se.label);
    }
    script << "\n";
  }
  if (!run_gnuplot(out / "plots", out / "plots" / "plots.gp", script.str(), error)) return false;
  for (const auto& p : s.plots) {
    if (!png_complete(out / "plots" / (p.name + ".png"), error)) return false;
  }
  return true;
}

}  // namespace omniexec::cli
