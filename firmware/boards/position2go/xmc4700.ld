/* Linker script of the Position2Go firmware: XMC4700-E196K2048 memory map
 * (docs/position2go.md, XMC4700 reference manual).
 *
 * Flash: code runs from the cached alias 0x0800_0000 and is programmed at the
 * uncached alias 0x0C00_0000 (the same cells); the vector table is the first
 * thing in flash, where the boot ROM looks for it. Sectors 14 and 15
 * (2 x 256 KiB at 0x0C18_0000) are reserved for the configuration store and
 * never hold code.
 * RAM: the stack at the bottom of PSRAM, so an overflow runs off the start of
 * RAM into unmapped memory and faults instead of corrupting data; .data/.bss
 * from the start of DSRAM1, then the large buffers placed by name (.dsram2:
 * the DMA's landing buffer); large CPU-only buffers placed by name after
 * the stack in PSRAM (.psram: the two frame buffers). DSRAM1 and DSRAM2 are contiguous (0x2000_0000
 * to 0x2003_FFFF) and used as one region: the application object alone
 * (about 150 KiB, most of it the detector's workspace) is larger than
 * either. GPDMA0 reaches both. */

MEMORY
{
  FLASH_CACHED (rx) : ORIGIN = 0x08000000, LENGTH = 1536K
  FLASH        (rx) : ORIGIN = 0x0C000000, LENGTH = 1536K
  CONFIG_STORE (r)  : ORIGIN = 0x0C180000, LENGTH = 512K
  PSRAM        (rwx): ORIGIN = 0x1FFE8000, LENGTH = 96K
  DSRAM        (rw) : ORIGIN = 0x20000000, LENGTH = 256K
}

__stack_size = 16K;
__config_store_start = ORIGIN(CONFIG_STORE);
__config_store_size = LENGTH(CONFIG_STORE);

REGION_ALIAS("REGION_VECTORS_TEXT", FLASH_CACHED);
REGION_ALIAS("REGION_LOAD", FLASH);
REGION_ALIAS("REGION_STACK", PSRAM);
REGION_ALIAS("REGION_NOINIT", PSRAM);
REGION_ALIAS("REGION_DATA", DSRAM);

INCLUDE sections.ld

SECTIONS
{
  .dsram2 (NOLOAD) : ALIGN(8)
  {
    *(.dsram2 .dsram2.*)
  } > DSRAM

  .psram (NOLOAD) : ALIGN(8)
  {
    *(.psram .psram.*)
  } > PSRAM
}

ASSERT(__stack_top <= ORIGIN(PSRAM) + LENGTH(PSRAM), "stack does not fit in PSRAM")
ASSERT(ADDR(.text) == ORIGIN(FLASH_CACHED), "the vector table must be at the start of flash")
