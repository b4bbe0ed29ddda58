// A byte-at-a-time MAVLink 2 parser that survives anything. It keeps the bytes of the frame it is
// assembling; when a candidate fails (unknown flags, unknown id, bad CRC) it drops only the leading STX
// and rescans the kept bytes, so a stray 0xFD in garbage never swallows the real frame behind it.
// Unknown ids fail too: without CRC_EXTRA their CRC cannot be checked, so their length is not trusted.
// MAVLink 1 frames (STX 0xFE) are not spoken and count as dropped bytes.
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "modules/mavlink/frame.h"

namespace nnfc::mavlink {

struct ParserStats {
  uint32_t frames_ok = 0;
  uint32_t crc_errors = 0;
  uint32_t unknown_ids = 0;
  uint32_t bad_flags = 0;      // incompatibility flags this codec does not know
  uint32_t lost = 0;           // sequence gaps over all tracked senders
  uint32_t bytes_dropped = 0;  // bytes outside any accepted frame
};

// Sequence tracking of one (sysid, compid).
struct SenderStats {
  uint8_t sysid = 0;
  uint8_t compid = 0;
  uint8_t last_seq = 0;
  uint32_t received = 0;
  uint32_t lost = 0;
};

class Parser {
 public:
  static constexpr size_t kMaxSenders = 8;  // later senders are received but their losses not counted

  // `messages` (sorted by id) says which ids are accepted and their CRC_EXTRA; the generated set by default.
  explicit Parser(const MessageInfo* messages = kMessages, size_t count = kMessageCount)
      : messages_(messages), message_count_(count) {}

  // Feeds one byte; calls on_frame(const Frame&) for every frame it completes (a rescan after a
  // failure can complete more than one). The frame is valid only during the call.
  template <class F>
  void push(uint8_t byte, F&& on_frame) {
    buf_[len_++] = byte;
    while (len_ > 0) {
      const Step s = step();
      if (s == Step::kMore) return;
      if (s == Step::kFrame) {
        on_frame(static_cast<const Frame&>(frame_));
        consume(frame_total_);
      } else {
        consume(1);  // the failed STX only: what follows may hold a frame
      }
    }
  }
  template <class F>
  void push(const uint8_t* data, size_t size, F&& on_frame) {
    for (size_t i = 0; i < size; ++i) push(data[i], on_frame);
  }

  // Signed frames are checked against `signing` (its key, its replay record) and delivered with the
  // verdict in Frame::signature_check; what to accept is the caller's decision.
  void set_signing(Signing* signing) { signing_ = signing; }

  const ParserStats& stats() const { return stats_; }
  size_t sender_count() const { return sender_count_; }
  const SenderStats& sender(size_t i) const { return senders_[i]; }
  const SenderStats* find_sender(uint8_t sysid, uint8_t compid) const;
  const MessageInfo* find(uint32_t msgid) const;

 private:
  enum class Step { kMore, kFrame, kFail };
  Step step();
  void consume(size_t n);
  void count_sequence(const Frame& f);

  const MessageInfo* messages_;
  size_t message_count_;
  Signing* signing_ = nullptr;
  uint8_t buf_[kMaxFrameLength];
  size_t len_ = 0;
  size_t frame_total_ = 0;
  Frame frame_;
  ParserStats stats_;
  SenderStats senders_[kMaxSenders];
  size_t sender_count_ = 0;
};

}  // namespace nnfc::mavlink
