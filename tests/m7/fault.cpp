// Executes an undefined instruction: the fault handler must report it and exit with status 3.
#include "console.h"

int main() {
  nnfc::m7::console::write("m7_fault: executing udf\n");
  asm volatile("udf #0");
  return 0;  // not reached
}
