// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// After a run: OUT/report.html, one self-contained page (images referenced
// relatively from OUT/plots/) with the summary, the expectations with
// pass/fail, the metrics, the per-task timing table and every PNG in
// OUT/plots/; and OUT/plots/timing.png, the timing histograms (gnuplot).
#include "html_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "commands.hpp"
#include "executive.hpp"
#include "gnuplot.hpp"
#include "scenario.hpp"

namespace omniexec::cli {
namespace fs = std::filesystem;

namespace {

std::string html(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}


std::string num(double v, const char* fmt = "%.6g") {
  if (std::isnan(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

std::string us(std::int64_t ns) { return num(static_cast<double>(ns) / 1000.0, "%.2f"); }

}  // namespace

bool write_timing_plot(const RunSummary& r, const fs::path& out, std::string& error) {
  std::error_code ec;
  fs::create_directories(out / "plots", ec);
  std::ostringstream data, plot;
  int block = 0;
  for (const auto& t : r.timing) {
    const Histogram& h = t.histogram;
    if (h.count() == 0) continue;
    data << "# " << t.name << "\n";
    const int first = Histogram::bin_of(h.min()), last = Histogram::bin_of(h.max());
    for (int b = first; b <= last; ++b) {
      const std::int64_t hi = Histogram::bin_upper(b);
      const std::int64_t n = h.bin_count(b);
      // x: the bin's upper edge in us; y: the fraction of calls in the bin.
      data << num(static_cast<double>(std::max<std::int64_t>(hi, 1)) / 1000.0) << " "
           << num(static_cast<double>(n) / static_cast<double>(h.count())) << "\n";
    }
    data << "\n\n";
    plot << (block ? ", " : "") << "D index " << block << " using 1:2 with steps lw 1.5 title "
         << gnuplot_quote(t.name + (t.plugin.empty() ? "" : " (" + t.plugin + ")"));
    ++block;
  }
  if (block == 0) return true;
  const fs::path dat = out / "plots" / "timing.dat";
  if (!write_file_atomic(dat, data.str(), error)) return false;
  // gnuplot runs in OUT/plots: file names relative to it.
  std::ostringstream script;
  script << "set terminal pngcairo size 1000,520 noenhanced\n"
         << "set output 'timing.png'\n"
         << "set title 'compute time per call (histogram, log-binned)'\n"
         << "set logscale x\nset logscale y\nset grid\nset key outside right\n"
         << "set xlabel 'time per call [us]'\nset ylabel 'fraction of calls'\n"
         << "D = 'timing.dat'\nplot " << plot.str() << "\n";
  return run_gnuplot(out / "plots", out / "plots" / "timing.gp", script.str(), error) &&
         png_complete(out / "plots" / "timing.png", error);
}

bool write_html_report(const Scenario& s, const RunSummary& r, const fs::path& out, bool with_plots,
                       std::string& error) {
  std::ostringstream o;
  const char* status = outcome_word(r);
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>omniexec: "
    << html(s.name) << " " << status << "</title>\n<style>\n"
    << "body{font-family:sans-serif;margin:2em;max-width:1100px}"
    << "table{border-collapse:collapse;margin:0.5em 0 1.5em}"
    << "td,th{border:1px solid #bbb;padding:3px 8px;text-align:right}"
    << "td:first-child,th:first-child{text-align:left}"
    << ".pass{background:#d4f4d4}.fail{background:#f8d0d0}"
    << ".ok{color:#080}.bad{color:#b00}img{max-width:100%;border:1px solid #ddd;margin:0.5em 0}"
    << "code{background:#f3f3f3}\n</style></head><body>\n";
  o << "<h1>" << html(s.name) << ": <span class=\"" << (r.ok ? "ok" : "bad") << "\">" << status
    << "</span></h1>\n";
  if (!s.description.empty()) o << "<p>" << html(s.description) << "</p>\n";
  if (!r.error.empty()) o << "<p class=\"bad\">error: " << html(r.error) << "</p>\n";
  for (const auto& e : r.output_errors) o << "<p class=\"bad\">not written: " << html(e) << "</p>\n";
  o << "<table>\n"
    << "<tr><td>simulated</td><td>" << num(r.sim_time_s) << " s</td></tr>\n"
    << "<tr><td>wall time</td><td>" << num(r.wall_time_s, "%.3f") << " s ("
    << num(r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0, "%.1f") << "x real time)</td></tr>\n"
    << "<tr><td>ticks</td><td>" << r.ticks << " at " << num(s.rate_hz) << " Hz</td></tr>\n"
    << "<tr><td>clock</td><td>" << html(r.clock) << "</td></tr>\n"
    << "<tr><td>seed</td><td>" << s.seed << "</td></tr>\n";
  if (r.paced) {
    o << "<tr><td>deadline misses</td><td>" << r.deadline_misses << "</td></tr>\n"
      << "<tr><td>releases skipped</td><td>" << r.skipped_releases << "</td></tr>\n";
  }
  o << "<tr><td>log</td><td>" << (r.log_path.empty() ? std::string("none") : "<a href=\"log.csv\">log.csv</a>")
    << " (" << r.log_rows << " rows), <a href=\"summary.json\">summary.json</a></td></tr>\n</table>\n";

  o << "<h2>Expectations</h2>\n";
  if (r.expectations.empty()) {
    o << "<p>none</p>\n";
  } else {
    o << "<table><tr><th>name</th><th>metric</th><th>stat</th><th>measured</th><th>bound</th>"
         "<th>limit</th><th>result</th></tr>\n";
    for (const auto& e : r.expectations) {
      const auto& c = e.config;
      o << "<tr class=\"" << (e.pass ? "pass" : "fail") << "\"><td>" << html(c.name) << "</td><td><code>"
        << html(c.timing.empty() ? c.metric : "timing " + c.timing) << "</code></td><td>" << html(to_string(c.stat))
        << "</td><td>" << num(e.measured) << "</td><td>"
        << (c.bound == ExpectationConfig::Bound::kBelow ? "below" : c.bound == ExpectationConfig::Bound::kAbove ? "above" : "-")
        << "</td><td>" << num(c.limit) << "</td><td>" << (e.pass ? "pass" : "FAIL") << "</td></tr>\n";
    }
    o << "</table>\n";
  }
  if (!r.metrics.empty()) {
    o << "<h2>Metrics</h2>\n<table><tr><th>name</th><th>metric</th><th>stat</th><th>value</th></tr>\n";
    for (const auto& e : r.metrics) {
      o << "<tr><td>" << html(e.config.name) << "</td><td><code>" << html(e.config.metric) << "</code></td><td>"
        << html(to_string(e.config.stat)) << "</td><td>" << num(e.measured) << "</td></tr>\n";
    }
    o << "</table>\n";
  }
  o << "<h2>Timing per call [us]</h2>\n<table><tr><th>task</th><th>plugin</th><th>rate [Hz]</th>"
       "<th>count</th><th>mean</th><th>p50</th><th>p99</th><th>max</th></tr>\n";
  for (const auto& t : r.timing) {
    const Histogram& h = t.histogram;
    o << "<tr><td>" << html(t.name) << "</td><td>" << html(t.plugin) << "</td><td>"
      << (t.rate_hz > 0 ? num(t.rate_hz) : std::string("-")) << "</td><td>" << h.count() << "</td><td>"
      << num(h.mean() / 1000.0, "%.2f") << "</td><td>" << us(h.quantile(0.5)) << "</td><td>"
      << us(h.quantile(0.99)) << "</td><td>" << us(h.max()) << "</td></tr>\n";
  }
  o << "</table>\n<p>Quantiles are bin upper edges of the log-binned histograms (about 9 % "
       "resolution); wall-clock values, not reproducible between runs.</p>\n";
  if (with_plots) {
    std::vector<std::string> pngs;
    std::error_code ec;
    if (fs::is_directory(out / "plots", ec)) {
      for (const auto& e : fs::directory_iterator(out / "plots", ec)) {
        if (e.path().extension() == ".png") pngs.push_back(e.path().filename().string());
      }
    }
    std::sort(pngs.begin(), pngs.end());
    o << "<h2>Plots</h2>\n";
    if (pngs.empty()) o << "<p>none (no plots: section in the scenario, or gnuplot missing)</p>\n";
    for (const auto& p : pngs) {
      o << "<h3>" << html(p.substr(0, p.size() - 4)) << "</h3>\n<img src=\"plots/" << html(p)
        << "\" alt=\"" << html(p) << "\">\n";
    }
  }
  o << "</body></html>\n";
  return write_file_atomic(out / "report.html", o.str(), error);
}

}  // namespace omniexec::cli
