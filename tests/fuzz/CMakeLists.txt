# One fuzz target per parser (docs/testing.md). With MAGDOT_FUZZ they link
# libFuzzer (scripts/fuzz.sh TARGET SECONDS runs one); without, each links
# replay_main.cpp and a test feeds it the seed corpus and every past crash
# input, so what once failed stays mended.
set(fuzz_rig_libs magdot_common)
set(fuzz_scenario_libs magdot_acquisition)
set(fuzz_calibration_libs magdot_calibration)
set(fuzz_recording_libs magdot_common)
set(fuzz_results_libs magdot_common)
set(fuzz_serial_libs magdot_acquisition_serial)
set(fuzz_mcap_libs magdot_dds)
foreach(t rig scenario calibration recording results serial mcap)
  if(MAGDOT_FUZZ)
    add_executable(${t}_fuzz ${t}_fuzz.cpp)
    target_link_options(${t}_fuzz PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${t}_fuzz ${t}_fuzz.cpp replay_main.cpp)
    add_test(NAME Fuzz.${t}.CorpusReplays
             COMMAND ${t}_fuzz ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t} ${CMAKE_CURRENT_SOURCE_DIR}/crashes/${t})
    set_tests_properties(Fuzz.${t}.CorpusReplays PROPERTIES LABELS unit)
  endif()
  target_link_libraries(${t}_fuzz PRIVATE ${fuzz_${t}_libs})
  target_compile_definitions(${t}_fuzz PRIVATE MAGDOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${t}_fuzz PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endforeach()
