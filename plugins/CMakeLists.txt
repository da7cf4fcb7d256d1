# Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
# Every folder plugins/<category>/<name> with a CMakeLists.txt: the shared
# libraries of common/ first, then each plugin (omniexec_plugin_<name> and
# its test). A deleted plugin folder is simply not there: everything else
# still builds and tests, as the tests that run a plugin are added only where
# it is built (tests/CMakeLists.txt, omniexec_plugin_test; checked by
# plugin_removal_test). A new folder is picked up at the next configure.
file(GLOB folders LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*/*/CMakeLists.txt)
list(SORT folders)
set(common)
set(plugins)
foreach(list_file ${folders})
  get_filename_component(folder ${list_file} DIRECTORY)
  if(folder MATCHES "^common/")
    list(APPEND common ${folder})
  else()
    list(APPEND plugins ${folder})
  endif()
endforeach()
foreach(folder ${common} ${plugins})
  add_subdirectory(${folder})
endforeach()
