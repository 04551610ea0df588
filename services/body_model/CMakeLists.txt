# Body model: the skeleton (every segment's pose) from the joints' angles.
add_library(magdot_body_model STATIC skeleton.cpp cadence.cpp)
target_link_libraries(magdot_body_model PUBLIC magdot_common)

# The service over DDS (node/), a thin main over it.
add_library(magdot_body_model_node STATIC node/body_model_service.cpp)
target_link_libraries(magdot_body_model_node PUBLIC magdot_body_model magdot_dds)
add_executable(magdot-body-model node/main.cpp)
target_link_libraries(magdot-body-model PRIVATE magdot_body_model_node)
