# Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
# Test plugins, built into <build>/tests/plugins (not the real plugin folder):
# small well-behaved ones for the scheduler tests and deliberately broken ones
# for the loader's refusals. Tests point OMNIEXEC_PLUGIN_PATH here.
set(OMNIEXEC_TEST_PLUGIN_DIR ${PROJECT_BINARY_DIR}/tests/plugins PARENT_SCOPE)
foreach(name relay source integrator burn bad_abi no_entry wrong_name planted broken_controller watchdog)
  add_library(omniexec_plugin_${name} MODULE ${name}.cpp)
  set_target_properties(omniexec_plugin_${name} PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/plugins)
  target_link_libraries(omniexec_plugin_${name} PRIVATE omniexec_core)
  list(APPEND test_plugins omniexec_plugin_${name})
endforeach()
# A file that has the plugin name pattern but is not a shared library at all.
file(WRITE ${PROJECT_BINARY_DIR}/tests/plugins/omniexec_plugin_not_a_library.so "this is not an ELF file\n")
add_custom_target(omniexec_test_plugins DEPENDS ${test_plugins})
