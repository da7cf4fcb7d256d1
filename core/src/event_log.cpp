// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "event_log.hpp"

#include <cmath>

#include "omniexec/format.hpp"

namespace omniexec {

class EventLog::Sink final : public EventSink {
 public:
  Sink(EventLog& log, std::uint32_t source) : log_(&log), source_(source) {}
  bool emit(const Event& event) noexcept override { return log_->record(source_, event); }

 private:
  EventLog* log_;
  std::uint32_t source_;
};

EventLog::EventLog(std::size_t capacity, const std::int64_t* tick, const double* t)
    : records_(capacity), tick_(tick), t_(t) {}

EventLog::~EventLog() = default;

EventSink* EventLog::sink_for(const std::string& source) {
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (names_[i] == source) return sinks_[i].get();
  }
  names_.push_back(source);
  sinks_.push_back(std::make_unique<Sink>(*this, static_cast<std::uint32_t>(names_.size() - 1)));
  return sinks_.back().get();
}

bool EventLog::record(std::uint32_t source, const Event& event) noexcept {
  const std::size_t n = count_.load(std::memory_order_relaxed);
  if (n >= records_.size()) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  EventRecord& r = records_[n];
  r.tick = *tick_;
  r.t = *t_;
  r.source = source;
  r.event = event;
  // Null strings from a careless plugin read as "".
  for (const char** s : {&r.event.kind, &r.event.from, &r.event.to, &r.event.reason}) {
    if (*s == nullptr) *s = "";
  }
  count_.store(n + 1, std::memory_order_release);
  return true;
}

EventText EventLog::text(std::size_t i) const {
  const EventRecord& r = records_[i];
  EventText e;
  e.tick = r.tick;
  e.t = r.t;
  e.source = names_[r.source];
  e.kind = r.event.kind;
  e.from = r.event.from;
  e.to = r.event.to;
  e.reason = r.event.reason;
  e.value = r.event.value;
  e.code = r.event.code;
  return e;
}

std::string EventText::describe() const {
  std::string s = source + " " + kind + " " + from + " -> " + to;
  if (!reason.empty() || !std::isnan(value)) {
    s += " (" + reason;
    if (!std::isnan(value)) s += (reason.empty() ? "" : ", ") + format_double(value);
    s += ")";
  }
  return s;
}

const char* EventLog::csv_header() { return "tick,t,source,kind,from,to,reason,value,code\n"; }

std::string EventLog::csv_line(const EventText& e) {
  // The strings come from plugins: keep the CSV well-formed whatever they hold.
  auto field = [](const std::string& s) {
    std::string out;
    for (char c : s) out += (c == ',' || c == '\n' || c == '\r' || c == '"') ? '_' : c;
    return out;
  };
  return std::to_string(e.tick) + "," + format_double(e.t) + "," + field(e.source) + "," + field(e.kind) + "," +
         field(e.from) + "," + field(e.to) + "," + field(e.reason) + "," + format_double(e.value) + "," +
         std::to_string(e.code) + "\n";
}

}  // namespace omniexec
