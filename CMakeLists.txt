# Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.25)
project(omniexec VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(OMNIEXEC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(OMNIEXEC_BUILD_TESTS "Build the test suite" ON)
option(OMNIEXEC_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# libFuzzer harnesses (tests/fuzz, docs/fuzzing.md): clang only; everything is
# built with the fuzzer's coverage instrumentation and ASan + UBSan, the
# harness programs link libFuzzer. Configure a folder of its own (tools/fuzz).
option(OMNIEXEC_FUZZ "Build the libFuzzer harnesses (clang; ASan + UBSan)" OFF)

include(GNUInstallDirs)
# Build tree mirrors the install tree: bin/, lib/, lib/omniexec/plugins/.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(OMNIEXEC_PLUGIN_OUTPUT_DIR ${PROJECT_BINARY_DIR}/lib/omniexec/plugins)
set(OMNIEXEC_INSTALL_PLUGIN_DIR ${CMAKE_INSTALL_LIBDIR}/omniexec/plugins)
# The build tree mirrors the install tree, so one relative run path serves both.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_BUILD_WITH_INSTALL_RPATH ON)

# -Wno-restrict: g++ 12 reports false positives inside std::string concatenation (GCC bug 105329).
add_compile_options(-Wall -Wextra -Wpedantic $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
if(OMNIEXEC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(OMNIEXEC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT CMAKE_C_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "OMNIEXEC_FUZZ needs clang for C and C++ (libFuzzer): "
      "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++, or tools/fuzz")
  endif()
  if(OMNIEXEC_SANITIZE)
    message(FATAL_ERROR "OMNIEXEC_FUZZ already builds with ASan + UBSan: leave OMNIEXEC_SANITIZE off")
  endif()
  # Coverage instrumentation without libFuzzer's main() for every target;
  # the harnesses (tests/fuzz) link -fsanitize=fuzzer. UBSan reports are
  # fatal (halt_on_error); float-cast-overflow alone is recoverable, so that
  # tests/fuzz/ubsan-pending.supp can hold back a pending one.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined -fsanitize-recover=float-cast-overflow)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(yaml-cpp REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
find_package(SUNDIALS 6.4 REQUIRED CONFIG COMPONENTS cvode)
find_package(Threads REQUIRED)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/core/cmake)
include(OmniexecPlugin)

if(OMNIEXEC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  # The counting global allocator of the allocation tests (tests/support).
  add_library(omniexec_alloc_counter OBJECT tests/support/alloc_counter.cpp)
  target_include_directories(omniexec_alloc_counter PUBLIC ${PROJECT_SOURCE_DIR}/tests
    PRIVATE ${PROJECT_SOURCE_DIR}/core/src)  # replace_operator_new.inc
  target_link_libraries(omniexec_alloc_counter PUBLIC omniexec_core)  # omniexec/scratch.hpp
  # Export the program's operator new/delete (every form), so that all of
  # them, not only those some library happens to reference, replace the
  # standard ones for every library: otherwise a library's nothrow new could
  # bind elsewhere than its delete.
  target_link_options(omniexec_alloc_counter INTERFACE -rdynamic)
endif()

add_subdirectory(core)
add_subdirectory(plugins)
add_subdirectory(tools)
if(OMNIEXEC_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(OMNIEXEC_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()

# find_package(omniexec) for plugins built out of tree: omniexec::sdk (the
# public headers and libomniexec), omniexec::cvode, omniexec_add_plugin().
include(CMakePackageConfigHelpers)
if(TARGET omniexec_dds_sdk_types)
  set(OMNIEXEC_CONFIG_DDS ON)
else()
  set(OMNIEXEC_CONFIG_DDS OFF)
endif()
set_target_properties(omniexec_core PROPERTIES EXPORT_NAME sdk)
if(TARGET omniexec_cvode)
  set_target_properties(omniexec_cvode PROPERTIES EXPORT_NAME cvode)
endif()
install(EXPORT omniexecTargets NAMESPACE omniexec:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/omniexec)
configure_package_config_file(core/cmake/omniexecConfig.cmake.in
  ${PROJECT_BINARY_DIR}/omniexecConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/omniexec)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/omniexecConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/omniexecConfig.cmake ${PROJECT_BINARY_DIR}/omniexecConfigVersion.cmake
  core/cmake/OmniexecPlugin.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/omniexec)
