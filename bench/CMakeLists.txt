# Google Benchmark programs; scripts/bench.sh runs them in Release and records
# the results in docs/benchmarks/.
function(magdot_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE MAGDOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endfunction()

magdot_bench(recording_bench SOURCES recording_bench.cpp LIBS magdot_common)
magdot_bench(simulator_bench SOURCES simulator_bench.cpp LIBS magdot_acquisition magdot_tracking)
magdot_bench(tracking_bench SOURCES tracking_bench.cpp LIBS magdot_pipeline magdot_acquisition)
magdot_bench(dds_bench SOURCES dds_bench.cpp LIBS magdot_dds)

# The live pipeline end to end: real service processes, so it runs the
# tests' process helpers.
magdot_bench(live_bench SOURCES live_bench.cpp ${PROJECT_SOURCE_DIR}/tests/support/test_support.cpp LIBS magdot_dds)
target_include_directories(live_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(live_bench PRIVATE MAGDOT_BIN="${CMAKE_BINARY_DIR}/bin/magdot")
add_dependencies(live_bench magdot magdot-acquisition magdot-calibration magdot-tracking magdot-body-model)
