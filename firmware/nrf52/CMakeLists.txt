# The nRF52832 image: startup, the board (SPIM0 with GPIO chip-selects,
# UARTE0 at 1 Mbaud, RTC1 for the sampling tick, the clocks) and main over
# the core. The link fails when the image exceeds its budget; the build
# prints what it uses.
set(MAGDOT_FLASH_BUDGET 32768 CACHE STRING "Bytes of flash the firmware may use")
set(MAGDOT_RAM_BUDGET 8192 CACHE STRING "Bytes of RAM the firmware may use (its stack included)")
set(MAGDOT_RATE_HZ 16 CACHE STRING "The unit's sampling rate (16 or 100 Hz)")

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE MinSizeRel CACHE STRING "Build type" FORCE)
endif()

add_executable(magdot-unit.elf startup.cpp board.cpp main.cpp)
target_link_libraries(magdot-unit.elf PRIVATE magdot_firmware_core)
target_compile_options(magdot-unit.elf PRIVATE -Wall -Wextra)
target_compile_definitions(magdot-unit.elf PRIVATE MAGDOT_RATE_HZ=${MAGDOT_RATE_HZ})
target_link_options(magdot-unit.elf PRIVATE
  -T${CMAKE_CURRENT_SOURCE_DIR}/nrf52832.ld
  -Wl,--defsym=MAGDOT_FLASH_BUDGET=${MAGDOT_FLASH_BUDGET}
  -Wl,--defsym=MAGDOT_RAM_BUDGET=${MAGDOT_RAM_BUDGET}
  -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/magdot-unit.map)
set_target_properties(magdot-unit.elf PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/nrf52832.ld)
add_custom_command(TARGET magdot-unit.elf POST_BUILD
  COMMAND ${CMAKE_COMMAND} -DSIZE=${CMAKE_SIZE} -DELF=$<TARGET_FILE:magdot-unit.elf>
          -DFLASH_BUDGET=${MAGDOT_FLASH_BUDGET} -DRAM_BUDGET=${MAGDOT_RAM_BUDGET}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/../cmake/image_size.cmake
  COMMAND arm-none-eabi-objcopy -O ihex $<TARGET_FILE:magdot-unit.elf> ${CMAKE_CURRENT_BINARY_DIR}/magdot-unit.hex
  VERBATIM)
