// SHA-256 (FIPS 180-4), freestanding and heap-free: the policy's identity in the ULog, and MAVLink 2
// signing. Incremental: update() any number of times, then final().
#pragma once
#include <stddef.h>
#include <stdint.h>

namespace nnfc::core {

class Sha256 {
 public:
  static constexpr size_t kDigestBytes = 32;
  Sha256() { reset(); }
  void reset();
  void update(const void* data, size_t size);
  void final(uint8_t digest[kDigestBytes]);  // then reset() before reuse
  static void hash(const void* data, size_t size, uint8_t digest[kDigestBytes]);

 private:
  void block(const uint8_t b[64]);
  uint32_t h_[8];
  uint8_t buf_[64];
  size_t used_ = 0;
  uint64_t bytes_ = 0;
};

}  // namespace nnfc::core
