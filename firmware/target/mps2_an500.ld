/* Memory map of QEMU's mps2-an500 (the Cortex-M7 board QEMU models; there is no STM32F7
   model): 4 MiB of code memory at 0x0 (the vector table at 0, where the core reads its
   initial SP and reset vector) and 4 MiB of RAM at 0x20000000. Not the STM32F765's
   0x08000000 flash / 0x20020000 SRAM: this image runs in the emulator only. newlib's
   rdimon crt0 (_mainCRTStartup) clears .bss between __bss_start__ and __bss_end__, asks
   the host for the heap and stack through SYS_HEAPINFO and falls back on __stack; the
   heap (newlib-nano's stdio buffers, never the step: the harness counts) grows from end. */
MEMORY
{
  CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

ENTRY(Reset_Handler)

/* The stack at the top of RAM; the size is only what the map reserves below it. */
__stack = ORIGIN(RAM) + LENGTH(RAM);
_stack = __stack;
__stack_size = 64K;

SECTIONS
{
  .text :
  {
    KEEP(*(.vectors))
    *(.text .text.*)
    *(.rodata .rodata.*)
    KEEP(*(.init))
    KEEP(*(.fini))
    . = ALIGN(4);
    __preinit_array_start = .;
    KEEP(*(.preinit_array))
    __preinit_array_end = .;
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
    __fini_array_start = .;
    KEEP(*(SORT(.fini_array.*)))
    KEEP(*(.fini_array))
    __fini_array_end = .;
  } > CODE

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > CODE
  .ARM.exidx :
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > CODE

  /* .data is linked where it runs and loaded there too: QEMU's -kernel loads every
     segment of the ELF, so no copy from code memory is needed. */
  .data :
  {
    . = ALIGN(8);
    *(.data .data.*)
    . = ALIGN(8);
  } > RAM

  .bss (NOLOAD) :
  {
    . = ALIGN(8);
    __bss_start__ = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(8);
    __bss_end__ = .;
  } > RAM

  . = ALIGN(8);
  end = .;
  _end = .;
  __end__ = .;
  __heap_limit = __stack - __stack_size;
  ASSERT(end <= __heap_limit, "RAM: .data + .bss leave no room for the stack")
}
