// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// A reader of the run-events topic (omniexec/events), written straight on
// Cyclone's C API as a user's own reader would be: reliable, transient-local
// (late joiners get the start event), keep-all. Used by the DDS tests.
#pragma once

#include <dds/dds.h>

#include <vector>

#include "omniexec_signals.h"

namespace omniexec::test {

struct DdsEventReader {
  dds_entity_t pp = 0;
  dds_entity_t reader = 0;

  /// `topic`: omniexec/events, or omniexec/<vehicle id>/events.
  explicit DdsEventReader(int domain, const char* topic = "omniexec/events") {
    pp = dds_create_participant(domain, nullptr, nullptr);
    const dds_entity_t t = dds_create_topic(pp, &omniexec_dds_RunEvent_desc, topic, nullptr, nullptr);
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
    reader = dds_create_reader(pp, t, q, nullptr);
    dds_delete_qos(q);
  }
  ~DdsEventReader() {
    if (pp > 0) dds_delete(pp);
  }
  DdsEventReader(const DdsEventReader&) = delete;
  DdsEventReader& operator=(const DdsEventReader&) = delete;

  /// Appends every event received since the last call.
  void take(std::vector<omniexec_dds_RunEvent>& into) {
    omniexec_dds_RunEvent buf[8];
    void* ptrs[8];
    dds_sample_info_t info[8];
    for (int i = 0; i < 8; ++i) ptrs[i] = &buf[i];
    for (dds_return_t n; (n = dds_take(reader, ptrs, info, 8, 8)) > 0;) {
      for (int i = 0; i < n; ++i) {
        if (info[i].valid_data) into.push_back(buf[i]);
      }
    }
  }
};

}  // namespace omniexec::test
