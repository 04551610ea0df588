# The command-line mapping of the libraries' options, shared by the magdot
# tool and the services' mains; the libraries themselves take enums.
add_library(magdot_cli INTERFACE)
target_include_directories(magdot_cli INTERFACE ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(magdot_cli INTERFACE magdot_tracking CLI11::CLI11)
