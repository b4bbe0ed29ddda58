#include "modules/mavlink/frame.h"

namespace nnfc::mavlink {

size_t encode_frame(uint8_t* out, size_t capacity, const FrameHeader& header, uint32_t msgid, uint8_t crc_extra,
                    const uint8_t* payload, size_t length, const uint8_t* signature) {
  if (length > kMaxPayloadLength || msgid > 0xFFFFFF) return 0;
  const size_t len = truncated_length(payload, length);
  const size_t total = kHeaderLength + len + kChecksumLength + (signature ? kSignatureLength : 0);
  if (total > capacity) return 0;
  out[0] = kStx;
  out[1] = static_cast<uint8_t>(len);
  out[2] = signature ? kIncompatSigned : 0;
  out[3] = header.compat_flags;
  out[4] = header.seq;
  out[5] = header.sysid;
  out[6] = header.compid;
  out[7] = static_cast<uint8_t>(msgid);
  out[8] = static_cast<uint8_t>(msgid >> 8);
  out[9] = static_cast<uint8_t>(msgid >> 16);
  for (size_t i = 0; i < len; ++i) out[kHeaderLength + i] = payload[i];
  uint16_t crc = crc_accumulate(out + 1, kHeaderLength - 1 + len, kCrcInit);
  crc = crc_accumulate(crc_extra, crc);
  out[kHeaderLength + len] = static_cast<uint8_t>(crc);
  out[kHeaderLength + len + 1] = static_cast<uint8_t>(crc >> 8);
  if (signature) {
    for (size_t i = 0; i < kSignatureLength; ++i) out[kHeaderLength + len + kChecksumLength + i] = signature[i];
  }
  return total;
}

}  // namespace nnfc::mavlink
