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
add_compile_options(-Wall -Wextra -Wpedantic -Wno-restrict)
if(OMNIEXEC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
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
  target_include_directories(omniexec_alloc_counter PUBLIC ${PROJECT_SOURCE_DIR}/tests)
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

# find_package(omniexec) for plugins built out of tree: omniexec::sdk (the
# public headers and libomniexec), omniexec::cvode, omniexec_add_plugin().
include(CMakePackageConfigHelpers)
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
