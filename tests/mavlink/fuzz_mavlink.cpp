// libFuzzer target: any byte string through the MAVLink parser, fed byte by byte and in one go (the
// two must agree); every accepted frame must be self-consistent and re-encode to a frame that parses
// to the same message. Both check signatures with the oracle's key (its signed seeds pass, the rest
// fail): their verdicts and replay records must agree too.
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "core/sha256.h"
#include "modules/mavlink/parser.h"

using namespace nnfc::mavlink;

namespace {
struct Counter {
  uint32_t frames = 0;
  uint32_t sum = 0;
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Parser whole, bytewise;
  uint8_t key[Signing::kKeyLength];
  nnfc::core::Sha256::hash("nnfc oracle", 11, key);  // node-mavlink's key for this passphrase
  Signing whole_signing, bytewise_signing;
  whole_signing.set_key(key);
  bytewise_signing.set_key(key);
  whole.set_signing(&whole_signing);
  bytewise.set_signing(&bytewise_signing);
  Counter a, b;
  whole.push(data, size, [&](const Frame& f) {
    ++a.frames;
    a.sum += f.msgid + f.seq + f.length + 1000u * static_cast<uint32_t>(f.signature_check);
    if (f.length > kMaxPayloadLength || !whole.find(f.msgid)) __builtin_trap();
    for (size_t i = f.length; i < kMaxPayloadLength; ++i) {
      if (f.payload[i] != 0) __builtin_trap();  // zero-extension
    }
    // Re-encode the accepted payload: it must parse again to the same bytes.
    const MessageInfo* info = whole.find(f.msgid);
    uint8_t out[kMaxFrameLength];
    const size_t n = encode_frame(out, sizeof out, FrameHeader{f.seq, f.sysid, f.compid, f.compat_flags}, f.msgid,
                                  info->crc_extra, f.payload, f.length);
    if (n == 0) __builtin_trap();
    Parser again;
    uint32_t got = 0;
    again.push(out, n, [&](const Frame& g) {
      ++got;
      if (g.msgid != f.msgid || std::memcmp(g.payload, f.payload, kMaxPayloadLength) != 0) __builtin_trap();
    });
    if (got != 1) __builtin_trap();
  });
  for (size_t i = 0; i < size; ++i) {
    bytewise.push(data[i], [&](const Frame& f) {
      ++b.frames;
      b.sum += f.msgid + f.seq + f.length + 1000u * static_cast<uint32_t>(f.signature_check);
    });
  }
  if (a.frames != b.frames || a.sum != b.sum || whole_signing.timestamp() != bytewise_signing.timestamp())
    __builtin_trap();
  const ParserStats& s = whole.stats();
  // Every byte is in an accepted frame, dropped, or still kept for the frame being assembled.
  if (s.bytes_dropped > size || s.frames_ok != a.frames) __builtin_trap();
  return 0;
}
