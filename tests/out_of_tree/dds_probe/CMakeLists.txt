# Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
# An omniexec plugin that speaks DDS, built out of tree against the installed
# SDK only: omniexec::dds_types (omniexec's DDS types) and Cyclone DDS's C API.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<omniexec prefix> && cmake --build build
cmake_minimum_required(VERSION 3.25)
project(dds_probe LANGUAGES C CXX)

find_package(omniexec REQUIRED)  # also finds CycloneDDS for omniexec::dds_types
find_package(Threads REQUIRED)

omniexec_add_plugin(dds_probe SOURCES dds_probe.cpp LIBS omniexec::dds_types CycloneDDS::ddsc Threads::Threads)

find_package(GTest REQUIRED)
enable_testing()
add_executable(dds_probe_test dds_probe_test.cpp)
target_link_libraries(dds_probe_test PRIVATE omniexec::sdk omniexec::dds_types CycloneDDS::ddsc GTest::gtest_main)
add_test(NAME dds_probe_test COMMAND dds_probe_test)
set_tests_properties(dds_probe_test PROPERTIES
  ENVIRONMENT "OMNIEXEC_PLUGIN_PATH=$<TARGET_FILE_DIR:omniexec_plugin_dds_probe>")
