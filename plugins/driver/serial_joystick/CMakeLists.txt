# Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
# Task "serial_joystick" (driver): the Haptic-OmniQuad joystick on its USB serial link.
omniexec_add_plugin(serial_joystick SOURCES serial_joystick.cpp frame_parser.cpp
  LIBS Threads::Threads realtime_buffers)
if(OMNIEXEC_BUILD_TESTS)
  # The parser is compiled into the test as well, for its unit tests without
  # a serial port; the end-to-end tests load the plugin by name and play the
  # device on a pseudo-terminal (openpty).
  omniexec_add_test(serial_joystick_test SOURCES serial_joystick_test.cpp frame_parser.cpp
    LIBS Threads::Threads LABELS unit)
  target_include_directories(serial_joystick_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_dependencies(serial_joystick_test omniexec_plugin_serial_joystick)
endif()
