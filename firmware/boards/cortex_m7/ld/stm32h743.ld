/* STM32H743 (the Pixracer Pro's MCU): 2 MB flash, DTCM for data and stack (zero wait states),
 * AXI SRAM for large buffers. Used to size the real target; the image is not run. */
MEMORY
{
  FLASH   (rx)  : ORIGIN = 0x08000000, LENGTH = 2M
  DTCM    (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
  AXISRAM (rwx) : ORIGIN = 0x24000000, LENGTH = 512K
}
REGION_ALIAS("REGION_TEXT", FLASH);
REGION_ALIAS("REGION_DATA", DTCM);
REGION_ALIAS("REGION_BIG", AXISRAM);
NNFC_STACK_SIZE = DEFINED(NNFC_STACK_SIZE) ? NNFC_STACK_SIZE : 16K;
INCLUDE sections.ld
