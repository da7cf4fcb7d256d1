// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// The DDS types omniexec-monitor can read: omniexec's own (omniexec_signals.idl)
// and the ROS 2 mirrors (ros2_msgs.idl), with their CSV columns and echo
// format. Looked up by the DDS type name a writer announces in discovery.
#pragma once

#include <dds/dds.h>

#include <functional>
#include <string>
#include <vector>

namespace omniexec::monitor {

struct MonitorType {
  std::string name;                        ///< DDS type name, e.g. "omniexec::dds::State"
  const dds_topic_descriptor_t* desc = nullptr;
  bool events = false;                     ///< omniexec/events: read reliable + transient-local
  bool reliable = false;                   ///< the writer offers reliable (the ROS 2 mirrors)
  std::vector<std::string> columns;        ///< CSV columns of one sample
  std::function<void(const void*, std::string&)> csv;   ///< append the cells, each followed by ','
  std::function<void(const void*, std::string&)> echo;  ///< append one human-readable line (no newline)
};

/// The type named `type_name`, or nullptr when the monitor cannot read it.
const MonitorType* find_type(const std::string& type_name);
/// All type names the monitor reads.
std::vector<std::string> known_type_names();

}  // namespace omniexec::monitor
