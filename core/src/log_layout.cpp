// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "log_layout.hpp"

#include <algorithm>
#include <cmath>

#include "omniexec/format.hpp"

namespace omniexec {

LogLayout::LogLayout(const Scenario& scenario, const SignalGraph& graph) {
  const RecordConfig& rec = scenario.record;
  const double rate = rec.rate_hz > 0 ? rec.rate_hz : scenario.rate_hz;
  divisor_ = rate_divisor(scenario.rate_hz, rate);
  if (divisor_ == 0) {
    rec.rate_src.fail("record rate " + format_double(rate) + " Hz does not divide the base rate " +
                      format_double(scenario.rate_hz) + " Hz");
  }
  std::vector<Located<std::string>> names = rec.signals;
  if (names.empty()) {
    for (const auto& s : graph.slots()) {
      if (!s.internal()) names.push_back({s.name, rec.src});
    }
    std::sort(names.begin(), names.end(),
              [](const Located<std::string>& a, const Located<std::string>& b) { return a.value < b.value; });
  }
  columns_.push_back("t [s]");
  for (const auto& name : names) {
    const SignalSlot* s = graph.find(name.value);
    if (s == nullptr) name.src.fail("no signal named '" + name.value + "' (signals: " + graph.signal_list() + ")");
    const SignalTypeInfo& info = signal_type_info(s->type);
    spans_.push_back({s->offset, info.doubles});
    for (const auto& f : info.fields) {
      char buf[8];
      for (int c = 0; c < f.count; ++c) {
        std::string col = s->name + "." + f.name;
        if (f.count > 1) col += "." + std::string(component_name(f, c, buf));
        col += std::string(" [") + f.unit + "]";
        columns_.push_back(col);
      }
    }
  }
  for (const auto& dv : scenario.derived) columns_.push_back("derived." + dv.name + " [" + dv.unit + "]");
  // Every plot series names a logged column.
  for (const auto& p : scenario.plots) {
    for (const auto& se : p.series) {
      const bool found = std::any_of(columns_.begin(), columns_.end(), [&](const std::string& c) {
        return c.substr(0, c.rfind(" [")) == se.column;
      });
      if (!found) {
        se.column_src.fail("no log column '" + se.column +
                           "' (columns are signal.field.component as in log.csv's header, without the unit; "
                           "record the signal, or add a derived: expression)");
      }
    }
  }
}

void LogLayout::write_row(double* row, double t, const double* bus, const std::vector<double>& derived) const noexcept {
  *row++ = t;
  for (const Span& s : spans_) {
    std::copy(bus + s.offset, bus + s.offset + s.n, row);
    row += s.n;
  }
  std::copy(derived.begin(), derived.end(), row);
}

}  // namespace omniexec
