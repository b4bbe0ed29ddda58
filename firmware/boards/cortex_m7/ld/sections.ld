/* Output sections shared by the Cortex-M7 images. The board script defines the memories and the
 * region aliases REGION_TEXT (code and constants), REGION_DATA (.data/.bss/stack) and REGION_BIG
 * (large buffers placed with __attribute__((section(".bss.big.<name>")))), plus NNFC_STACK_SIZE. */
ENTRY(Reset_Handler)

SECTIONS
{
  .isr_vector : ALIGN(128) { KEEP(*(.isr_vector)) } > REGION_TEXT

  .text : ALIGN(4)
  {
    *(.text .text.*)
    *(.glue_7 .glue_7t .vfp11_veneer .v4_bx)
    *(.rodata .rodata.*)
    . = ALIGN(4);
  } > REGION_TEXT

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > REGION_TEXT
  .ARM.exidx : { __exidx_start = .; *(.ARM.exidx* .gnu.linkonce.armexidx.*) __exidx_end = .; } > REGION_TEXT

  .preinit_array : ALIGN(4)
  {
    __preinit_array_start = .;
    KEEP(*(.preinit_array))
    __preinit_array_end = .;
  } > REGION_TEXT
  .init_array : ALIGN(4)
  {
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > REGION_TEXT

  .data : ALIGN(8)
  {
    _sdata = .;
    *(.data .data.*)
    . = ALIGN(4);
    _edata = .;
  } > REGION_DATA AT > REGION_TEXT
  _sidata = LOADADDR(.data);

  /* Large zero-initialised buffers that need not be in the fastest RAM (zeroed at reset like .bss).
   * Listed before .bss so that .bss.big.* input sections land here, not in .bss. */
  .big (NOLOAD) : ALIGN(16) { _sbig = .; *(.bss.big.*) . = ALIGN(4); _ebig = .; } > REGION_BIG

  .bss (NOLOAD) : ALIGN(8)
  {
    _sbss = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(4);
    _ebss = .;
  } > REGION_DATA

  /* Reserved for the main stack (full descending from _estack); the link fails if it does not fit. */
  .stack (NOLOAD) : ALIGN(8)
  {
    _sstack = .;
    . = . + NNFC_STACK_SIZE;
    . = ALIGN(8);
    _estack = .;
  } > REGION_DATA

}
