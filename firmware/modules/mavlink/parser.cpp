#include "modules/mavlink/parser.h"

namespace nnfc::mavlink {

const MessageInfo* Parser::find(uint32_t msgid) const {
  size_t lo = 0, hi = message_count_;
  while (lo < hi) {
    const size_t mid = lo + (hi - lo) / 2;
    if (messages_[mid].id == msgid) return &messages_[mid];
    if (messages_[mid].id < msgid)
      lo = mid + 1;
    else
      hi = mid;
  }
  return nullptr;
}

// Decides on the kept bytes buf_[0, len_): need more, a complete valid frame, or a failed candidate.
// Checks run as soon as their bytes are in, so garbage fails early and is rescanned at once.
Parser::Step Parser::step() {
  if (buf_[0] != kStx) {
    ++stats_.bytes_dropped;
    return Step::kFail;
  }
  if (len_ >= 3 && (buf_[2] & ~kIncompatKnown) != 0) {
    ++stats_.bad_flags;
    ++stats_.bytes_dropped;
    return Step::kFail;
  }
  if (len_ < kHeaderLength) return Step::kMore;
  const uint32_t msgid =
      static_cast<uint32_t>(buf_[7]) | (static_cast<uint32_t>(buf_[8]) << 8) | (static_cast<uint32_t>(buf_[9]) << 16);
  const MessageInfo* info = find(msgid);
  if (!info) {
    ++stats_.unknown_ids;
    ++stats_.bytes_dropped;
    return Step::kFail;
  }
  const size_t length = buf_[1];
  const bool is_signed = (buf_[2] & kIncompatSigned) != 0;
  const size_t crc_at = kHeaderLength + length;
  const size_t total = crc_at + kChecksumLength + (is_signed ? kSignatureLength : 0);
  if (len_ < total) return Step::kMore;
  uint16_t crc = crc_accumulate(buf_ + 1, crc_at - 1, kCrcInit);
  crc = crc_accumulate(info->crc_extra, crc);
  const uint16_t received = static_cast<uint16_t>(buf_[crc_at] | (buf_[crc_at + 1] << 8));
  if (crc != received) {
    ++stats_.crc_errors;
    ++stats_.bytes_dropped;
    return Step::kFail;
  }
  frame_.length = static_cast<uint8_t>(length);
  frame_.incompat_flags = buf_[2];
  frame_.compat_flags = buf_[3];
  frame_.seq = buf_[4];
  frame_.sysid = buf_[5];
  frame_.compid = buf_[6];
  frame_.msgid = msgid;
  for (size_t i = 0; i < kMaxPayloadLength; ++i) frame_.payload[i] = i < length ? buf_[kHeaderLength + i] : 0;
  frame_.checksum = received;
  frame_.is_signed = is_signed;
  for (size_t i = 0; i < kSignatureLength; ++i) {
    frame_.signature[i] = is_signed ? buf_[crc_at + kChecksumLength + i] : 0;
  }
  frame_.signature_check = !is_signed ? SignatureCheck::kUnsigned
                           : signing_ ? signing_->check(buf_, total)
                                      : SignatureCheck::kUnchecked;
  frame_total_ = total;
  ++stats_.frames_ok;
  count_sequence(frame_);
  return Step::kFrame;
}

void Parser::consume(size_t n) {
  for (size_t i = n; i < len_; ++i) buf_[i - n] = buf_[i];
  len_ -= n;
}

void Parser::count_sequence(const Frame& f) {
  for (size_t i = 0; i < sender_count_; ++i) {
    SenderStats& s = senders_[i];
    if (s.sysid == f.sysid && s.compid == f.compid) {
      // Frames numbered mod 256: the gap since the last one is what was lost on the way.
      const uint8_t gap = static_cast<uint8_t>(f.seq - s.last_seq - 1);
      s.lost += gap;
      stats_.lost += gap;
      s.last_seq = f.seq;
      ++s.received;
      return;
    }
  }
  if (sender_count_ < kMaxSenders) senders_[sender_count_++] = SenderStats{f.sysid, f.compid, f.seq, 1, 0};
}

const SenderStats* Parser::find_sender(uint8_t sysid, uint8_t compid) const {
  for (size_t i = 0; i < sender_count_; ++i) {
    if (senders_[i].sysid == sysid && senders_[i].compid == compid) return &senders_[i];
  }
  return nullptr;
}

}  // namespace nnfc::mavlink
