# Acquisition: the sources of raw unit frames. The simulator is one of them
# (and the only one without hardware); replay and serial sources join it.
add_library(magdot_acquisition STATIC
  sim/motion.cpp
  sim/scenario.cpp
  sim/simulator.cpp)
target_link_libraries(magdot_acquisition PUBLIC magdot_common)

# The service over DDS (node/), a thin main over it.
add_library(magdot_acquisition_node STATIC node/acquisition_service.cpp)
target_link_libraries(magdot_acquisition_node PUBLIC magdot_acquisition magdot_dds)
add_executable(magdot-acquisition node/main.cpp)
target_link_libraries(magdot-acquisition PRIVATE magdot_acquisition_node)
