// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// Small core units: the signal table, the timing histogram, the recorder
// ring, the JSON writer, derived seeds.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "json.hpp"
#include "omniexec/plugin.hpp"
#include "recorder.hpp"
#include "support.hpp"
#include "timing.hpp"

namespace omniexec {
namespace {

TEST(Signals, TableDescribesEveryFieldInOrder) {
  const SignalTypeInfo& s = signal_type_info(SignalType::State);
  EXPECT_STREQ(s.name, "state");
  EXPECT_EQ(s.doubles, 13u);
  ASSERT_EQ(s.fields.size(), 4u);
  EXPECT_STREQ(s.fields[2].name, "v_WB_W");
  EXPECT_EQ(s.fields[2].offset, 7);
  EXPECT_STREQ(s.fields[2].unit, "m/s");
  EXPECT_STREQ(s.fields[2].frame, "W");
  // Offsets match the C++ layout.
  State st;
  EXPECT_EQ(reinterpret_cast<double*>(&st) + s.fields[2].offset, &st.v_WB_W[0]);
  const SignalTypeInfo& a = signal_type_info(SignalType::ActuatorCommand);
  ActuatorCommand ac;
  EXPECT_EQ(reinterpret_cast<double*>(&ac) + find_field(a, "count")->offset, &ac.count);
  EXPECT_EQ(find_signal_type("wrench")->type, SignalType::Wrench);
  EXPECT_EQ(find_signal_type("nope"), nullptr);
  char buf[8];
  EXPECT_EQ(component_name(*find_field(s, "q_WB"), 0, buf), "w");
  EXPECT_EQ(component_name(*find_field(a, "omega"), 7, buf), "7");
  for (const auto& t : all_signal_types()) {
    for (const auto& f : t.fields) {
      EXPECT_NE(std::string(f.unit), "") << t.name << "." << f.name;
      EXPECT_NE(std::string(f.frame), "") << t.name << "." << f.name;
      EXPECT_NE(std::string(f.doc), "") << t.name << "." << f.name;
    }
  }
}

TEST(Histogram, ExactStatsAndBinnedQuantiles) {
  Histogram h;
  EXPECT_EQ(h.quantile(0.5), 0);
  for (int i = 1; i <= 1000; ++i) h.record(i * 100);  // 100 ns .. 100 us
  EXPECT_EQ(h.count(), 1000);
  EXPECT_EQ(h.min(), 100);
  EXPECT_EQ(h.max(), 100000);
  EXPECT_DOUBLE_EQ(h.mean(), 50050.0);
  // Quantiles are bin upper edges: within one bin (1/32 of the octave's
  // start, at most 3.2 %) above the exact value, never below it.
  for (double q : {0.5, 0.9, 0.99}) {
    const double exact = q * 100000.0;
    EXPECT_GE(h.quantile(q), exact) << q;
    EXPECT_LE(h.quantile(q), exact * 1.032) << q;
  }
  // Every value is counted in exactly one bin.
  std::int64_t in_bins = 0;
  for (int b = 0; b < Histogram::kBins; ++b) in_bins += h.bin_count(b);
  EXPECT_EQ(in_bins, h.count());
  const int b50 = Histogram::bin_of(50000);  // a 1024 ns wide bin: 10 or 11 of the values
  int expected = 0;
  for (int i = 1; i <= 1000; ++i) expected += Histogram::bin_of(i * 100) == b50;
  EXPECT_EQ(h.bin_count(b50), expected);
  EXPECT_GE(expected, 10);
  EXPECT_EQ(h.quantile(1.0), 100000);
  h.record(-5);  // clamped to 0
  EXPECT_EQ(h.min(), 0);
}

TEST(Histogram, BinsAreContiguousAndMonotonic) {
  for (std::int64_t v = 0; v < 100000; v += 7) {
    const int b = Histogram::bin_of(v);
    EXPECT_LE(v, Histogram::bin_upper(b)) << v;
    if (b > 0) {
      EXPECT_GT(v, Histogram::bin_upper(b - 1)) << v;
    }
  }
  EXPECT_EQ(Histogram::bin_of(std::int64_t{1} << 62), Histogram::kBins - 1);
}

TEST(RowRing, FifoAndFull) {
  RowRing ring(2, 3);
  double row[2] = {1, 2};
  EXPECT_TRUE(ring.push(row));
  row[0] = 3;
  EXPECT_TRUE(ring.push(row));
  EXPECT_TRUE(ring.push(row));
  EXPECT_FALSE(ring.push(row));  // full: nothing written
  EXPECT_EQ(ring.size(), 3u);
  double out[2];
  EXPECT_TRUE(ring.pop(out));
  EXPECT_EQ(out[0], 1);
  EXPECT_TRUE(ring.push(row));
  int n = 0;
  while (ring.pop(out)) ++n;
  EXPECT_EQ(n, 3);
  EXPECT_FALSE(ring.pop(out));
}

TEST(Recorder, WritesHeaderAndEveryRowInOrder) {
  const auto dir = test::temp_dir("recorder");
  {
    Recorder rec((dir / "log.csv").string(), {"t [s]", "x [m]"}, 8);
    for (int i = 0; i < 1000; ++i) {
      double* row = nullptr;
      while ((row = rec.begin_row()) == nullptr) std::this_thread::yield();
      row[0] = i * 0.5;
      row[1] = i == 3 ? std::nan("") : 1.0 / 3.0;
      rec.commit_row();
    }
    EXPECT_TRUE(rec.close());
    EXPECT_EQ(rec.rows_written(), 1000u);
  }
  const auto rows = test::lines(test::read_file(dir / "log.csv"));
  ASSERT_EQ(rows.size(), 1001u);
  EXPECT_EQ(rows[0], "t [s],x [m]");
  EXPECT_EQ(rows[1], "0,0.3333333333333333");  // shortest round-trip text
  EXPECT_EQ(rows[4], "1.5,nan");
  EXPECT_EQ(rows[1000], "499.5,0.3333333333333333");
  EXPECT_THROW(Recorder("/nonexistent/dir/log.csv", {"t"}, 4), std::runtime_error);
}

TEST(Json, WritesNestedValuesAndEscapes) {
  JsonWriter j;
  j.begin_object().value("a", 1.5).value("s", "q\"\n").begin_array("v").value("", std::int64_t{2});
  j.end_array().value("nan", std::nan("")).end_object();
  EXPECT_EQ(j.str(), "{\n  \"a\": 1.5,\n  \"s\": \"q\\\"\\n\",\n  \"v\": [\n    2\n  ],\n  \"nan\": null\n}\n");
}

TEST(Seeds, StreamSeedsAreStableAndDistinct) {
  ConfigContext a;
  a.instance = "plant";
  a.seed = 42;
  ConfigContext b = a;
  EXPECT_EQ(a.stream_seed("noise"), b.stream_seed("noise"));
  EXPECT_NE(a.stream_seed("noise"), a.stream_seed("wind"));
  b.seed = 43;
  EXPECT_NE(a.stream_seed("noise"), b.stream_seed("noise"));
  b = a;
  b.instance = "controller";
  EXPECT_NE(a.stream_seed("noise"), b.stream_seed("noise"));
}

}  // namespace
}  // namespace omniexec
