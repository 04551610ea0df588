# The unit's firmware. Two builds of one core:
#  - for the nRF52832 (its own tree): cmake -S firmware -B build-fw
#      -DCMAKE_TOOLCHAIN_FILE=firmware/cmake/arm-none-eabi.cmake
#  - for this host, inside the project's build: the core, the register-level
#    emulator (magdot-device-sim) and the protocol acquisition decodes with.
cmake_minimum_required(VERSION 3.22)
# The toolchain file as the command above names it: relative to where cmake
# runs (CMake itself looks in the build and source trees only).
if(CMAKE_TOOLCHAIN_FILE AND NOT IS_ABSOLUTE "${CMAKE_TOOLCHAIN_FILE}" AND EXISTS "$ENV{PWD}/${CMAKE_TOOLCHAIN_FILE}")
  set(CMAKE_TOOLCHAIN_FILE "$ENV{PWD}/${CMAKE_TOOLCHAIN_FILE}" CACHE FILEPATH "The cross toolchain" FORCE)
endif()
project(magdot_firmware LANGUAGES C CXX)

# The wire protocol, header-only: firmware encoder and host decoder share it.
add_library(magdot_firmware_protocol INTERFACE)
target_include_directories(magdot_firmware_protocol INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/protocol)
target_compile_features(magdot_firmware_protocol INTERFACE cxx_std_17)

# The hardware-independent core: the MLX90393 driver and the sampler. C++17
# without exceptions, RTTI or heap, on either build.
add_library(magdot_firmware_core STATIC core/mlx90393_driver.cpp core/sampler.cpp)
target_include_directories(magdot_firmware_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(magdot_firmware_core PUBLIC magdot_firmware_protocol)
target_compile_options(magdot_firmware_core PRIVATE -fno-exceptions -fno-rtti -Wall -Wextra)

if(CMAKE_CROSSCOMPILING)
  add_subdirectory(nrf52)
else()
  # The register-level model of the sensors and the emulated unit around the core.
  add_library(magdot_firmware_emulator STATIC emulator/mlx90393_model.cpp)
  target_include_directories(magdot_firmware_emulator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(magdot_firmware_emulator PUBLIC magdot_firmware_core)
  # Inside the project's build: the emulator program, fed by the simulator.
  if(NOT CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
    add_executable(magdot-device-sim emulator/device_sim_main.cpp emulator/emulated_unit.cpp)
    target_link_libraries(magdot-device-sim PRIVATE magdot_firmware_emulator magdot_acquisition CLI11::CLI11)
  endif()
endif()
