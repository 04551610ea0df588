# Acquisition: the sources of raw unit frames. The simulator is one of them
# (and the only one without hardware); replay and serial sources join it.
add_library(magdot_acquisition STATIC
  sim/motion.cpp
  sim/scenario.cpp
  sim/simulator.cpp)
target_link_libraries(magdot_acquisition PUBLIC magdot_common)

# Units on serial lines (firmware/PROTOCOL.md): decoding, clock alignment,
# conversion to unit frames.
add_library(magdot_acquisition_serial STATIC
  serial/stream_decoder.cpp
  serial/unit_clocks.cpp
  serial/serial_port.cpp
  serial/serial_source.cpp)
target_link_libraries(magdot_acquisition_serial PUBLIC magdot_common magdot_firmware_protocol)

# The service over DDS (node/), a thin main over it.
add_library(magdot_acquisition_node STATIC node/acquisition_service.cpp)
target_link_libraries(magdot_acquisition_node PUBLIC magdot_acquisition magdot_acquisition_serial magdot_dds)
add_executable(magdot-acquisition node/main.cpp)
target_link_libraries(magdot-acquisition PRIVATE magdot_acquisition_node)
