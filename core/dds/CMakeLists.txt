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
target_compile_definitions(omniexec_dds PRIVATE
  OMNIEXEC_DDS_LOOPBACK_XML="${CMAKE_CURRENT_SOURCE_DIR}/loopback.xml"
  OMNIEXEC_DDS_INSTALLED_XML="${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/omniexec/dds/loopback.xml")
install(TARGETS omniexec_dds LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES loopback.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/omniexec/dds)
