# Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
# omniexec_dds: the Cyclone DDS bridge (a TickObserver), a separate shared
# library so libomniexec itself never depends on DDS. The IDL types are
# compiled with idlc (cyclonedds-tools) into one static library.
idlc_generate(TARGET omniexec_dds_types FILES ${CMAKE_CURRENT_SOURCE_DIR}/omniexec_signals.idl)
set_target_properties(omniexec_dds_types PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The ROS 2 message types (`dds.ros2: true`, ros2_topics.hpp), their own library.
idlc_generate(TARGET omniexec_ros2_types FILES ${CMAKE_CURRENT_SOURCE_DIR}/ros2_msgs.idl)
set_target_properties(omniexec_ros2_types PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(omniexec_dds SHARED dds_bridge.cpp ros2_topics.cpp)
target_include_directories(omniexec_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(omniexec_dds PUBLIC omniexec_internal CycloneDDS::ddsc PRIVATE omniexec_dds_types omniexec_ros2_types)
# Keep the generated type descriptors private to the library (idlc's
# sources are compiled into each consumer, C symbols hidden here): a program
# with its own IDL-compiled copy of the types (tests/dds_ros2_test.cpp, every
# program linking omniexec_dds_types) uses its copy, and no global is defined
# with default visibility in two modules of one process (AddressSanitizer
# reports that as an ODR violation).
set_target_properties(omniexec_dds PROPERTIES C_VISIBILITY_PRESET hidden)
install(TARGETS omniexec_dds LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

# The shipped configuration, found at run time beside libomniexec
# (omniexec/paths.hpp, default_dds_config()): the build tree gets the same
# share/omniexec/dds/loopback.xml as the install tree.
configure_file(loopback.xml ${PROJECT_BINARY_DIR}/share/omniexec/dds/loopback.xml COPYONLY)
install(FILES loopback.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/omniexec/dds)

# omniexec::dds_types, part of the installed SDK: the types compiled once
# (hidden visibility: every module that links it keeps its own private
# copy of the type descriptors) and their header installed as
# <include>/omniexec/dds/omniexec_signals.h, so a plugin built out of tree
# against the installed omniexec speaks its DDS types (docs/plugins.md).
get_target_property(OMNIEXEC_DDS_TYPE_SOURCES omniexec_dds_types INTERFACE_SOURCES)
add_library(omniexec_dds_sdk_types STATIC ${OMNIEXEC_DDS_TYPE_SOURCES})
set_target_properties(omniexec_dds_sdk_types PROPERTIES POSITION_INDEPENDENT_CODE ON C_VISIBILITY_PRESET hidden
  EXPORT_NAME dds_types)
target_include_directories(omniexec_dds_sdk_types PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/omniexec/dds>)
target_link_libraries(omniexec_dds_sdk_types PUBLIC CycloneDDS::ddsc)
add_library(omniexec::dds_types ALIAS omniexec_dds_sdk_types)
install(TARGETS omniexec_dds_sdk_types EXPORT omniexecTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/omniexec_signals.h ${CMAKE_CURRENT_SOURCE_DIR}/omniexec_signals.idl
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/omniexec/dds)
