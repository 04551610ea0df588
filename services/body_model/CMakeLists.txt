# Body model: the skeleton (every segment's pose) from the joints' angles.
add_library(magdot_body_model STATIC skeleton.cpp)
target_link_libraries(magdot_body_model PUBLIC magdot_common)

add_executable(magdot-body-model main.cpp)
target_link_libraries(magdot-body-model PRIVATE magdot_body_model magdot_dds)
