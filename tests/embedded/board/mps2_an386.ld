/* Linker script for QEMU's mps2-an386 (ARM MPS2 board with the AN386 FPGA image, Cortex-M4).
 * Memory map as QEMU models it (hw/arm/mps2.c, AN385/AN386):
 *   0x00000000 .. 0x003fffff  ZBT SSRAM1 (4 MB; code, vector table at 0 = VTOR reset value)
 *   0x00400000 .. 0x007fffff  mirror of ZBT SSRAM1
 *   0x20000000 .. 0x203fffff  ZBT SSRAM2&3 (4 MB; data, bss, stack)
 *   0x21000000 .. 0x21ffffff  PSRAM (16 MB, unused here)
 * SSRAM1 is RAM in QEMU, but the image treats it as flash (read-only code + constants + the
 * load image of .data) so that sizes mean what they would on a real part. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

ENTRY(Reset_Handler)

/* Stack at the top of RAM; the heap (only reachable through a forbidden malloc) grows from end. */
__stack_size = DEFINED(__stack_size) ? __stack_size : 256K;

SECTIONS
{
  .text :
  {
    KEEP(*(.vectors))
    *(.text .text.* .gnu.linkonce.t.*)
    *(.glue_7 .glue_7t .vfp11_veneer .v4_bx)
    . = ALIGN(4);
  } > FLASH

  /* Function-pointer tables that keep the kernels of a "kernels-only" image alive under
   * --gc-sections (see target/keep_table.c.in). */
  .mechgen_keep :
  {
    KEEP(*(.mechgen_keep))
    . = ALIGN(4);
  } > FLASH

  .rodata :
  {
    *(.rodata .rodata.* .gnu.linkonce.r.*)
    . = ALIGN(4);
  } > FLASH

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx :
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > FLASH

  .init_array :
  {
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH

  .data :
  {
    . = ALIGN(4);
    __data_start = .;
    *(.data .data.* .gnu.linkonce.d.*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > FLASH
  __data_load = LOADADDR(.data);

  .bss (NOLOAD) :
  {
    . = ALIGN(4);
    __bss_start = .;
    *(.bss .bss.* .gnu.linkonce.b.*)
    *(COMMON)
    . = ALIGN(8);
    __bss_end = .;
  } > RAM

  end = .;
  _end = .;
  __heap_start = .;

  __stack_top = ORIGIN(RAM) + LENGTH(RAM);
  __stack_limit = __stack_top - __stack_size;
  ASSERT(__heap_start <= __stack_limit, "mps2_an386.ld: RAM overflow (data + bss + stack > 4 MB)")

  /DISCARD/ : { *(.note.GNU-stack) *(.gnu_debuglink) }
}
