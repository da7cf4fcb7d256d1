// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The out-of-tree DDS plugin through the real loader (PluginHarness), read by
// a Cyclone DDS reader of omniexec's types in this process, on loopback:
// the samples carry the state the harness gave the plugin, and the plugin
// found the installed loopback configuration by itself.
#include <dds/dds.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

#include "omniexec/paths.hpp"
#include "omniexec/plugin_harness.hpp"
#include "omniexec_signals.h"

TEST(DdsProbe, PublishesItsStateWithOmniexecsTypes) {
  // The configuration comes from the installed tree (share/omniexec/dds).
  const std::string shipped = omniexec::default_dds_config();
  ASSERT_FALSE(shipped.empty()) << "no share/omniexec/dds/loopback.xml beside libomniexec";
  if (const char* prefix = std::getenv("OMNIEXEC_PREFIX")) {
    EXPECT_EQ(shipped, std::string(prefix) + "/share/omniexec/dds/loopback.xml");
  }
  constexpr int kDomain = 77;
  omniexec::PluginHarness h("dds_probe", "{domain: 77, topic: probe_test/state}");
  h.configure();  // creates the participant (with the shipped loopback.xml) and the writer

  const dds_entity_t participant = dds_create_participant(kDomain, nullptr, nullptr);
  ASSERT_GT(participant, 0);
  const dds_entity_t topic =
      dds_create_topic(participant, &omniexec_dds_State_desc, "omniexec/probe_test/state", nullptr, nullptr);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  ASSERT_GT(reader, 0);

  h.activate();
  omniexec::State& s = h.input<omniexec::State>("state");
  s.p_WB[0] = 1.5;
  s.p_WB[1] = -2.0;
  s.q_WB[0] = 1.0;
  int received = 0;
  double last_x = 0, last_t = -1;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (received < 20 && std::chrono::steady_clock::now() < deadline) {
    h.step();
    void* samples[16] = {};
    dds_sample_info_t infos[16];
    const int n = dds_take(reader, samples, infos, 16, 16);
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto* st = static_cast<const omniexec_dds_State*>(samples[i]);
      last_x = st->p_WB[0];
      EXPECT_DOUBLE_EQ(st->p_WB[1], -2.0);
      EXPECT_GT(st->t, last_t);  // in the order the plugin stepped
      last_t = st->t;
      ++received;
    }
    if (n > 0) dds_return_loan(reader, samples, n);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  EXPECT_GE(received, 20) << "samples received from the plugin";
  EXPECT_DOUBLE_EQ(last_x, 1.5);
  dds_delete(participant);
}
