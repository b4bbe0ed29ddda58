// MAVLink's checksum: CRC-16/MCRF4XX (the X.25 polynomial 0x1021 reflected, initial 0xFFFF, no final
// xor), over the header after STX, the payload as sent, then the message's CRC_EXTRA byte, which makes
// two ends that disagree on a message's layout reject each other's frames.
#pragma once
#include <stddef.h>
#include <stdint.h>

namespace nnfc::mavlink {

inline constexpr uint16_t kCrcInit = 0xFFFF;

inline constexpr uint16_t crc_accumulate(uint8_t byte, uint16_t crc) {
  uint8_t t = static_cast<uint8_t>(byte ^ static_cast<uint8_t>(crc & 0xFF));
  t = static_cast<uint8_t>(t ^ static_cast<uint8_t>(t << 4));
  return static_cast<uint16_t>((crc >> 8) ^ (static_cast<uint16_t>(t) << 8) ^ (static_cast<uint16_t>(t) << 3) ^
                               (static_cast<uint16_t>(t) >> 4));
}

inline constexpr uint16_t crc_accumulate(const uint8_t* data, size_t size, uint16_t crc) {
  for (size_t i = 0; i < size; ++i) crc = crc_accumulate(data[i], crc);
  return crc;
}

}  // namespace nnfc::mavlink
