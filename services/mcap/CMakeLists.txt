# MCAP files (https://mcap.dev/spec), the container, and the ros2msg
# schemas of its channels; the messages' CDR is the DDS layer's
# (dds/mcap_frames.h, the recorder of `magdot echo --format mcap`).
find_package(ZLIB REQUIRED)
set(msg_root ${PROJECT_SOURCE_DIR}/idl/ros2msg)
file(GLOB_RECURSE msg_files CONFIGURE_DEPENDS ${msg_root}/*.msg)
set(MAGDOT_ROS2MSG_TABLE "")
foreach(m ${msg_files})
  file(RELATIVE_PATH rel ${msg_root} ${m})
  string(REGEX REPLACE "\\.msg$" "" type ${rel})
  file(READ ${m} text)
  string(APPEND MAGDOT_ROS2MSG_TABLE "      {\"${type}\", R\"msg(${text})msg\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${m})
endforeach()
configure_file(ros2msg_definitions.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/ros2msg_definitions.cpp @ONLY)
add_library(magdot_mcap STATIC mcap.cpp ros2msg.cpp ${CMAKE_CURRENT_BINARY_DIR}/ros2msg_definitions.cpp)
target_link_libraries(magdot_mcap PUBLIC magdot_common PRIVATE ZLIB::ZLIB)
