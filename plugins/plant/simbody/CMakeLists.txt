# Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
# Plant "simbody": the omnidirectional tilt-rotor quadrotor as a Simbody
# multibody system, with the shared actuator models, contact law and noise
# (omniquad_model).
#
# All Simbody code is in simbody_vehicle.cpp, a C++17 static library
# compiled without NDEBUG behind a header with no Simbody type: Debian's
# Simbody 3.7 headers do not compile as C++20 with g++ 12, and Debian builds
# Simbody with asserts on, so its class layouts differ under -DNDEBUG (which
# CMake's Release and RelWithDebInfo add). The plugin class (simbody.cpp)
# includes the C++20 SDK headers and no Simbody header.
find_package(Simbody CONFIG)
if(NOT (Simbody_FOUND AND TARGET SimTKsimbody))
  message(WARNING "Simbody not found: the simbody plant is not built")
  return()
endif()

add_library(omniexec_simbody_vehicle STATIC simbody_vehicle.cpp)
set_target_properties(omniexec_simbody_vehicle PROPERTIES
  CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF
  POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_options(omniexec_simbody_vehicle PRIVATE -UNDEBUG)
target_include_directories(omniexec_simbody_vehicle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# PRIVATE: Simbody's headers stay out of every consumer; its libraries are
# still linked into them (a static library's link dependencies propagate).
target_link_libraries(omniexec_simbody_vehicle PRIVATE SimTKsimbody)
# omniexec/scratch.hpp (C++17-clean) and its arena in libomniexec, without
# omniexec_core's usage requirements (they would make this library C++20).
target_include_directories(omniexec_simbody_vehicle PRIVATE ${PROJECT_SOURCE_DIR}/core/include)
target_link_libraries(omniexec_simbody_vehicle INTERFACE $<LINK_ONLY:omniexec_core>)

omniexec_add_plugin(simbody SOURCES simbody.cpp
  LIBS omniexec_simbody_vehicle omniquad_model Eigen3::Eigen)

if(OMNIEXEC_BUILD_TESTS)
  omniexec_add_test(simbody_test SOURCES simbody_test.cpp
    LIBS omniexec_simbody_vehicle omniquad_model LABELS unit)
  # The test loads the plugins by name at run time (the cvode plant too, for
  # the actuator comparison): build them first.
  add_dependencies(simbody_test omniexec_plugin_simbody omniexec_plugin_cvode)
  # Allocations per advance, with a counting global allocator (own binary).
  omniexec_add_test(simbody_alloc_test SOURCES simbody_alloc_test.cpp
    LIBS omniexec_simbody_vehicle omniexec_alloc_counter LABELS "unit;realtime")
  add_dependencies(simbody_alloc_test omniexec_plugin_simbody)
endif()
