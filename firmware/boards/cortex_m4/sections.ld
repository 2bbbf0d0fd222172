/* Output sections shared by the Cortex-M4F boards. The board's script defines
 * the memory regions and these aliases before including this file:
 *   REGION_VECTORS_TEXT  where code runs (VMA)      REGION_LOAD   where it is stored (LMA)
 *   REGION_DATA          .data and .bss             REGION_NOINIT fault record (kept across reset)
 *   REGION_STACK         the main stack (__stack_size bytes, overflow runs off its bottom)
 * No heap section exists: the firmware has no heap. */

ENTRY(Reset_Handler)

SECTIONS
{
  .text : ALIGN(4)
  {
    KEEP(*(.vectors))
    *(.text .text.* .gnu.linkonce.t.*)
    *(.rodata .rodata.* .gnu.linkonce.r.*)
    *(.ARM.extab* .gnu.linkonce.armextab.*)
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
    . = ALIGN(4);
  } > REGION_VECTORS_TEXT AT > REGION_LOAD

  /* Unwind tables: the firmware has no exceptions, so these stay (nearly)
   * empty; they are kept only so that the no-heap checker's deliberately bad
   * image links and can be caught. */
  .ARM.exidx : ALIGN(4)
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > REGION_VECTORS_TEXT AT > REGION_LOAD

  .stack (NOLOAD) : ALIGN(8)
  {
    __stack_bottom = .;
    . += __stack_size;
    . = ALIGN(8);
    __stack_top = .;
  } > REGION_STACK

  .noinit (NOLOAD) : ALIGN(4)
  {
    *(.noinit .noinit.*)
  } > REGION_NOINIT

  .data : ALIGN(4)
  {
    __data_start = .;
    *(.data .data.* .gnu.linkonce.d.*)
    *(.ramfunc .ramfunc.*)  /* code that must run from RAM (flash programming), copied with .data */
    . = ALIGN(4);
    __data_end = .;
  } > REGION_DATA AT > REGION_LOAD
  __data_load_start = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(4)
  {
    __bss_start = .;
    *(.bss .bss.* .gnu.linkonce.b.* COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > REGION_DATA

  __load_end = LOADADDR(.data) + SIZEOF(.data);

  /DISCARD/ :
  {
    *(.eh_frame*)
  }
}
