# Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
# servo_id: fitting the shared servo model (omniquad::ServoModel, linked from
# omniquad_model, not a second copy) to a command/angle log; used by
# `omniexec-omniquad servo-id` and tests/servo_id_test.cpp.
add_library(servo_id STATIC servo_id.cpp)
target_include_directories(servo_id PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(servo_id PUBLIC omniquad_model)
