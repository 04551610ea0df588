# The DDS helper: participant, topics and QoS, typed endpoints, conversions
# to the IDL types, status. Only the service mains and the tools' live verbs
# link it; the stage libraries stay free of DDS.
add_library(magdot_dds STATIC convert.cpp mcap_frames.cpp node.cpp peers.cpp security.cpp service.cpp status.cpp thread_id.cpp)
target_link_libraries(magdot_dds PUBLIC magdot_client magdot_idl magdot_common magdot_mcap CLI11::CLI11 fastrtps fastcdr)
