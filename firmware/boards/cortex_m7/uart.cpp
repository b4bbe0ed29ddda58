#include "uart.h"

namespace nnfc::m7 {
namespace {
// Registers (CMSDK APB UART, ARM DDI 0479): DATA, STATE (bit 0 TX full, bit 1 RX full), CTRL (bit 0 TX
// enable, bit 1 RX enable), INTSTATUS, BAUDDIV (at least 16).
constexpr uint32_t kData = 0x0, kState = 0x4, kCtrl = 0x8, kIntStatus = 0xC, kBauddiv = 0x10;
constexpr uint32_t kStateTxFull = 1u << 0, kStateRxFull = 1u << 1;
constexpr uint32_t kCtrlTxEnable = 1u << 0, kCtrlRxEnable = 1u << 1, kCtrlRxIntEnable = 1u << 3;
constexpr uint32_t kIntRx = 1u << 1;
volatile uint32_t& nvic_iser0() { return *reinterpret_cast<volatile uint32_t*>(0xE000E100u); }
volatile uint32_t& nvic_icpr0() { return *reinterpret_cast<volatile uint32_t*>(0xE000E280u); }
constexpr uint32_t kUart0RxIrq = 1u << 0;
}  // namespace

void CmsdkUart::init() {
  *reg(kBauddiv) = 16;
  asm volatile("cpsid i" ::: "memory");
  *reg(kCtrl) = kCtrlTxEnable | kCtrlRxEnable | kCtrlRxIntEnable;
  nvic_iser0() = kUart0RxIrq;
}

void CmsdkUart::wait() {
  while (!(*reg(kState) & kStateRxFull)) {
    *reg(kIntStatus) = kIntRx;  // clear, then sleep until the next byte raises it again
    nvic_icpr0() = kUart0RxIrq;
    if (*reg(kState) & kStateRxFull) break;
    asm volatile("dsb\n wfi" ::: "memory");
  }
}

size_t CmsdkUart::read(uint8_t* buf, size_t capacity) {
  size_t n = 0;
  while (n < capacity && (*reg(kState) & kStateRxFull)) buf[n++] = static_cast<uint8_t>(*reg(kData));
  return n;
}

size_t CmsdkUart::write(const uint8_t* data, size_t size) {
  for (size_t k = 0; k < size; ++k) {
    while (*reg(kState) & kStateTxFull) {
    }
    *reg(kData) = data[k];
  }
  return size;
}

}  // namespace nnfc::m7
