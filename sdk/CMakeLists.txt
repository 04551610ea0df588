# The subscriber SDK (docs/sdk.md): magdot::types, the IDL types and their
# type supports (idl/), and magdot::client, the topics, their QoS and a
# typed subscription. Neither links anything of MagDot but each other and
# Fast DDS; the services' DDS helper builds on magdot::client.
add_library(magdot_client STATIC client.cpp)
target_include_directories(magdot_client PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(magdot_client PUBLIC magdot_idl fastrtps fastcdr)
set_target_properties(magdot_client PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME client)
add_library(magdot::client ALIAS magdot_client)
