/* QEMU mps2-an500 (Cortex-M7): code and vector table at 0x0, RAM at 0x20000000 (4 MB each as QEMU
 * models them). Used to run the firmware tests and benchmarks. */
MEMORY
{
  CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
REGION_ALIAS("REGION_TEXT", CODE);
REGION_ALIAS("REGION_DATA", RAM);
REGION_ALIAS("REGION_BIG", RAM);
NNFC_STACK_SIZE = DEFINED(NNFC_STACK_SIZE) ? NNFC_STACK_SIZE : 16K;
INCLUDE sections.ld
