// The CMSDK APB UART of QEMU's mps2-an500 (UART0 at 0x40004000, its RX interrupt IRQ 0; QEMU's
// -serial), no buffer beyond the UART's one byte each way. The byte stream of the MAVLink modules
// (link.h). wait() sleeps (WFI) until a byte arrives: its RX interrupt is enabled but masked by PRIMASK,
// so it wakes the core without a handler; a busy-polling core would starve QEMU's I/O thread.
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "modules/mavlink/link.h"

namespace nnfc::m7 {

class CmsdkUart final : public mavlink::ByteStream {
 public:
  explicit CmsdkUart(uintptr_t base = 0x40004000u) : base_(base) {}
  void init();  // TX and RX on, the RX interrupt enabled in the NVIC and masked (PRIMASK)
  void wait();  // until a byte is there
  size_t read(uint8_t* buf, size_t capacity) override;      // what is there now, never waits
  size_t write(const uint8_t* data, size_t size) override;  // waits for room byte by byte

 private:
  volatile uint32_t* reg(uint32_t offset) const { return reinterpret_cast<volatile uint32_t*>(base_ + offset); }
  uintptr_t base_;
};

}  // namespace nnfc::m7
