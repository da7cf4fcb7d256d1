// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "timeline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace omniexec {

std::int64_t tick_at(double t, double rate) {
  // Times past any run (a run has at most 2^53 ticks) map to a tick that is
  // never reached, without overflowing the conversion.
  const double k = std::ceil(t * rate - 1e-6);
  return k < 9.1e18 ? static_cast<std::int64_t>(k) : std::numeric_limits<std::int64_t>::max();
}

Timeline::Timeline(const Scenario& scenario, SignalGraph& graph) {
  std::size_t order = 0;
  for (const auto& ev : scenario.timeline) {
    Event rt;
    rt.tick = tick_at(ev.at, scenario.rate_hz);
    rt.order = order++;
    switch (ev.kind) {
      case TimelineEvent::Kind::kSwap:
        rt.kind = Event::Kind::kSwap;
        rt.swap = graph.swaps()[ev.swap].get();
        rt.target = rt.swap->target;
        events_.push_back(rt);
        break;
      case TimelineEvent::Kind::kSet: {
        std::vector<SetOp> ops;
        for (const auto& a : ev.sets) {
          const SignalSlot* s = graph.find(a.signal);
          const FieldInfo* f = find_field(signal_type_info(s->type), a.field);
          ops.push_back(SetOp{graph.bus() + s->offset + f->offset + a.first, a.values,
                              std::vector<double>(a.values.size(), 0.0)});
        }
        set_groups_.push_back(std::move(ops));
        rt.kind = Event::Kind::kSet;
        rt.set_index = set_groups_.size() - 1;
        events_.push_back(rt);
        if (ev.duration > 0) {
          Event restore = rt;
          restore.kind = Event::Kind::kRestore;
          restore.phase = 0;
          restore.tick = tick_at(ev.at + ev.duration, scenario.rate_hz);
          restore.order = order++;
          events_.push_back(restore);
        }
        break;
      }
      case TimelineEvent::Kind::kParam: {
        rt.kind = Event::Kind::kParam;
        rt.target = graph.find_instance(ev.target);
        rt.param = ev.param;
        rt.value = ev.value;
        const std::string why = check_tunable(rt.target->lib->spec(), rt.target->config.plugin, ev.param, ev.value);
        if (!why.empty()) ev.param_src.fail(why);
        events_.push_back(rt);
        break;
      }
    }
  }
  std::stable_sort(events_.begin(), events_.end(), [](const Event& a, const Event& b) {
    if (a.tick != b.tick) return a.tick < b.tick;
    if (a.phase != b.phase) return a.phase < b.phase;
    return a.order < b.order;
  });
}

void Timeline::apply(std::int64_t k, double t) noexcept {
  while (next_ < events_.size() && events_[next_].tick <= k) {
    Event& ev = events_[next_++];
    switch (ev.kind) {
      case Event::Kind::kSet:
        for (auto& op : set_groups_[ev.set_index]) {
          std::copy(op.dest, op.dest + op.values.size(), op.saved.begin());
          std::copy(op.values.begin(), op.values.end(), op.dest);
        }
        break;
      case Event::Kind::kRestore:
        for (auto& op : set_groups_[ev.set_index]) std::copy(op.saved.begin(), op.saved.end(), op.dest);
        break;
      case Event::Kind::kSwap:
        if (ev.swap->task) {
          ev.target->task.swap(ev.swap->task);  // one pointer exchange
          ev.target->running = &ev.swap->config.plugin;
          ev.target->task->hand_over(StepContext{k, t, ev.target->dt});
          ev.swap->done = true;
        }
        break;
      case Event::Kind::kParam: {
        const bool ok = ev.target->task ? ev.target->task->set_param(ev.param, ev.value)
                                        : ev.target->plant->set_param(ev.param, ev.value);
        if (!ok) ++param_refused_;
        break;
      }
    }
  }
}

}  // namespace omniexec
