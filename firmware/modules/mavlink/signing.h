// MAVLink 2 message signing (mavlink.io/en/guide/message_signing.html), freestanding and heap-free.
// A signed frame ends in 13 bytes: link id, a 48-bit timestamp (10 us units since 2015-01-01 00:00 UTC)
// and the first 6 bytes of SHA-256(key | header | payload | CRC | link id | timestamp), the header
// starting at STX. Replays are refused per (link id, sysid, compid) stream: a stream's timestamps must
// rise; a stream not seen before may lag the local timestamp by at most one minute.
#pragma once
#include <stddef.h>
#include <stdint.h>

namespace nnfc::mavlink {

enum class SignatureCheck : uint8_t {
  kUnsigned,      // no signature on the frame
  kUnchecked,     // signed, but no key is set: nothing to check against
  kValid,         // the key's signature, a new timestamp for its stream
  kBadSignature,  // not signed with the key
  kReplayed,      // the key's signature, but a timestamp its stream has used (or over a minute old)
};
const char* to_string(SignatureCheck c);

class Signing {
 public:
  static constexpr size_t kKeyLength = 32;
  static constexpr size_t kMaxStreams = 16;              // beyond: the stream with the oldest timestamp is forgotten
  static constexpr uint64_t kMaxAgeNewStream = 6000000;  // 1 minute in 10 us

  // An all-zero key turns signing off (as SETUP_SIGNING does it).
  void set_key(const uint8_t key[kKeyLength]);
  bool enabled() const { return enabled_; }
  bool key_is(const uint8_t key[kKeyLength]) const;
  void set_link_id(uint8_t id) { link_id_ = id; }
  // Raises the local timestamp to at least `timestamp` (never lowers it).
  void advance(uint64_t timestamp) {
    if (timestamp > local_) local_ = timestamp;
  }
  uint64_t timestamp() const { return local_; }

  // Checks a whole received frame (STX .. signature, `size` bytes, the signed flag set) and, when valid,
  // records its stream's timestamp.
  SignatureCheck check(const uint8_t* frame, size_t size);
  // Fills the last 13 bytes of a frame encoded with the signed flag: link id, a timestamp above every
  // one sent before and not below the local one, the signature. No key: nothing written.
  void sign(uint8_t* frame, size_t size);
  static void compute(const uint8_t key[kKeyLength], const uint8_t* frame, size_t size, uint8_t out[6]);

 private:
  struct Stream {
    uint8_t link_id, sysid, compid;
    uint64_t timestamp;
  };
  uint8_t key_[kKeyLength] = {};
  bool enabled_ = false;
  uint8_t link_id_ = 0;
  uint64_t local_ = 0;
  uint64_t last_out_ = 0;
  Stream streams_[kMaxStreams] = {};
  size_t stream_count_ = 0;
};

}  // namespace nnfc::mavlink
