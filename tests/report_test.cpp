// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The run report through the real binary: every `omniexec run` writes
// OUT/report.html naming every expectation and metric, with every PNG in
// OUT/plots/ (valid PNG files, the timing histograms among them);
// --no-plots draws none and the page shows none (tools/omniexec/html_report.cpp).
#include <gtest/gtest.h>

#include "support.hpp"

namespace omniexec {
namespace {

namespace fs = std::filesystem;

std::string scenario() {
  return "name: report\ndescription: a relay & a <plant>\nduration: 0.5\nrate: 1000\nseed: 7\n"
         "plant: {plugin: integrator, remap: {u: rate_cmd}}\n"
         "signals:\n  v: {type: scalar, init: {value: 1}}\n"
         "tasks:\n"
         "  a: {plugin: relay, params: {mass: 1}, remap: {in: v, out: rate_cmd, steps: sa}}\n"
         "record: {rate: 100}\n"
         "timeline:\n  - {at: 0.2, set: {v.value: 3}}\n"
         "expect:\n"
         "  - {name: final_x_small, metric: x.value, stat: final, below: 10}\n"
         "  - {name: final_x_too_strict, metric: x.value, stat: final, below: 1}\n"
         "metrics:\n  - {name: peak_rate, metric: rate_cmd.value, stat: max}\n"
         "plots:\n  - {name: xplot, title: x, ylabel: m, series: [{column: x.value}]}\n"
         "  - {name: uplot, title: u, ylabel: '1', series: [{column: rate_cmd.value}]}\n";
}

const std::string kPngSignature("\x89PNG\r\n\x1a\n", 8);

TEST(Report, HtmlNamesEveryExpectationAndShowsEveryPng) {
  const auto dir = test::temp_dir("report_run");
  const std::string s = test::write_file(dir / "s.yaml", scenario());
  auto r = test::run_cli({"run", s, "--out", (dir / "out").string(), "--quiet"}, "report");
  ASSERT_EQ(r.code, 1) << r.out << r.err;  // final_x_too_strict fails
  const std::string page = test::read_file(dir / "out" / "report.html");
  ASSERT_FALSE(page.empty());
  EXPECT_EQ(page.substr(0, 15), "<!DOCTYPE html>");
  EXPECT_NE(page.find("</html>"), std::string::npos);
  EXPECT_NE(page.find("report: <span class=\"bad\">FAILED</span>"), std::string::npos) << page;
  EXPECT_NE(page.find("a relay &amp; a &lt;plant&gt;"), std::string::npos);  // escaped
  EXPECT_NE(page.find("<td>final_x_small</td>"), std::string::npos);
  EXPECT_NE(page.find("<td>final_x_too_strict</td>"), std::string::npos);
  EXPECT_NE(page.find("<tr class=\"pass\"><td>final_x_small</td>"), std::string::npos);
  EXPECT_NE(page.find("<tr class=\"fail\"><td>final_x_too_strict</td>"), std::string::npos);
  EXPECT_NE(page.find("<td>peak_rate</td>"), std::string::npos);
  EXPECT_NE(page.find("<td>a</td><td>relay</td>"), std::string::npos);  // timing table row
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(dir / "out" / "plots")) {
    if (e.path().extension() != ".png") continue;
    ++pngs;
    const std::string data = test::read_file(e.path());
    EXPECT_GT(data.size(), 1000u) << e.path();
    EXPECT_EQ(data.substr(0, 8), kPngSignature) << e.path();
    EXPECT_EQ(test::png_problem(data, 1000, 520), "") << e.path();  // gnuplot's pngcairo size 1000,520
    EXPECT_NE(page.find("<img src=\"plots/" + e.path().filename().string() + "\""), std::string::npos)
        << e.path().filename();
  }
  EXPECT_EQ(pngs, 3);  // xplot, uplot and the timing histograms
  EXPECT_TRUE(fs::exists(dir / "out" / "plots" / "timing.png"));
}

TEST(Report, NoPlotsSkipsThePngsAndTheImages) {
  const auto dir = test::temp_dir("report_no_plots");
  const std::string s = test::write_file(dir / "s.yaml", scenario());
  auto r = test::run_cli({"run", s, "--out", (dir / "out").string(), "--quiet", "--no-plots"}, "report");
  ASSERT_EQ(r.code, 1) << r.err;
  const std::string page = test::read_file(dir / "out" / "report.html");
  EXPECT_NE(page.find("<td>final_x_too_strict</td>"), std::string::npos);
  EXPECT_EQ(page.find("<img"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "out" / "plots" / "xplot.png"));
  EXPECT_FALSE(fs::exists(dir / "out" / "plots" / "timing.png"));
  EXPECT_TRUE(fs::exists(dir / "out" / "log.csv"));
}

}  // namespace
}  // namespace omniexec
