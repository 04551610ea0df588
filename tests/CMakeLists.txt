# magdot_test(NAME SOURCES... LIBS libs... [LABELS l...] [DDS]): one GoogleTest
# binary, registered test by test with CTest. DDS: the tests put Fast DDS
# participants on this host; they hold the `dds` lock, so no two run at once
# and their domains can never meet.
function(magdot_test name)
  cmake_parse_arguments(T "DDS" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES} ${PROJECT_SOURCE_DIR}/tests/support/test_support.cpp)
  target_link_libraries(${name} PRIVATE ${T_LIBS} magdot_common GTest::gtest GTest::gmock GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    MAGDOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MAGDOT_BIN="${CMAKE_BINARY_DIR}/bin/magdot")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  set(lock "")
  if(T_DDS)
    set(lock RESOURCE_LOCK dds)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 ${lock} LABELS "${T_LABELS}")
endfunction()

magdot_test(common_test
  SOURCES common/rig_test.cpp common/csv_test.cpp common/recording_test.cpp
  LIBS magdot_common)
magdot_test(idl_test SOURCES idl/idl_roundtrip_test.cpp LIBS magdot_idl)
magdot_test(cli_test SOURCES integration/cli_test.cpp LIBS magdot_common LABELS integration)
add_dependencies(cli_test magdot)
magdot_test(physics_test
  SOURCES common/dipole_field_test.cpp common/cylinder_field_test.cpp common/multipole_field_test.cpp
  LIBS magdot_common)
magdot_test(acquisition_test SOURCES acquisition/simulator_test.cpp LIBS magdot_acquisition)
magdot_test(tracking_test SOURCES tracking/paper_angles_test.cpp LIBS magdot_tracking magdot_acquisition)
magdot_test(accuracy_test SOURCES integration/accuracy_test.cpp
  LIBS magdot_pipeline magdot_acquisition LABELS integration)
magdot_test(calibration_test SOURCES calibration/calibration_test.cpp LIBS magdot_calibration magdot_acquisition)

# docs/accuracy.md is produced by this script: it must run, and fill every row.
add_test(NAME AccuracyTableScript
  COMMAND ${CMAKE_COMMAND} -E env MAGDOT_ACCURACY_OUT=${CMAKE_BINARY_DIR}/accuracy.md
          bash ${PROJECT_SOURCE_DIR}/scripts/accuracy.sh ${CMAKE_BINARY_DIR})
set_tests_properties(AccuracyTableScript PROPERTIES LABELS integration
  PASS_REGULAR_EXPRESSION "\\| knee_gait \\| [0-9.]+ \\| [0-9.]+ \\| [0-9.]+ \\| 1\\.[01][0-9] \\|")
magdot_test(dds_test SOURCES dds/dds_test.cpp LIBS magdot_dds DDS)
add_dependencies(dds_test magdot)
magdot_test(service_nodes_test SOURCES dds/service_nodes_test.cpp
  LIBS magdot_calibration_node magdot_tracking_node magdot_body_model_node magdot_acquisition DDS)
magdot_test(services_test SOURCES integration/services_test.cpp LIBS magdot_common LABELS integration DDS)
magdot_test(pipeline_test SOURCES pipeline/time_order_test.cpp LIBS magdot_pipeline)
magdot_test(body_model_test SOURCES body_model/skeleton_test.cpp LIBS magdot_body_model)
magdot_test(deploy_test SOURCES integration/deploy_test.cpp LIBS magdot_common LABELS integration)
