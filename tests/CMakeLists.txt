# magdot_test(NAME SOURCES... LIBS libs... [LABELS label] [DDS]): one GoogleTest
# binary, registered test by test with CTest. DDS: the tests put Fast DDS
# participants on this host; they hold the `dds` lock, so no two run at once
# and their domains can never meet, and their participants keep to loopback
# (support/fastdds_loopback.xml: no multicast leaves this machine).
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
    set(lock RESOURCE_LOCK dds
      ENVIRONMENT FASTRTPS_DEFAULT_PROFILES_FILE=${PROJECT_SOURCE_DIR}/tests/support/fastdds_loopback.xml)
  endif()
  # One label: gtest_discover_tests' PROPERTIES splits a list of them. A
  # test that names none is a unit test (`ctest -L unit`, the inner loop).
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 ${lock} LABELS "${T_LABELS}")
endfunction()

magdot_test(common_test
  SOURCES common/rig_test.cpp common/csv_test.cpp common/atomic_file_test.cpp common/recording_test.cpp
          common/kinematics_test.cpp common/geometry_test.cpp
  LIBS magdot_common)
magdot_test(idl_test SOURCES idl/idl_roundtrip_test.cpp LIBS magdot_idl)
magdot_test(cli_test SOURCES integration/cli_test.cpp LIBS magdot_common LABELS integration)
add_dependencies(cli_test magdot)
magdot_test(joint_model_test SOURCES integration/joint_model_test.cpp LIBS magdot_common LABELS integration accuracy)
add_dependencies(joint_model_test magdot)
magdot_test(sdk_test SOURCES integration/sdk_test.cpp LIBS magdot_tracking LABELS integration DDS)
add_dependencies(sdk_test magdot magdot-acquisition magdot-calibration magdot-tracking magdot-body-model magdot_client)
magdot_test(dependency_test SOURCES integration/dependency_test.cpp LIBS magdot_common LABELS integration)
add_dependencies(dependency_test magdot-acquisition magdot-calibration magdot-tracking magdot-body-model)
magdot_test(package_test SOURCES integration/package_test.cpp LIBS magdot_tracking LABELS integration DDS)
add_dependencies(package_test magdot magdot-acquisition magdot-calibration magdot-tracking magdot-body-model
                 magdot-ros2-bridge magdot_client magdot_debian_docs)
magdot_test(limits_test SOURCES integration/limits_test.cpp LIBS magdot_common LABELS integration)
add_dependencies(limits_test magdot)
magdot_test(physics_test
  SOURCES common/dipole_field_test.cpp common/cylinder_field_test.cpp common/multipole_field_test.cpp
  LIBS magdot_common)
magdot_test(acquisition_test SOURCES acquisition/simulator_test.cpp LIBS magdot_acquisition)
magdot_test(tracking_test
  SOURCES tracking/paper_angles_test.cpp tracking/magnet_residual_test.cpp tracking/unit_residual_test.cpp
          tracking/joint_model_test.cpp tracking/crlb_test.cpp
          tracking/motion_filter_test.cpp tracking/constrained_residual_test.cpp tracking/magnet_calibration_test.cpp
          tracking/sensor_turn_residual_test.cpp
          tracking/levenberg_marquardt_test.cpp
  LIBS magdot_tracking magdot_acquisition)
magdot_test(accuracy_test SOURCES integration/accuracy_test.cpp
  LIBS magdot_pipeline magdot_acquisition LABELS accuracy)
magdot_test(calibration_test SOURCES calibration/calibration_test.cpp calibration/fitters_test.cpp
  calibration/joint_fit_test.cpp LIBS magdot_calibration magdot_acquisition)

# docs/accuracy.md is produced by this script: it must run, and fill every row.
add_test(NAME AccuracyTableScript
  COMMAND ${CMAKE_COMMAND} -E env MAGDOT_ACCURACY_OUT=${CMAKE_BINARY_DIR}/accuracy.md MAGDOT_ACCURACY_DRIFT=0
          bash ${PROJECT_SOURCE_DIR}/scripts/accuracy.sh ${CMAKE_BINARY_DIR})
set_tests_properties(AccuracyTableScript PROPERTIES LABELS integration
  PASS_REGULAR_EXPRESSION "\\| knee_gait \\| [0-9.]+ \\| [0-9.]+ \\| [0-9.]+ \\| 1\\.[01][0-9] \\|")
magdot_test(dds_test SOURCES dds/dds_test.cpp dds/health_test.cpp dds/thread_id_test.cpp LIBS magdot_dds DDS)
add_dependencies(dds_test magdot)
magdot_test(service_nodes_test SOURCES dds/service_nodes_test.cpp
  LIBS magdot_calibration_node magdot_tracking_node magdot_body_model_node magdot_acquisition DDS)
magdot_test(services_test SOURCES integration/services_test.cpp LIBS magdot_common LABELS integration DDS)
magdot_test(faults_test SOURCES integration/faults_test.cpp LIBS magdot_dds LABELS integration DDS)
add_dependencies(faults_test magdot magdot-acquisition magdot-calibration magdot-tracking magdot-body-model)
magdot_test(pipeline_test SOURCES pipeline/time_order_test.cpp pipeline/batch_tracking_test.cpp
  LIBS magdot_pipeline magdot_acquisition)
# Its own binary: it replaces the global operator new to count allocations.
magdot_test(allocation_test SOURCES pipeline/allocation_test.cpp LIBS magdot_pipeline magdot_acquisition)
magdot_test(body_model_test SOURCES body_model/skeleton_test.cpp body_model/cadence_test.cpp LIBS magdot_body_model)
magdot_test(ros2_test SOURCES ros2/robot_model_test.cpp LIBS magdot_ros2)
magdot_test(mcap_test SOURCES mcap/mcap_test.cpp LIBS magdot_dds magdot_ros2_msgs)
magdot_test(deploy_test SOURCES integration/deploy_test.cpp LIBS magdot_common LABELS integration)
magdot_test(security_test SOURCES integration/security_test.cpp LIBS magdot_common LABELS integration DDS)
add_dependencies(security_test magdot magdot-acquisition magdot-calibration magdot-tracking cyclone_peer)
target_compile_definitions(security_test PRIVATE MAGDOT_CYCLONE_PEER="${CMAKE_BINARY_DIR}/tests/cyclone_peer")
magdot_test(hosts_test SOURCES integration/hosts_test.cpp LIBS magdot_common LABELS integration DDS)
add_dependencies(hosts_test magdot magdot-acquisition magdot-calibration magdot-tracking magdot-body-model)
# The secured body on three hosts, apart: in 2 of 11 runs secured discovery
# between two of the namespaces did not complete within the services' 60 s
# (hosts_test.cpp). `ctest -L known-hang`.
add_test(NAME KnownHang.TheSecuredBodyOnThreeHostsGivesTheOpenOnesSkeleton
         COMMAND hosts_test --gtest_also_run_disabled_tests --gtest_filter=Hosts.DISABLED_TheSecuredBodyOnThreeHosts*)
set_tests_properties(KnownHang.TheSecuredBodyOnThreeHostsGivesTheOpenOnesSkeleton PROPERTIES
  LABELS "integration;known-hang" RESOURCE_LOCK dds TIMEOUT 900
  ENVIRONMENT FASTRTPS_DEFAULT_PROFILES_FILE=${PROJECT_SOURCE_DIR}/tests/support/fastdds_loopback.xml)
magdot_test(compose_test SOURCES integration/compose_test.cpp LIBS magdot_body_model LABELS integration DDS)
add_dependencies(compose_test magdot magdot-acquisition magdot-calibration magdot-tracking magdot-body-model
                 magdot_debian_docs)

# The independent DDS participant of the interoperability tests: Cyclone
# DDS with types generated by its own idlc from the project's IDL.
find_package(CycloneDDS REQUIRED)
idlc_generate(TARGET magdot_cyclone_types FILES ${PROJECT_SOURCE_DIR}/idl/magdot.idl WARNINGS no-implicit-extensibility)
add_executable(cyclone_peer interop/cyclone_peer.c)
target_link_libraries(cyclone_peer PRIVATE magdot_cyclone_types CycloneDDS::ddsc m)
# The same frames without their bounds, for the oversize rows.
idlc_generate(TARGET magdot_cyclone_lax_types FILES ${CMAKE_CURRENT_SOURCE_DIR}/interop/magdot_lax.idl
              WARNINGS no-implicit-extensibility)
add_executable(cyclone_oversize interop/cyclone_oversize.c)
target_link_libraries(cyclone_oversize PRIVATE magdot_cyclone_lax_types CycloneDDS::ddsc)
# A ROS 2 subscriber on the wire: ROS 2's message definitions through idlc.
idlc_generate(TARGET ros2_cyclone_types FILES ${CMAKE_CURRENT_SOURCE_DIR}/interop/ros2_msgs.idl)
add_executable(cyclone_ros2_peer interop/cyclone_ros2_peer.c)
target_link_libraries(cyclone_ros2_peer PRIVATE ros2_cyclone_types CycloneDDS::ddsc)
set_target_properties(cyclone_peer cyclone_oversize cyclone_ros2_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
magdot_test(interop_test SOURCES integration/interop_test.cpp LIBS magdot_dds LABELS integration DDS)
target_compile_definitions(interop_test PRIVATE MAGDOT_CYCLONE_PEER="${CMAKE_BINARY_DIR}/tests/cyclone_peer"
                                                MAGDOT_CYCLONE_OVERSIZE="${CMAKE_BINARY_DIR}/tests/cyclone_oversize")
add_dependencies(interop_test cyclone_peer cyclone_oversize magdot magdot-acquisition magdot-calibration magdot-tracking magdot-body-model)
magdot_test(export_test SOURCES integration/export_test.cpp LIBS magdot_common LABELS integration DDS)
add_dependencies(export_test magdot magdot-acquisition magdot-calibration magdot-tracking magdot-body-model)
magdot_test(view_test SOURCES integration/view_test.cpp LIBS magdot_common LABELS integration DDS)
add_dependencies(view_test magdot magdot-acquisition magdot-calibration magdot-tracking magdot-body-model)
magdot_test(plot_test SOURCES integration/plot_test.cpp LIBS magdot_common LABELS integration)
add_dependencies(plot_test magdot)
magdot_test(ros2_interop_test SOURCES integration/ros2_interop_test.cpp LIBS magdot_ros2 LABELS integration DDS)
target_compile_definitions(ros2_interop_test PRIVATE MAGDOT_CYCLONE_ROS2_PEER="${CMAKE_BINARY_DIR}/tests/cyclone_ros2_peer")
add_dependencies(ros2_interop_test cyclone_ros2_peer magdot magdot-acquisition magdot-calibration magdot-tracking
                 magdot-body-model magdot-ros2-bridge)

# The parsers' fuzz targets (tests/fuzz/).
add_subdirectory(fuzz)
magdot_test(firmware_test
  SOURCES firmware/protocol_test.cpp firmware/driver_test.cpp firmware/serial_link_test.cpp
  LIBS magdot_firmware_emulator magdot_acquisition_serial)
magdot_test(serial_test SOURCES integration/serial_test.cpp LIBS magdot_common LABELS integration DDS)
add_dependencies(serial_test magdot magdot-device-sim magdot-acquisition magdot-calibration magdot-tracking)
# The unit's firmware, cross-built for the nRF52832 within its budget; and
# the budget bites: the same build over a 2 KB budget fails.
add_test(NAME Firmware.BuildsForTheNrf52832WithinItsBudget
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/firmware.sh ${CMAKE_BINARY_DIR}/firmware-nrf52)
set_tests_properties(Firmware.BuildsForTheNrf52832WithinItsBudget PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "magdot-unit: flash [0-9]+ of 32768 bytes, RAM [0-9]+ of 8192 bytes"
  FAIL_REGULAR_EXPRESSION "over its budget|Error")
add_test(NAME Firmware.TheBuildFailsOverItsBudget
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/firmware.sh ${CMAKE_BINARY_DIR}/firmware-nrf52-small
          -DMAGDOT_FLASH_BUDGET=2048)
set_tests_properties(Firmware.TheBuildFailsOverItsBudget PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "flash over its budget" RESOURCE_LOCK firmware-build)
set_tests_properties(Firmware.BuildsForTheNrf52832WithinItsBudget PROPERTIES RESOURCE_LOCK firmware-build)
