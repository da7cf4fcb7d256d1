// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// Task "dds_probe": publishes its `state` input on the DDS topic
// omniexec/<topic> as omniexec's own type (omniexec_dds_State), from a
// writer thread of its own, so that step() stays real-time: it copies the
// sample into a preallocated single-producer single-consumer ring and
// returns (no allocation, no lock, no system call). Built out of tree
// against the installed SDK (docs/plugins.md, "A plugin that speaks DDS").
#include <dds/dds.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstring>
#include <thread>

#include "omniexec/dds_domain.hpp"
#include "omniexec/paths.hpp"
#include "omniexec/plugin.hpp"
#include "omniexec_signals.h"

namespace {

class DdsProbe final : public omniexec::Task {
 public:
  static void describe(omniexec::PluginSpec& spec) {
    spec.description("publishes its state input on omniexec/<topic> (omniexec_dds_State) from a writer thread");
    spec.param_int("domain", 0).range(0, 230).doc("DDS domain id");
    spec.param_string("topic", "probe/state").doc("topic name below omniexec/");
    spec.input<omniexec::State>("state", "the state to publish");
  }

  void configure(const omniexec::Params& params, const omniexec::Ports& ports,
                 const omniexec::ConfigContext&) override {
    state_ = &ports.input<omniexec::State>("state");
    const auto domain = static_cast<dds_domainid_t>(params.get_int("domain"));
    // The shipped loopback configuration, found beside libomniexec, unless
    // the user set CYCLONEDDS_URI or another component brought the domain
    // up with its own (omniexec/dds_domain.hpp).
    const std::string shipped = omniexec::default_dds_config();
    const auto sel = omniexec::dds_domain::select(domain, "", shipped.empty() ? "" : "file://" + shipped);
    participant_ = dds_create_participant(domain, nullptr, nullptr);
    if (participant_ < 0) throw omniexec::ConfigError("cannot create a DDS participant on domain " +
                                                      std::to_string(domain) + ": " + dds_strretcode(participant_));
    omniexec::dds_domain::record(domain, sel);
    const std::string name = "omniexec/" + params.get_string("topic");
    const dds_entity_t topic = dds_create_topic(participant_, &omniexec_dds_State_desc, name.c_str(), nullptr, nullptr);
    dds_qos_t* qos = dds_create_qos();
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 64);
    writer_ = dds_create_writer(participant_, topic, qos, nullptr);
    dds_delete_qos(qos);
    if (topic < 0 || writer_ < 0) throw omniexec::ConfigError("cannot create topic or writer " + name);
  }

  void activate(const omniexec::StepContext&) override {
    running_.store(true);
    thread_ = std::thread([this] { write_loop(); });
  }

  // Real-time: one copy into the ring; a full ring drops the sample (counted).
  void step(const omniexec::StepContext& ctx) noexcept override {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) >= kRing) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    omniexec_dds_State& s = ring_[head % kRing];
    s.tick = ctx.tick;
    s.t = ctx.t;
    std::memcpy(s.p_WB, state_->p_WB, sizeof s.p_WB);
    std::memcpy(s.q_WB, state_->q_WB, sizeof s.q_WB);
    std::memcpy(s.v_WB_W, state_->v_WB_W, sizeof s.v_WB_W);
    std::memcpy(s.w_WB_B, state_->w_WB_B, sizeof s.w_WB_B);
    head_.store(head + 1, std::memory_order_release);
  }

  void deactivate() noexcept override {
    running_.store(false);
    if (thread_.joinable()) thread_.join();
    if (participant_ > 0) dds_delete(participant_);
    participant_ = 0;
  }

 private:
  static constexpr std::size_t kRing = 256;

  void write_loop() {
    while (true) {
      const bool more = running_.load();
      std::uint64_t tail = tail_.load(std::memory_order_relaxed);
      while (tail != head_.load(std::memory_order_acquire)) {
        dds_write(writer_, &ring_[tail % kRing]);
        tail_.store(++tail, std::memory_order_release);
      }
      if (!more) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }

  const omniexec::State* state_ = nullptr;
  dds_entity_t participant_ = 0;
  dds_entity_t writer_ = 0;
  std::array<omniexec_dds_State, kRing> ring_{};
  std::atomic<std::uint64_t> head_{0}, tail_{0}, dropped_{0};
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace

OMNIEXEC_REGISTER_TASK(DdsProbe, "dds_probe", "monitor", "1.0.0")
