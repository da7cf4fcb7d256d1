# Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
# realtime_buffers: header-only, lock-free hand-over between a task's step()
# and its non-real-time I/O thread (triple buffer, SPSC ring). Used by
# plugins/driver/serial_joystick and plugins/driver/dds_joystick. Include as
# "realtime/triple_buffer.hpp", "realtime/spsc_ring.hpp".
add_library(realtime_buffers INTERFACE)
target_include_directories(realtime_buffers INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/..)
