/* The nRF52832: 512 KB flash at 0, 64 KB RAM at 0x20000000. The image
   starts at 0 (no SoftDevice: the BLE stack is a later step and will move
   it up). The stack is a fixed 2 KB below the end of what the image uses,
   so the RAM budget counts it. */
MEMORY
{
  FLASH (rx) : ORIGIN = 0x00000000, LENGTH = 512K
  RAM (rwx)  : ORIGIN = 0x20000000, LENGTH = 64K
}

ENTRY(Reset_Handler)
STACK_SIZE = 2048;

SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > FLASH
  .text : { *(.text*) *(.glue_7) *(.glue_7t) } > FLASH
  .rodata : { *(.rodata*) . = ALIGN(4); } > FLASH
  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH
  .init_array : {
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH
  .data : {
    . = ALIGN(4);
    __data_start = .;
    *(.data*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > FLASH
  __data_load = LOADADDR(.data);
  .bss (NOLOAD) : {
    . = ALIGN(4);
    __bss_start = .;
    *(.bss*)
    *(COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > RAM
  .stack (NOLOAD) : {
    . = ALIGN(8);
    . = . + STACK_SIZE;
    __stack_top = .;
  } > RAM
  /DISCARD/ : { *(.ARM.attributes) *(.comment) }
}

__flash_used = SIZEOF(.isr_vector) + SIZEOF(.text) + SIZEOF(.rodata) + SIZEOF(.ARM.exidx) + SIZEOF(.init_array) + SIZEOF(.data);
__ram_used = __stack_top - ORIGIN(RAM);
ASSERT(__flash_used <= MAGDOT_FLASH_BUDGET, "magdot-unit: flash over its budget (MAGDOT_FLASH_BUDGET)")
ASSERT(__ram_used <= MAGDOT_RAM_BUDGET, "magdot-unit: RAM over its budget (MAGDOT_RAM_BUDGET)")
