// Reset and fault handling for the Cortex-M7 images (QEMU mps2-an500, STM32H743).
// Order at reset: FPU on (before any float instruction), .data copied, .bss and .big zeroed, static
// constructors (__preinit_array/__init_array), main(); main's return value becomes the semihosting
// exit status. This file is compiled with -fno-tree-loop-distribute-patterns so that the copy and
// zero loops are not turned into memcpy/memset calls.
#include <stdint.h>

#include "console.h"
#include "semihosting.h"

extern "C" {
// Linker script symbols (ld/sections.ld).
extern uint32_t _sidata[], _sdata[], _edata[], _sbss[], _ebss[], _sbig[], _ebig[], _estack[];
extern void (*__preinit_array_start[])();
extern void (*__preinit_array_end[])();
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
int main();
void Reset_Handler();
[[noreturn]] void nnfc_m7_reset_continue();
[[noreturn]] void nnfc_m7_fault(uint32_t exception, const uint32_t* frame);
void SysTick_Handler();  // clock.cpp
// Static destructors never run (firmware does not exit), so registering them is a no-op; this keeps
// newlib's atexit machinery (and its allocator fallback) out of the image.
int atexit(void (*)()) { return 0; }
void* __dso_handle = nullptr;
// A pure virtual call is a bug; report it instead of pulling libsupc++'s terminate/exception code.
void __cxa_pure_virtual() {
  nnfc::m7::semihost_write0("FATAL: pure virtual call\n");
  nnfc::m7::semihost_exit(4);
}
}

namespace {
constexpr uintptr_t kCpacr = 0xE000ED88;
constexpr uintptr_t kVtor = 0xE000ED08;
constexpr uintptr_t kShcsr = 0xE000ED24;
constexpr uintptr_t kCfsr = 0xE000ED28;
constexpr uintptr_t kHfsr = 0xE000ED2C;

// Exception number in IPSR picks the name; the stacked frame gives the faulting PC.
[[noreturn]] __attribute__((naked)) void fault_entry() {
  asm volatile(
      "mrs r0, ipsr\n"
      "tst lr, #4\n"  // EXC_RETURN bit 2: which stack holds the frame
      "ite eq\n"
      "mrseq r1, msp\n"
      "mrsne r1, psp\n"
      "b nnfc_m7_fault\n");
}

using Handler = void (*)();
}  // namespace

// Core exceptions only: the images enable no peripheral interrupts.
__attribute__((section(".isr_vector"), used)) extern const Handler nnfc_m7_vectors[16] = {
    reinterpret_cast<Handler>(_estack),
    Reset_Handler,
    fault_entry,  // NMI
    fault_entry,  // HardFault
    fault_entry,  // MemManage
    fault_entry,  // BusFault
    fault_entry,  // UsageFault
    nullptr,
    nullptr,
    nullptr,
    nullptr,
    fault_entry,  // SVCall
    fault_entry,  // DebugMonitor
    nullptr,
    fault_entry,  // PendSV
    SysTick_Handler,
};

// The first instructions after reset: enable CP10/CP11 (the FPU) with no float register touched yet.
extern "C" __attribute__((naked)) void Reset_Handler() {
  asm volatile(
      "ldr r0, =0xE000ED88\n"
      "ldr r1, [r0]\n"
      "orr r1, r1, #(0xF << 20)\n"
      "str r1, [r0]\n"
      "dsb\n"
      "isb\n"
      "b nnfc_m7_reset_continue\n");
}

extern "C" [[noreturn]] void nnfc_m7_reset_continue() {
  static_assert(kCpacr == 0xE000ED88, "CPACR address used in Reset_Handler");
  *reinterpret_cast<volatile uint32_t*>(kVtor) = reinterpret_cast<uintptr_t>(nnfc_m7_vectors);
  // MemManage, BusFault and UsageFault get their own handlers (names in the report), not HardFault.
  *reinterpret_cast<volatile uint32_t*>(kShcsr) |= (1u << 16) | (1u << 17) | (1u << 18);
  for (uint32_t *src = _sidata, *dst = _sdata; dst < _edata;) *dst++ = *src++;
  for (uint32_t* dst = _sbss; dst < _ebss;) *dst++ = 0;
  for (uint32_t* dst = _sbig; dst < _ebig;) *dst++ = 0;
  for (auto f = __preinit_array_start; f < __preinit_array_end; ++f) (*f)();
  for (auto f = __init_array_start; f < __init_array_end; ++f) (*f)();
  nnfc::m7::semihost_exit(main());
}

extern "C" [[noreturn]] void nnfc_m7_fault(uint32_t exception, const uint32_t* frame) {
  namespace con = nnfc::m7::console;
  static const char* const names[] = {"?", "Reset", "NMI", "HardFault", "MemManage",    "BusFault", "UsageFault", "?",
                                      "?", "?",     "?",   "SVCall",    "DebugMonitor", "?",        "PendSV"};
  exception &= 0x1FF;
  con::write("FATAL: ");
  con::write(exception < 15 ? names[exception] : "IRQ");
  con::write(" pc=");
  con::write_hex(frame[6]);
  con::write(" cfsr=");
  con::write_hex(*reinterpret_cast<volatile uint32_t*>(kCfsr));
  con::write(" hfsr=");
  con::write_hex(*reinterpret_cast<volatile uint32_t*>(kHfsr));
  con::write("\n");
  nnfc::m7::semihost_exit(3);
}
