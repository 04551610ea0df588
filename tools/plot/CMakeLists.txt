# `magdot plot`: the accuracy figures, drawn by gnuplot (docs/accuracy.md).
add_library(magdot_plot STATIC figures.cpp gnuplot.cpp)
target_link_libraries(magdot_plot PUBLIC magdot_common magdot_tracking)
target_include_directories(magdot_plot PUBLIC ${PROJECT_SOURCE_DIR}/tools)
