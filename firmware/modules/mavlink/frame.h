// MAVLink 2 framing: the frame layout, the encoder (with payload truncation) and a sender that numbers
// its frames. Freestanding and heap-free: frames are written into caller-owned buffers.
//
//   STX 0xFD | len | incompat | compat | seq | sysid | compid | msgid (3, LE) | payload (len) | crc (2, LE)
//   [ | signature (13): link id, 48-bit timestamp, 48-bit signature ]   when incompat & kIncompatSigned
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "modules/mavlink/crc.h"
#include "modules/mavlink/messages.h"
#include "modules/mavlink/signing.h"

namespace nnfc::mavlink {

inline constexpr uint8_t kStx = 0xFD;
inline constexpr size_t kHeaderLength = 10;  // STX included
inline constexpr size_t kChecksumLength = 2;
inline constexpr size_t kSignatureLength = 13;
inline constexpr size_t kMaxPayloadLength = 255;
inline constexpr size_t kMaxFrameLength = kHeaderLength + kMaxPayloadLength + kChecksumLength + kSignatureLength;
inline constexpr uint8_t kIncompatSigned = 0x01;
// A receiver must drop frames with incompatibility flags it does not understand.
inline constexpr uint8_t kIncompatKnown = kIncompatSigned;

// A received frame. The payload is zero-extended to kMaxPayloadLength, so a message truncated by its
// sender unpacks with its trailing fields zero.
struct Frame {
  uint8_t length = 0;  // as received (after the sender's truncation)
  uint8_t incompat_flags = 0;
  uint8_t compat_flags = 0;
  uint8_t seq = 0;
  uint8_t sysid = 0;
  uint8_t compid = 0;
  uint32_t msgid = 0;
  uint8_t payload[kMaxPayloadLength] = {};
  uint16_t checksum = 0;
  bool is_signed = false;
  uint8_t signature[kSignatureLength] = {};  // as received
  // The parser's verdict with its Signing (Parser::set_signing); kUnchecked without one.
  SignatureCheck signature_check = SignatureCheck::kUnsigned;

  template <class M>
  bool is() const {
    return msgid == M::kId;
  }
  template <class M>
  M as() const {
    return M::unpack(payload, length);
  }
};

struct FrameHeader {
  uint8_t seq = 0;
  uint8_t sysid = 0;
  uint8_t compid = 0;
  uint8_t compat_flags = 0;
};

// MAVLink 2 drops trailing zero bytes of a payload; the first byte always stays.
inline size_t truncated_length(const uint8_t* payload, size_t length) {
  while (length > 1 && payload[length - 1] == 0) --length;
  return length;
}

// Writes one frame into out[0, capacity); returns its length, or 0 when it does not fit or the payload
// is longer than 255. `signature`, when given, is appended (13 bytes) and the signed flag set; its
// contents are the caller's (signing itself belongs to the link layer).
size_t encode_frame(uint8_t* out, size_t capacity, const FrameHeader& header, uint32_t msgid, uint8_t crc_extra,
                    const uint8_t* payload, size_t length, const uint8_t* signature = nullptr);

template <class M>
size_t encode(uint8_t* out, size_t capacity, const FrameHeader& header, const M& message,
              const uint8_t* signature = nullptr) {
  uint8_t payload[M::kMaxLength];
  message.pack(payload);
  return encode_frame(out, capacity, header, M::kId, M::kCrcExtra, payload, M::kMaxLength, signature);
}

// One system/component's outgoing side: numbers its frames 0, 1, ... 255, 0, ... so receivers can
// count losses.
class Sender {
 public:
  Sender(uint8_t sysid, uint8_t compid) : sysid_(sysid), compid_(compid) {}

  // `signature` as for encode_frame() (Signing::sign() then fills it in).
  template <class M>
  size_t send(const M& message, uint8_t* out, size_t capacity, const uint8_t* signature = nullptr) {
    const size_t n = encode(out, capacity, FrameHeader{seq_, sysid_, compid_, 0}, message, signature);
    if (n != 0) ++seq_;  // a frame that did not fit was not sent: no gap for the receiver
    return n;
  }
  uint8_t next_seq() const { return seq_; }
  uint8_t sysid() const { return sysid_; }
  uint8_t compid() const { return compid_; }

 private:
  uint8_t sysid_;
  uint8_t compid_;
  uint8_t seq_ = 0;
};

}  // namespace nnfc::mavlink
