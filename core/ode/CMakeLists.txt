# Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#
# libomniexec_cvode: omniexec::OdeIntegrator (omniexec/ode.hpp) on SUNDIALS
# 6.4 CVODE. All CVODE use in omniexec lives here. SUNDIALS is linked from its
# static archives, PRIVATE, with -Wl,--exclude-libs,ALL and hidden visibility,
# so the library exports only the OdeIntegrator class: Simbody's libSimTKmath
# exports an old bundled SUNDIALS under the same symbol names, and a process
# holding both (a plant swap, the cross-validation test) breaks silently
# otherwise (see cvode_simbody_test). Debian's libsundials_cvode.a already
# bundles the serial N_Vector, the dense matrix and linear solver and the
# nonlinear solvers; nvecserial_static is listed for clarity and adds nothing.
#
# It does not link omniexec_core: ConfigError is header-only.

add_library(omniexec_cvode SHARED cvode_integrator.cpp)
add_library(omniexec::cvode ALIAS omniexec_cvode)
target_compile_features(omniexec_cvode PUBLIC cxx_std_20)
set_target_properties(omniexec_cvode PROPERTIES
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(omniexec_cvode PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/core/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(omniexec_cvode PRIVATE SUNDIALS::cvode_static SUNDIALS::nvecserial_static)
target_link_options(omniexec_cvode PRIVATE -Wl,--exclude-libs,ALL)
if(NOT OMNIEXEC_SANITIZE AND NOT OMNIEXEC_FUZZ)
  # Self-contained: every symbol resolved at link time (the sanitizer
  # runtimes leave some to the executable).
  target_link_options(omniexec_cvode PRIVATE -Wl,--no-undefined)
endif()
install(TARGETS omniexec_cvode EXPORT omniexecTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

if(OMNIEXEC_BUILD_TESTS)
  omniexec_add_test(cvode_integrator_test SOURCES cvode_integrator_test.cpp LIBS omniexec_cvode LABELS unit)

  # Simbody and omniexec_cvode in one process. The Simbody side is a separate
  # C++17 library without NDEBUG: Debian's Simbody 3.7 headers do not compile
  # as C++20 with g++ 12 (ambiguous operator== between SimTK index types
  # under C++20's rewritten comparisons), and Debian builds Simbody with
  # asserts on, so class layouts differ under -DNDEBUG (CMake's Release).
  find_package(Simbody CONFIG)
  if(Simbody_FOUND AND TARGET SimTKsimbody)
    add_library(omniexec_test_simbody_oscillator STATIC simbody_oscillator.cpp)
    set_target_properties(omniexec_test_simbody_oscillator PROPERTIES
      CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
    target_compile_options(omniexec_test_simbody_oscillator PRIVATE -UNDEBUG)
    target_link_libraries(omniexec_test_simbody_oscillator PUBLIC SimTKsimbody)
    omniexec_add_test(cvode_simbody_test SOURCES cvode_simbody_test.cpp
      LIBS omniexec_cvode omniexec_test_simbody_oscillator ${CMAKE_DL_LIBS} LABELS unit)
    target_compile_options(cvode_simbody_test PRIVATE -UNDEBUG)
  else()
    message(WARNING "Simbody not found: cvode_simbody_test (Simbody + CVODE in one process) is not built")
  endif()
endif()
