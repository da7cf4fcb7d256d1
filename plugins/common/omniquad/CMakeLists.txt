# Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
# omniquad_model: the omnidirectional tilt-rotor quadrotor's shared model
# (vehicle parameters, mass properties, allocation matrices, the static
# allocation (allocation.hpp), actuator wrench;
# actuator models once actuators.cpp exists). A static library, position
# independent, linked PRIVATE into the vehicle's plugins. Include its headers
# as "omniquad/vehicle.hpp" (and "omniquad/actuators.hpp").
# actuators.cpp joins when it exists (CONFIGURE_DEPENDS: checked again at
# every build, so adding the file needs no manual re-configure).
file(GLOB OMNIQUAD_ACTUATOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/actuators.cpp)
add_library(omniquad_model STATIC vehicle.cpp contact.cpp plant_interface.cpp allocation.cpp
  prioritized_allocation.cpp
  ${OMNIQUAD_ACTUATOR_SOURCES})
# Hidden symbols: each plugin keeps its own copy private (nothing of it is
# exported from the plugin's shared library).
set_target_properties(omniquad_model PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(omniquad_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(omniquad_model PUBLIC Eigen3::Eigen omniexec_core)

if(OMNIEXEC_BUILD_TESTS)
  # omniexec_internal: validate_params, to read the real vehicle file the way
  # the scenario loader does.
  omniexec_add_test(vehicle_test SOURCES vehicle_test.cpp LIBS omniquad_model omniexec_internal
    LABELS unit)
  omniexec_add_test(actuators_test SOURCES actuators_test.cpp LIBS omniquad_model LABELS unit)
  omniexec_add_test(contact_test SOURCES contact_test.cpp LIBS omniquad_model omniexec_internal LABELS unit)
  # The allocation math itself (allocation.hpp), without a plugin.
  omniexec_add_test(allocation_test SOURCES allocation_test.cpp LIBS omniquad_model LABELS unit)
  # The prioritised allocation (prioritized_allocation.hpp): limits, an
  # independent reference, priorities, no allocation in solve().
  omniexec_add_test(prioritized_allocation_test SOURCES prioritized_allocation_test.cpp
    LIBS omniquad_model omniexec_alloc_counter LABELS "unit;realtime")
endif()
if(OMNIEXEC_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  # The cost of one step of each allocation (numbers only: docs/timing.md).
  add_executable(allocation_bench allocation_bench.cpp)
  target_link_libraries(allocation_bench PRIVATE omniquad_model benchmark::benchmark)
endif()
