#include "modules/mavlink/signing.h"

#include "core/sha256.h"
#include "modules/mavlink/frame.h"

namespace nnfc::mavlink {

namespace {
constexpr size_t kSigBytes = 6;  // the truncated SHA-256 at the end of the signature block
uint64_t read48(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 5; i >= 0; --i) v = v << 8 | p[i];
  return v;
}
}  // namespace

const char* to_string(SignatureCheck c) {
  switch (c) {
    case SignatureCheck::kUnsigned:
      return "unsigned";
    case SignatureCheck::kUnchecked:
      return "signed, no key";
    case SignatureCheck::kValid:
      return "signed";
    case SignatureCheck::kBadSignature:
      return "wrong signature";
    case SignatureCheck::kReplayed:
      return "replayed or old timestamp";
  }
  return "?";
}

void Signing::set_key(const uint8_t key[kKeyLength]) {
  bool any = false;
  for (size_t i = 0; i < kKeyLength; ++i) {
    key_[i] = key[i];
    any = any || key[i] != 0;
  }
  enabled_ = any;
  stream_count_ = 0;  // timestamps seen under another key say nothing about this one
}

bool Signing::key_is(const uint8_t key[kKeyLength]) const {
  uint8_t diff = 0;
  for (size_t i = 0; i < kKeyLength; ++i) diff |= static_cast<uint8_t>(key_[i] ^ key[i]);
  return diff == 0;
}

void Signing::compute(const uint8_t key[kKeyLength], const uint8_t* frame, size_t size, uint8_t out[6]) {
  core::Sha256 h;
  h.update(key, kKeyLength);
  h.update(frame, size - kSigBytes);
  uint8_t digest[core::Sha256::kDigestBytes];
  h.final(digest);
  for (size_t i = 0; i < kSigBytes; ++i) out[i] = digest[i];
}

SignatureCheck Signing::check(const uint8_t* frame, size_t size) {
  if (size < kHeaderLength + kChecksumLength + kSignatureLength || !(frame[2] & kIncompatSigned))
    return SignatureCheck::kUnsigned;
  if (!enabled_) return SignatureCheck::kUnchecked;
  uint8_t expect[kSigBytes];
  compute(key_, frame, size, expect);
  uint8_t diff = 0;  // no early exit: the time taken says nothing about how many bytes matched
  for (size_t i = 0; i < kSigBytes; ++i) diff |= static_cast<uint8_t>(expect[i] ^ frame[size - kSigBytes + i]);
  if (diff != 0) return SignatureCheck::kBadSignature;

  const uint8_t* block = frame + size - kSignatureLength;
  const uint8_t link_id = block[0], sysid = frame[5], compid = frame[6];
  const uint64_t ts = read48(block + 1);
  Stream* s = nullptr;
  for (size_t i = 0; i < stream_count_; ++i) {
    Stream& c = streams_[i];
    if (c.link_id == link_id && c.sysid == sysid && c.compid == compid) s = &c;
  }
  if (s) {
    if (ts <= s->timestamp) return SignatureCheck::kReplayed;
  } else {
    if (ts + kMaxAgeNewStream < local_) return SignatureCheck::kReplayed;
    if (stream_count_ < kMaxStreams) {
      s = &streams_[stream_count_++];
    } else {
      s = &streams_[0];
      for (size_t i = 1; i < kMaxStreams; ++i)
        if (streams_[i].timestamp < s->timestamp) s = &streams_[i];
    }
    s->link_id = link_id, s->sysid = sysid, s->compid = compid;
  }
  s->timestamp = ts;
  advance(ts);
  return SignatureCheck::kValid;
}

void Signing::sign(uint8_t* frame, size_t size) {
  if (!enabled_ || size < kHeaderLength + kChecksumLength + kSignatureLength) return;
  const uint64_t ts = local_ > last_out_ ? local_ : last_out_ + 1;
  last_out_ = local_ = ts;
  uint8_t* block = frame + size - kSignatureLength;
  block[0] = link_id_;
  for (int i = 0; i < 6; ++i) block[1 + i] = static_cast<uint8_t>(ts >> (8 * i));
  compute(key_, frame, size, block + 7);
}

}  // namespace nnfc::mavlink
